#pragma once
// `vibrochute export-frames`: a run file's frames (io/frames.hpp) in the formats other tools read.
//   lammps-dump  a LAMMPS text dump (`dump custom` layout: ITEM: TIME / TIMESTEP / NUMBER OF ATOMS /
//                BOX BOUNDS pp pp ff / ATOMS id type x y z vx vy vz omegax omegay omegaz radius),
//                one snapshot per frame, the engine's step as TIMESTEP; LAMMPS `read_dump` and OVITO
//                read it. ids are the engine's + 1 and types 1 flowing, 2 base, as export-lammps writes.
//   extxyz       extended XYZ (Lattice, Origin, pbc="T T F", Time; columns type id pos velo omega
//                radius), for OVITO and ASE.
//   xdmf         the XDMF sidecar (io/xdmf.hpp) again, for ParaView.
//   table        gnuplot tables for the movie (figures/movie.sh): OUT/frame-NNNNN.dat, one per frame
//                (x y z radius vx vy vz kind id; kind 0 flowing, 1 base), OUT/frames.dat (one row per
//                frame) and OUT/frames.gp (their count, the cell, the vibration, frames per cycle).
// Positions are in the periodic cell (0 <= x < L, 0 <= y < W), written with 17 significant digits.
#include <cstddef>
#include <string>

namespace vibrochute {

struct FrameExportOptions {
  std::string format;     // lammps-dump | extxyz | xdmf | table
  std::size_t every = 1;  // every K-th frame, from the first
  std::string out;        // file (folder for table); empty: next to the run file
};

// The formats, as the CLI lists them.
inline constexpr const char* kFrameFormats = "lammps-dump, extxyz, xdmf or table";

// The default output of a format for a run file: run.h5 -> run.lammpstrj, run.extxyz, run.xdmf,
// run.frames/ (table).
std::string default_frame_output(const std::string& run_file, const std::string& format);

// Writes the frames; returns how many. Throws SceneError (bad input: an unknown format, --every 0,
// a run file without frames) naming the option or file, std::runtime_error when writing fails.
std::size_t export_frames(const std::string& run_file, const FrameExportOptions& options);

}  // namespace vibrochute
