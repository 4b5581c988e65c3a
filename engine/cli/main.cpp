// vibrochute: DEM of granular flows over normally vibrated inclined bumpy bases.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <iostream>
#include <numbers>

#include "app/reduce.hpp"
#include "app/run.hpp"
#include "cli/campaign_command.hpp"
#include "cli/export_frames_command.hpp"
#include "cli/export_lammps_command.hpp"
#include "cli/usage_error.hpp"
#include "io/version.hpp"
#include "scene/scene.hpp"
#include "scene/time_step.hpp"
#include "sim/physics_version.hpp"

using namespace vibrochute;

namespace {

std::string joined(int argc, char** argv) {
  std::string s;
  for (int k = 0; k < argc; ++k) s += (k ? " " : "") + std::string(argv[k]);
  return s;
}

void print_check(const Scene& s) {
  const auto a = advise_time_step(s);
  const double g = s.gravity.magnitude;
  std::printf("scene check\n");
  std::printf("  stiffest contact: two smallest grains, m_eff = %.6g m_d\n", a.m_eff_min);
  std::printf("  collision time t_c = %.6g sqrt(d/g), restitution e = %.4f\n", a.collision_time, a.restitution);
  std::printf("  dt = %.6g = t_c / %.1f\n", s.run.dt, a.collision_time / s.run.dt);
  std::printf("  stability bound dt < %.6g (2/(sqrt(12) omega0)): %s\n", a.stability_limit,
              s.run.dt < a.stability_limit ? "ok" : "REFUSED");
  std::printf("  accuracy bound  dt < %.6g (t_c/50, Silbert et al. 2001): %s\n", a.accuracy_limit,
              s.run.dt <= a.accuracy_limit ? "ok" : "warning");
  std::printf("  instability     dt > %.6g (2/omega0): a lone collision of the two smallest grains is unstable\n",
              a.instability_limit);
  std::printf("  energy ledger: |residual| below %.3g of the energy dissipated + held (%.2g (omega0 dt)^2)\n",
              a.ledger_bound, ledger_bound_factor);
  if (s.vibrated()) {
    const double w = s.omega(), A = s.vibration.amplitude;
    std::printf("  vibration: A = %g d, f = %g f_g, base speed A omega = %.4g sqrt(gd), S = %.4g, Gamma = %.4g\n", A,
                s.vibration.frequency, A * w, s.S(), s.Gamma());
  }
  // Largest impact: a grain launched by the base at A omega falls back at A omega (plus a fall of
  // one flowing layer, ~10 d) onto the base rising at A omega. Its overlap against a frozen base
  // grain (m_eff = m of the smallest grain, undamped bound) is v / sqrt(kn / m).
  const double A = s.vibrated() ? s.vibration.amplitude : 0.0, w = s.omega();
  const double fall = std::sqrt(2 * g * 10.0 * s.grains.diameter);
  const double v_impact = 2 * A * w + fall;
  const double m_small = 2 * a.m_eff_min;
  const double overlap = v_impact / std::sqrt(s.contact.kn / m_small);
  std::printf(
      "  expected largest impact speed ~ 2 A omega + sqrt(2 g 10 d) = %.4g sqrt(gd): overlap ~ %.3g d"
      " (guard.max_overlap = %g d)\n",
      v_impact, overlap, s.guard.max_overlap);
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "vibrochute: DEM of granular flows over normally vibrated inclined bases\n"
      "Units: lengths in d, time in sqrt(d/g), frequency in f_g = sqrt(g/d), mass in m_d."};
  app.set_version_flag(
      "--version", std::string(engine_version()) + " (" + git_hash() + "), physics " + std::to_string(kPhysicsVersion));
  app.require_subcommand(1);

  std::string scene_path, out;
  std::vector<std::string> sets;

  auto* run = app.add_subcommand("run", "Run the flow of a scene and write its HDF5 run file");
  run->add_option("scene", scene_path, "scene file (TOML)")->required();
  run->add_option("--set", sets, "override a scene key: --set key.path=value (repeatable)");
  run->add_option("--out", out, "run file to write (default run.h5)")->default_val("run.h5");
  std::string from;
  run->add_option("--from", from,
                  "warm start: the flowing grains start from this finished run's final state (positions, "
                  "velocities, spins, contact springs) on the same base; time and base motion start afresh "
                  "(the scene key run.from)");
  double checkpoint_every = 300;
  run->add_option("--checkpoint-every", checkpoint_every,
                  "wall seconds between checkpoints OUT.checkpoint (0: none); an interrupted run "
                  "(SIGTERM, SIGINT, a crash) is resumed by the same command")
      ->capture_default_str();
  bool no_ledger = false;
  run->add_flag("--no-ledger", no_ledger,
                "do not keep the energy ledger (its /timeseries columns: 2-19 % of a step, make bench)");
  int threads = 1;
  run->add_option("--threads", threads,
                  "cores for this one case; the trajectory is the same bit for bit for any count. On the "
                  "README's 2-core machine two threads pay from ~10^4 grains (1.3-1.5x), not at the paper's "
                  "~1100 (0.3-0.9x); campaigns run one case per core, faster still (README, Speed)")
      ->capture_default_str()
      ->check(CLI::Range(1, 256));
  std::string engine;
  run->add_option("--engine", engine,
                  "vibrochute | lammps: LAMMPS (lmp, under mpirun for --ranks > 1) steps the grains, this engine "
                  "observes and writes the run file (the scene key run.engine; README, Big scenes)")
      ->check(CLI::IsMember({"vibrochute", "lammps"}));
  std::int64_t ranks = 0;
  run->add_option("--ranks", ranks, "--engine lammps: MPI ranks (the scene key run.ranks)")->check(CLI::Range(1, 4096));
  bool oversubscribe = false;
  run->add_flag("--oversubscribe", oversubscribe, "--engine lammps: allow more ranks than this machine's cores");
  run->footer(
      "Exit codes: 0 done, 1 runtime error, 2 bad input (file, key, reason), 3 a guard tripped "
      "(OUT.breach.h5 holds the states), 75 stopped by a signal after writing the checkpoint.");

