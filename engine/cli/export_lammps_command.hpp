#pragma once
// The `export-lammps` subcommand, kept out of main.cpp so that main.cpp only registers it.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <string>
#include <vector>

#include "app/export_lammps.hpp"
#include "cli/usage_error.hpp"

namespace vibrochute {

class ExportLammpsCommand {
 public:
  // Registers the subcommand; the scene path and --set overrides land in the caller's variables,
  // which main() loads into a Scene as for every other subcommand.
  ExportLammpsCommand(CLI::App& app, std::string& scene_path, std::vector<std::string>& sets) {
    cmd_ = app.add_subcommand("export-lammps",
                              "Write a state of a scene as a LAMMPS data file + input script (the parity check)");
    cmd_->footer(
        "The state: with --from, the /final state of a run file (`vibrochute run ... --out run.h5`);\n"
        "otherwise the scene's own base and initial packing run for --time (0: the initial state).\n"
        "--save-state FILE writes the engine's side of the same state (a run file's /final and /base),\n"
        "which --from FILE (and the parity tests) continue bit for bit.\n"
        "Files in --dir: STEM.data (atom_style sphere; type 1 flowing, type 2 base at rest),\n"
        "STEM.mass (`set atom ID mass m`, the engine's masses exactly), STEM.in (pair_style\n"
        "gran/hooke/history, fix nve/sphere, fix gravity chute, fix freeze and fix move for the base).\n"
        "Run it there: lmp -in STEM.in -var steps N [-var dump_every K] [-var series_every M].\n"
        "LAMMPS ID = engine id + 1; LAMMPS step k = engine step of the state + k. Contact history is\n"
        "not carried (LAMMPS data files cannot hold it): LAMMPS starts with every tangential spring at\n"
        "zero, and so does a fresh engine Simulation made from the same grains.\n"
        "STEM_liggghts.in: the same run for LIGGGHTS 3.8 (liggghts -in STEM_liggghts.in -var steps N),\n"
        "reading the same STEM.data and STEM.mass; not written for gamma_t > 0.");
    cmd_->add_option("scene", scene_path, "scene file (TOML)")->required();
    cmd_->add_option("--set", sets, "override a scene key: --set key.path=value (repeatable)");
    cmd_->add_option("--from", request_.from, "run file whose /final state to export");
    cmd_->add_option("--time", request_.time, "without --from: run the scene this long first (sqrt(d/g))")
        ->default_val(0.0);
    cmd_->add_option("--dir", request_.dir, "directory to write into")->default_val("lammps");
    cmd_->add_option("--save-state", request_.save_state,
                     "also write the engine state in a run file's layout (/final, /base), for --from");
    cmd_->add_option("--stem", request_.options.stem, "file stem")->default_val("state");
    cmd_->add_option("--steps", request_.options.steps, "default run length of the script (-var steps)")
        ->default_val(0);
    cmd_->add_option("--dump-every", request_.options.dump_every,
                     "default dump interval in steps (-var dump_every; 0: first and last step)")
        ->default_val(0);
    cmd_->add_option("--series-every", request_.options.series_every,
                     "default steps between mean-v_x rows in STEM.series (-var series_every)")
        ->default_val(100);
  }

  bool parsed() const { return cmd_->parsed(); }

  void execute(const Scene& scene, const std::string& command_line = "") {
    request_.command_line = command_line;
    if (!request_.from.empty()) require_file(request_.from, "the run file of --from");
    if (!request_.from.empty() && request_.time != 0.0)
      throw SceneError("--from", "",
                       "and --time exclude each other: export a run file's state, or run the scene first");
    const auto files = export_lammps(scene, request_);
    std::fprintf(stderr, "wrote %s, %s, %s\n", files.data.c_str(), files.mass.c_str(), files.input.c_str());
    if (!files.liggghts_input.empty())
      std::fprintf(stderr, "wrote %s (LIGGGHTS 3.8)\n", files.liggghts_input.c_str());
    else
      std::fprintf(stderr, "no LIGGGHTS script: %s\n", files.liggghts_skipped.c_str());
  }

 private:
  CLI::App* cmd_ = nullptr;
  ExportLammpsRequest request_;
};

}  // namespace vibrochute
