#include "app/run.hpp"

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <optional>
#include <sstream>

#include "app/lammps_run.hpp"
#include "app/make_simulation.hpp"
#include "app/progress.hpp"
#include "app/run_checkpoint.hpp"
#include "app/run_file.hpp"
#include "app/run_observers.hpp"
#include "app/stop_signals.hpp"
#include "io/base_file.hpp"
#include "io/warm_start.hpp"
#include "observe/guards.hpp"
#include "scene/time_step.hpp"
#include "setup/base_holes.hpp"
#include "setup/bumpy_base.hpp"
#include "sim/simulation.hpp"

namespace vibrochute {

// Set-up, resume, the loop, the run file: each step's observers in app/run_observers.hpp, the
// checkpoint in app/run_checkpoint.hpp, the files in app/run_file.hpp.
RunSummary run_scene(const Scene& scene, const RunOptions& options) {
  if (scene.run.engine == "lammps") return run_scene_on_lammps(scene, options);  // LAMMPS steps, we observe
  // ---- Set-up: the base, the flowing grains (a packing, or a warm start's), the physics.
  const auto advice = advise_time_step(scene);
  if (scene.approach.on())
    std::fprintf(stderr, "approach: the transient at dt = %g (t_c/%.0f), run.dt = %g from the verdict + %g on\n",
                 scene.approach.dt, advice.collision_time / scene.approach.dt, scene.run.dt, scene.approach.settle);
  if (scene.run.dt > advice.accuracy_limit)
    std::fprintf(stderr, "warning: run.dt = %g is above t_c/50 = %g: collisions are resolved by fewer than 50 steps\n",
                 scene.run.dt, advice.accuracy_limit);
  const BumpyBase base = scene_base(scene, /*progress=*/true);
  // A warm start (io/warm_start.hpp) takes the flowing grains from a finished run instead.
  std::optional<WarmStart> warm;
  if (!scene.run.from.empty()) {
    warm = load_warm_start(scene, base);     // its refusals (another box, base, N) name the predecessor first
    require_base_holds_grains(scene, base);  // a cold start's make_simulation checks it
  }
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

  // ---- The loop: step, observe, guard, checkpoint, report progress.
  Guards guards(guard_limits(scene));
  Grains last_good = sim.grains();
  std::int64_t last_good_step = sim.steps();
  ScopedStopSignals signals;
  ProgressLine line(options.label, scene.run.duration, scene.run.progress);
  const auto start = std::chrono::steady_clock::now();
  auto elapsed = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(); };
  const double cpu_start = process_cpu_seconds();
  auto costs = [&] {
    return RunCosts{before->wall_seconds + elapsed(), before->cpu_seconds + process_cpu_seconds() - cpu_start};
  };
  double last_checkpoint = 0;
  const std::int64_t first = sim.steps();
  auto stop_on = [&](const GuardBreach& breach) {
    const std::string path = options.out + ".breach.h5";
    write_breach_file(path, scene, options, last_good, last_good_step, sim, breach.message());
    throw GuardError(breach.message() + "; the states before and at the breach are in " + path);
  };
  // The starting state is checked too: an overlapping initial pair stops the run at its step 0.
  if (auto breach = guards.check(sim)) stop_on(*breach);
  // run.duration in steps of the current clock (a switch changes it).
  while (sim.steps() < sim.clock().step_at(scene.run.duration) && !observers.finished()) {
    try {
      sim.step();
    } catch (const std::exception& e) {
      stop_on(step_failure(sim, e));
    }
    observers.after_step(sim);
    if (sim.steps() % scene.guard.check_interval == 0) {
      if (auto breach = guards.check(sim)) stop_on(*breach);
      last_good = sim.grains();
      last_good_step = sim.steps();
    }
    // Checkpoints (app/run_checkpoint.hpp; any step resumes bit for bit): on schedule, or at once when
    // a stop signal (SIGTERM from Slurm, SIGINT, SIGUSR1) asks for one.
    const bool stop = stop_requested();
    if (options.checkpoint_seconds > 0 && (stop || elapsed() - last_checkpoint >= options.checkpoint_seconds)) {
      write_run_checkpoint(checkpoint, scene_text, costs(), sim, observers);
      last_checkpoint = elapsed();
      if (stop)
        throw RunInterrupted("stopped by a signal at t = " + std::to_string(sim.time()) + "; the checkpoint " +
                             checkpoint + " resumes it");
    }
    if (stop && options.checkpoint_seconds <= 0) throw RunInterrupted("stopped by a signal (no checkpoint)");
    if (sim.steps() % 2000 == 0) {
      const double el = elapsed();
      line.update(sim.time(), el > 0 ? static_cast<double>(sim.steps() - first) / el : 0);
    }
  }

  // ---- The summary and the run file.
  const RunSummary sum = finish_run(sim, observers, sim.steps() - first, elapsed(), sim.kernel_name(), line);
  const RunCosts total{before->wall_seconds + sum.wall_seconds, costs().cpu_seconds};  // the wall time the summary says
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