  auto* base = app.add_subcommand("base", "Build the bumpy base of a scene (pour, settle, slice) into HDF5");
  base->add_option("scene", scene_path, "scene file (TOML)")->required();
  base->add_option("--set", sets, "override a scene key: --set key.path=value (repeatable)");
  base->add_option("--out", out, "base file to write (default base.h5)")->default_val("base.h5");

  auto* check = app.add_subcommand("check", "Print the time-step advice and impact estimates of a scene");
  check->add_option("scene", scene_path, "scene file (TOML)")->required();
  check->add_option("--set", sets, "override a scene key: --set key.path=value (repeatable)");

  auto* keys = app.add_subcommand("keys", "List every scene key with its type, default and meaning");
  auto* show = app.add_subcommand("show", "Print the fully resolved scene (defaults, file, overrides) as TOML");
  show->add_option("scene", scene_path, "scene file (TOML)")->required();
  show->add_option("--set", sets, "override a scene key: --set key.path=value (repeatable)");
  ExportLammpsCommand export_lammps_command(app, scene_path, sets);  // tests/lammps/README.md
  ExportFramesCommand export_frames_command(app);                    // io/frame_export.hpp

  add_campaign_command(app);

  // reduce: run files -> plot-ready .dat tables and /reduced (app/reduce.hpp)
  std::vector<std::string> reduce_paths;
  ReduceOptions reduce_options;
  bool reduce_no_h5 = false;
  auto* reduce = app.add_subcommand("reduce", "Run files to depth profiles, Q, fits: DIR/*.dat tables and /reduced");
  reduce->add_option("runs", reduce_paths, "run files (HDF5)")->required();
  reduce->add_option("--to", reduce_options.to, "folder for the .dat tables")->required();
  reduce->add_option("--z-min", reduce_options.z_min, "lowest profile bin centre, d (paper: 1.75)")->default_val(1.75);
  reduce->add_option("--se-rule", reduce_options.se_rule, "show a point when se <= rule |value| (paper: 0.02)")
      ->default_val(0.02);
  reduce->add_option("--batch-size", reduce_options.batch_size, "snapshots per batch (0: from tau_int)")
      ->default_val(0);
  reduce->add_flag("--no-h5", reduce_no_h5, "leave the run files unchanged (no /reduced)");

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return exit_on_parse_error(app, e);
  }
  try {
    if (reduce->parsed()) {
      for (const auto& p : reduce_paths) require_file(p, "a run file");
      reduce_options.write_h5 = !reduce_no_h5;
      reduce_runs(reduce_paths, reduce_options);
      return 0;
    }
    if (app.got_subcommand("campaign")) return 0;  // ran in its callbacks
    if (export_frames_command.parsed()) {
      export_frames_command.execute();
      return 0;
    }
    if (keys->parsed()) {
      std::cout << describe_keys();
      return 0;
    }
    if (!from.empty()) sets.push_back("run.from=" + from);
    if (!engine.empty()) sets.push_back("run.engine=\"" + engine + "\"");
    if (ranks > 0) sets.push_back("run.ranks=" + std::to_string(ranks));
    const Scene scene = load_scene(scene_path, sets);
    if (show->parsed()) {
      std::cout << to_toml(scene);
    } else if (check->parsed()) {
      print_check(scene);
    } else if (base->parsed()) {
      build_base_file(scene, out, joined(argc, argv));
      std::fprintf(stderr, "wrote %s\n", out.c_str());
    } else if (run->parsed()) {
      RunOptions options;
      options.out = out;
      options.command_line = joined(argc, argv);
      options.checkpoint_seconds = checkpoint_every;
      options.ledger = !no_ledger;
      options.threads = threads;
      options.oversubscribe = oversubscribe;
      const auto sum = run_scene(scene, options);
      std::fprintf(stderr, "wrote %s: %zu flowing + %zu base grains, %lld steps, %.3g particle-steps/s (%s)\n",
                   out.c_str(), sum.n_flowing, sum.n_base, static_cast<long long>(sum.steps),
                   sum.particle_steps_per_second, sum.kernel.c_str());
    }
    if (export_lammps_command.parsed()) export_lammps_command.execute(scene, joined(argc, argv));
  } catch (const SceneError& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 2;
  } catch (const GuardError& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 3;
  } catch (const RunInterrupted& e) {
    std::fprintf(stderr, "interrupted: %s\n", e.what());
    return 75;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  }
  return 0;
}
