#pragma once
// Writes an engine state as a LAMMPS data file plus a matching input script, so that LAMMPS
// (pair gran/hooke/history, the engine the paper used) can be run from exactly the same state:
// the project's independent referee (tests/lammps/README.md says what matches and how it is checked).
//
// What LAMMPS receives:
//   <stem>.data   atom_style sphere: type 1 = flowing, type 2 = base; positions, velocities and
//                 angular velocities printed with 17 significant digits (round-trip exact); base
//                 grains at their rest positions z_rest (the script moves them to the current phase).
//   <stem>.mass   `set atom ID mass m` for every grain: the engine's masses bit for bit (read_data
//                 would recompute them from a density in another floating-point order).
//   <stem>.in     the input script; `lmp -in <stem>.in -var steps N` runs N steps.
//   <stem>_liggghts.in  the same run in LIGGGHTS 3.8's dialect (pair gran model hooke/stiffness,
//                 material constants through fix property/global), reading the same <stem>.data and
//                 <stem>.mass: `liggghts -in <stem>_liggghts.in -var steps N`. The second peer of the
//                 peer bench; its tangential law is not exactly LAMMPS's (tests/lammps/README.md).
// What it cannot receive: the tangential springs of the open contacts. LAMMPS keeps them only in
// binary restart files, never in data files (pair_gran doc, "Restrictions"), so LAMMPS starts with
// every spring at zero. To continue in the engine from the same state, start a fresh Simulation
// from the same grains (its contact history is empty too).
#include <cstdint>
#include <string>

#include "core/grains.hpp"
#include "sim/simulation.hpp"

namespace vibrochute {

struct LammpsExportOptions {
  std::string stem = "state";       // file names <dir>/<stem>.{data,mass,in}
  std::int64_t steps = 0;           // default of the script's ${steps} (lmp -var steps N overrides)
  std::int64_t dump_every = 0;      // default of ${dump_every}: 0 dumps the first and last step only
  std::int64_t series_every = 100;  // default of ${series_every}: steps between rows of <stem>.series
  std::string source;               // where the state came from, for the files' headers
  bool liggghts = true;             // also write <stem>_liggghts.in, where LIGGGHTS can express the physics
  // The script ends after the fixes (no output, no run): a driver sends the runs, dumps and restarts on
  // stdin (app/lammps_run.cpp). Also writes <stem>_restart.in, which continues from `-var restart FILE`.
  bool driven = false;
};

struct LammpsFiles {
  std::string data, mass, input;
  std::string restart_input;     // driven: the continuation from a restart file
  std::string liggghts_input;    // empty when not written
  std::string liggghts_skipped;  // why not, when LIGGGHTS cannot express the physics
};

// Empty when LIGGGHTS 3.8 can run the same contact law as the LAMMPS script; otherwise why not.
std::string liggghts_cannot_express(const Physics& physics);

// Writes the three files for the state `g` at engine step `step` (the base phase is omega step dt).
// The LAMMPS clock is reset to `step`, so dump step numbers equal the engine's.
// Throws std::invalid_argument for what LAMMPS's granular styles cannot express (the flat floor of
// the base pour) and std::runtime_error when a file cannot be written.
LammpsFiles write_lammps_export(const Grains& g, const Physics& physics, std::int64_t step, const std::string& dir,
                                const LammpsExportOptions& options = {});

}  // namespace vibrochute
