#pragma once
// The `export-frames` subcommand (io/frame_export.hpp), kept out of main.cpp so that main.cpp only
// registers it.
#include <CLI/CLI.hpp>
#include <charconv>
#include <cstdio>
#include <string>

#include "io/frame_export.hpp"
#include "scene/scene.hpp"

namespace vibrochute {

class ExportFramesCommand {
 public:
  explicit ExportFramesCommand(CLI::App& app) {
    cmd_ = app.add_subcommand("export-frames",
                              "Write a run file's frames for OVITO, LAMMPS, ASE (dump, extended XYZ), ParaView "
                              "(XDMF) or the movie (tables)");
    cmd_->footer(
        "A run holds frames when its scene sets frames.interval (vibrochute run SCENE --set frames.interval=0.05).\n"
        "lammps-dump: RUN.lammpstrj, `dump custom` layout (id type x y z vx vy vz omegax omegay omegaz radius),\n"
        "  ITEM: TIME, TIMESTEP = engine step, box pp pp ff; id = engine id + 1, type 1 flowing, 2 base.\n"
        "extxyz: RUN.extxyz, Lattice + Origin + pbc=\"T T F\", columns type id pos velo omega radius, Time=.\n"
        "xdmf: RUN.xdmf, the ParaView sidecar `vibrochute run` writes (every frame; --every must be 1).\n"
        "table: RUN.frames/frame-NNNNN.dat for gnuplot (figures/movie.sh), frames.dat, frames.gp.\n"
        "Exit codes: 0 done, 1 a file could not be written, 2 bad input (format, --every, a run without frames).");
    cmd_->add_option("run", run_, "run file (HDF5) written with frames")->required();
    cmd_->add_option("--format", options_.format, std::string("lammps-dump | extxyz | xdmf | table"))->required();
    cmd_->add_option("--every", every_, "write every K-th frame, from the first")->default_val("1");
    cmd_->add_option("--out", options_.out, "output file (folder for table); default: next to RUN");
  }

  bool parsed() const { return cmd_->parsed(); }

  void execute() {
    std::size_t every = 0;
    const auto* end = every_.data() + every_.size();
    const auto [p, ec] = std::from_chars(every_.data(), end, every);
    if (every_.empty() || ec != std::errc() || p != end || every < 1)
      throw SceneError("--every", "", "'" + every_ + "' is not a whole number >= 1");
    options_.every = every;
    const std::size_t n = export_frames(run_, options_);
    const std::string out = options_.out.empty() ? default_frame_output(run_, options_.format) : options_.out;
    std::fprintf(stderr, "wrote %s: %zu frames (%s)\n", out.c_str(), n, options_.format.c_str());
  }

 private:
  CLI::App* cmd_ = nullptr;
  std::string run_, every_ = "1";
  FrameExportOptions options_;
};

}  // namespace vibrochute
