#pragma once
// `vibrochute run` with run.engine = "lammps" (issue 20): LAMMPS steps the grains, this engine's code
// observes them. For scenes beyond one core: LAMMPS (pair gran/hooke/history, the engine the paper
// used) under MPI, decomposed in x and y only (`processors * * 1`, as its chute benchmark requires).
//
// How: the set-up is the engine's own (base, packing or warm start, make_simulation), exported as a
// LAMMPS data file and a driven script (io/lammps_export.hpp). `lmp` runs as a co-process reading
// commands on stdin (app/lammps_process.hpp). The driver keeps a mirror Simulation of the same grains
// and asks the run's observers (app/run_observers.hpp) for the next step at which anything is due —
// a time-series row, a cycle probe of v̄_x, a detector check, a profile snapshot, a frame, the end —
// tells LAMMPS to run to that step, gathers the flowing grains there (write_dump,
// sorted by id, 17 digits), puts them into the mirror (base at z_b(t), contacts re-found), and calls
// the observers on the mirror as the engine's own run does after every step. So the verdicts, the
// sampling at whole-cycle phases, the run file and everything downstream (reduce, figures, claims)
// are the same code for both engines.
//
// What differs, documented in the run file (root attributes engine, engine_version, ranks) and README:
// - LAMMPS starts with every tangential spring at zero (a data file cannot hold them); a warm start's
//   springs are dropped, and the run file's /final holds none.
// - No energy ledger (LAMMPS keeps none that books the same terms): /timeseries has no ledger columns.
// - /timeseries/contacts and max_overlap are found on the gathered state; neighbor_builds counts
//   the gathers, not LAMMPS's rebuilds. The guards check the gathered state only.
// - cpu_seconds: the driver's CPU plus wall time x ranks (LAMMPS busy throughout).
// - Checkpoints: OUT.checkpoint (the mirror and the observers) beside a LAMMPS restart file of the
//   same step in OUT.lammps/ (write_restart keeps contact history); the same command resumes, not bit
//   for bit: LAMMPS evaluates granular forces at a restart with full-step velocities (read_restart doc).
// - The coarse-dt approach: the observers switch the mirror's clock, the driver tells LAMMPS (timestep,
//   and the base motion restated from the switch on).
// Refused (exit 2): no `lmp`, no `mpirun` for ranks > 1, more ranks than cores without
// --oversubscribe, --threads, run.reorder (scene validation).
#include "app/run.hpp"
#include "scene/scene.hpp"

namespace vibrochute {

// $VIBROCHUTE_LMP, else `lmp` on PATH; $VIBROCHUTE_MPIRUN, else `mpirun` on PATH. Throw SceneError
// (exit 2) naming what is missing.
std::string find_lmp_program();
std::string find_mpirun_program();

RunSummary run_scene_on_lammps(const Scene& scene, const RunOptions& options);

}  // namespace vibrochute
