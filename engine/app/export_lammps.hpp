#pragma once
// `vibrochute export-lammps`: an engine state of a scene, written for LAMMPS (io/lammps_export.hpp).
// The state is either built here (the scene's base and initial packing, run for `time`) or read
// from a run file's /final group.
#include <cstdint>
#include <string>

#include "io/lammps_export.hpp"
#include "scene/scene.hpp"
#include "sim/simulation.hpp"

namespace vibrochute {

// The scene's flow after `time` (rounded to whole steps of run.dt), from its base and initial
// packing as `vibrochute run` builds them.
Simulation flow_state(const Scene& scene, double time);

// The state a run file ends with: /final (flowing grains) and /base (base rest positions), at the
// step /final@step, with the physics of `scene`. The run file keeps no contact history.
Simulation state_from_run_file(const Scene& scene, const std::string& run_file);

// The state as a new Simulation whose contact history is empty: what LAMMPS starts from when it
// reads the exported data file. Forces are those of the set-up evaluation (springs at zero).
Simulation without_history(const Simulation& sim);

// Writes the state in a run file's layout (/final, /base, provenance), so that
// state_from_run_file gives it back bit for bit: the engine's side of an exported state.
void write_state_file(const std::string& path, const Simulation& sim, const Scene& scene,
                      const std::string& command_line = "");

struct ExportLammpsRequest {
  std::string dir = "lammps";
  std::string from;        // run file; empty: build the state with flow_state(scene, time)
  double time = 0;         // simulated time before the export (build mode)
  std::string save_state;  // also write the state here (write_state_file); empty: don't
  std::string command_line;
  LammpsExportOptions options;
};

LammpsFiles export_lammps(const Scene& scene, const ExportLammpsRequest& request);

}  // namespace vibrochute
