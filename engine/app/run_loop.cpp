#include "app/run_loop.hpp"

#include <cstdio>

#include "app/make_simulation.hpp"
#include "app/run_file.hpp"
#include "setup/base_holes.hpp"

namespace vibrochute {

RunSetUp set_up_run(const Scene& scene) {
  RunSetUp s{advise_time_step(scene), {}, std::nullopt};
  if (scene.approach.on())
    std::fprintf(stderr, "approach: the transient at dt = %g (t_c/%.0f), run.dt = %g from the verdict + %g on\n",
                 scene.approach.dt, s.advice.collision_time / scene.approach.dt, scene.run.dt, scene.approach.settle);
  if (scene.run.dt > s.advice.accuracy_limit)
    std::fprintf(stderr, "warning: run.dt = %g is above t_c/50 = %g: collisions are resolved by fewer than 50 steps\n",
                 scene.run.dt, s.advice.accuracy_limit);
  s.base = scene_base(scene, /*progress=*/true);
  // A warm start takes the flowing grains from a finished run instead.
  if (!scene.run.from.empty()) {
    s.warm = load_warm_start(scene, s.base);   // its refusals (another box, base, N) name the predecessor first
    require_base_holds_grains(scene, s.base);  // a cold start's make_simulation checks it
  }
  return s;
}

RunLoop::RunLoop(const Scene& scene, const RunOptions& options, const Simulation& sim, RunCosts before, int busy_cores)
    : scene_(scene),
      options_(options),
      guards_(guard_limits(scene)),
      last_good_(sim.grains()),
      last_good_step_(sim.steps()),
      line_(options.label, scene.run.duration, scene.run.progress),
      before_(before),
      busy_cores_(busy_cores),
      first_(sim.steps()) {}

void RunLoop::guard(const Simulation& sim) {
  if (auto breach = guards_.check(sim)) stop_on(*breach, sim);
  last_good_ = sim.grains();
  last_good_step_ = sim.steps();
}

void RunLoop::stop_on(const GuardBreach& breach, const Simulation& sim) const {
  const std::string path = options_.out + ".breach.h5";
  write_breach_file(path, scene_, options_, last_good_, last_good_step_, sim, breach.message());
  throw GuardError(breach.message() + "; the states before and at the breach are in " + path);
}

double RunLoop::elapsed() const {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
}

RunCosts RunLoop::costs() const {
  const double wall = elapsed();
  return RunCosts{before_.wall_seconds + wall,
                  before_.cpu_seconds + process_cpu_seconds() - cpu_start_ + wall * busy_cores_};
}

void RunLoop::report(const Simulation& sim) {
  const double el = elapsed();
  line_.update(sim.time(), el > 0 ? static_cast<double>(sim.steps() - first_) / el : 0);
}

}  // namespace vibrochute
