#include "app/run.hpp"

#include <cstdio>
#include <filesystem>
#include <optional>

#include "app/lammps_run.hpp"
#include "app/make_simulation.hpp"
#include "app/progress.hpp"
#include "app/run_checkpoint.hpp"
#include "app/run_file.hpp"
#include "app/run_loop.hpp"
#include "app/run_observers.hpp"
#include "app/stop_signals.hpp"
#include "io/base_file.hpp"
#include "io/warm_start.hpp"
#include "setup/bumpy_base.hpp"
#include "sim/simulation.hpp"

namespace vibrochute {

// Set-up, resume, the loop, the run file: each step's observers in app/run_observers.hpp, the
// checkpoint in app/run_checkpoint.hpp, the files in app/run_file.hpp.
RunSummary run_scene(const Scene& scene, const RunOptions& options) {
  // From here on a stop signal is kept, not fatal: the set-up (a base poured, a checkpoint read) can
  // take seconds, and scancel or Slurm's time limit may come then; the loop stops at its first step.
  const ScopedStopSignals stop_signals;
  if (scene.run.engine == "lammps") return run_scene_on_lammps(scene, options);  // LAMMPS steps, we observe
  // ---- Set-up: the base, the flowing grains (a packing, or a warm start's), the physics.
  RunSetUp setup = set_up_run(scene);
  const TimeStepAdvice& advice = setup.advice;
  const BumpyBase& base = setup.base;
  std::optional<WarmStart>& warm = setup.warm;
  // The energy ledger: columns of /timeseries. The coarse-dt approach: the transient at approach.dt,
  // run.dt from the sampler's verdict on (RunObservers makes the switch).
  const SimulationOptions how{
      .ledger = options.ledger, .dt = scene.start_dt(), .threads = options.threads, .progress = true};
  Simulation sim = warm ? make_simulation(scene, std::move(warm->grains), how)  // start_warm needs the rest of it
                        : make_simulation(scene, base, how);
  RunObservers observers(scene, sim, options.out);

  // ---- Resume from this run's checkpoint if it holds the same scene; otherwise start at t = 0.
  const std::string checkpoint = options.out + ".checkpoint";
  const std::string scene_text = to_toml(scene);
  std::optional<RunCosts> before;
  if (options.checkpoint_seconds > 0) before = resume_run(checkpoint, scene_text, sim, observers);
  if (before) {
    std::fprintf(stderr, "resuming %s from its checkpoint at t = %g (step %lld)\n", options.out.c_str(), sim.time(),
                 static_cast<long long>(sim.steps()));
  } else {
    before = RunCosts{};
    observers.start();
    if (warm)
      start_warm(sim, *warm);
    else
      sim.setup();
    observers.after_step(sim);
  }

  // ---- The loop: step, observe, guard, checkpoint, report progress (app/run_loop.hpp).
  RunLoop loop(scene, options, sim, *before);
  // The starting state is checked too: an overlapping initial pair stops the run at its step 0.
  loop.guard(sim);
  // run.duration in steps of the current clock (a switch changes it).
  while (sim.steps() < sim.clock().step_at(scene.run.duration) && !observers.finished()) {
    try {
      sim.step();
    } catch (const std::exception& e) {
      loop.stop_on(step_failure(sim, e), sim);
    }
    observers.after_step(sim);
    if (sim.steps() % scene.guard.check_interval == 0) loop.guard(sim);
    // Any step resumes bit for bit.
    loop.checkpoint_if_due(sim, checkpoint,
                           [&] { write_run_checkpoint(checkpoint, scene_text, loop.costs(), sim, observers); });
    if (sim.steps() % 2000 == 0) loop.report(sim);
  }

  // ---- The summary and the run file.
  const RunSummary sum =
      finish_run(sim, observers, sim.steps() - loop.first_step(), loop.elapsed(), sim.kernel_name(), loop.line());
  const RunCosts total{before->wall_seconds + sum.wall_seconds, loop.costs().cpu_seconds};  // the summary's wall time
  write_run_file(scene, options,
                 RunRecord{sum, total, advice.collision_time, warm ? &*warm : nullptr, "vibrochute", "", 1}, sim, base,
                 observers);
  std::filesystem::remove(checkpoint);  // the run file now holds everything
  observers.remove_segments();
  return sum;
}

void build_base_file(const Scene& scene, const std::string& out, const std::string& command_line) {
  ProgressLine line("base pour", scene.base.max_pour_time, scene.run.progress);
  auto base = build_bumpy_base(scene, [&](double t, double) { line.update(t, 0); });
  line.finish("done");
  write_base_file(out, base, scene, Provenance{command_line, "base"});
}

}  // namespace vibrochute
