#pragma once
// One way from a scene to a Simulation: the base (base.file, or poured), the flowing grains (the
// scene's packing, or given), the physics (physics_from_scene) and how it is run. `run`,
// `export-lammps`, the benches and the tests assemble theirs here, not by hand.
#include "core/grains.hpp"
#include "scene/scene.hpp"
#include "setup/bumpy_base.hpp"
#include "sim/simulation.hpp"

namespace vibrochute {

struct SimulationOptions {
  bool ledger = false;    // keep the energy ledger (`run` does, unless --no-ledger)
  double dt = 0;          // the time step; 0: run.dt (`run` starts at scene.start_dt(), the approach's)
  int threads = 1;        // cores per step (core/team.hpp): the same bits for any count
  bool progress = false;  // progress lines for the base pour and the dense settle (run.progress)
};

// The scene's base: read from base.file, or poured.
BumpyBase scene_base(const Scene& scene, bool progress = false);

// The scene's flowing grains placed on `base` (its packing), the base grains after them, and the
// scene's physics: ready for setup(), a warm start or a checkpoint.
Simulation make_simulation(const Scene& scene, const BumpyBase& base, const SimulationOptions& options = {});
// The same with the grains given (a warm start's, a run file's /final).
Simulation make_simulation(const Scene& scene, Grains grains, const SimulationOptions& options = {});

}  // namespace vibrochute
