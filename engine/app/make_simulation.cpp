#include "app/make_simulation.hpp"

#include <string>
#include <utility>

#include "app/progress.hpp"
#include "io/base_file.hpp"
#include "setup/base_holes.hpp"
#include "setup/initial_packing.hpp"

namespace vibrochute {

BumpyBase scene_base(const Scene& scene, bool progress) {
  if (!scene.base.file.empty()) return read_base_file(scene.base.file);
  if (!progress) return build_bumpy_base(scene);
  ProgressLine line("base pour", scene.base.max_pour_time, scene.run.progress);
  auto base = build_bumpy_base(scene, [&](double t, double) { line.update(t, 0); });
  line.finish("done: " + std::to_string(base.size()) + " base grains");
  return base;
}

Simulation make_simulation(const Scene& scene, const BumpyBase& base, const SimulationOptions& options) {
  require_base_holds_grains(scene, base);  // before a grain is placed: a leaking base is refused, not run
  if (!options.progress) return make_simulation(scene, make_initial_grains(scene, base), options);
  ProgressLine line("dense settle", scene.grains.dense_settle_time, scene.run.progress);
  return make_simulation(scene, make_initial_grains(scene, base, [&](double t) { line.update(t, 0); }), options);
}

Simulation make_simulation(const Scene& scene, Grains grains, const SimulationOptions& options) {
  Physics physics = physics_from_scene(scene);
  physics.ledger = options.ledger;  // the energy ledger (sim/energy_ledger.hpp)
  if (options.dt > 0) physics.dt = options.dt;
  Simulation sim(std::move(grains), physics);
  sim.set_threads(options.threads);
  return sim;
}

}  // namespace vibrochute
