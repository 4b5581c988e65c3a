#pragma once
// What the two run loops keep alike (app/run.cpp steps the engine, app/lammps_run.cpp drives LAMMPS):
// the guards and the last state they passed, the stop signals, the progress line, the costs so far.
#include <chrono>
#include <cstdint>
#include <optional>
#include <string>

#include "app/progress.hpp"
#include "app/run.hpp"
#include "app/stop_signals.hpp"
#include "io/warm_start.hpp"
#include "observe/guards.hpp"
#include "scene/scene.hpp"
#include "scene/time_step.hpp"
#include "setup/bumpy_base.hpp"
#include "sim/simulation.hpp"

namespace vibrochute {

// What a run starts from, both engines alike: the time-step advice (its warnings printed), the base (read or
// poured), and a warm start's predecessor (io/warm_start.hpp) when run.from names one.
struct RunSetUp {
  TimeStepAdvice advice;
  BumpyBase base;
  std::optional<WarmStart> warm;
};
RunSetUp set_up_run(const Scene& scene);

class RunLoop {
 public:
  // `before`: the costs of the sittings before this one (a resumed run's); `busy_cores`: cores kept busy
  // outside this process per wall second (LAMMPS's ranks), counted into cpu_seconds.
  RunLoop(const Scene& scene, const RunOptions& options, const Simulation& sim, RunCosts before, int busy_cores = 0);

  // Checks the guards on sim's state: a breach writes OUT.breach.h5 (the last good state and this one) and
  // throws GuardError; otherwise this state becomes the last good one.
  void guard(const Simulation& sim);
  // Throws GuardError for a breach found elsewhere (a step that failed), as guard does.
  [[noreturn]] void stop_on(const GuardBreach& breach, const Simulation& sim) const;

  // Checkpoints (app/run_checkpoint.hpp): `write()` on schedule (options.checkpoint_seconds of wall time),
  // or at once when a stop signal (SIGTERM from Slurm, SIGINT, SIGUSR1) asks for one; then a stop ends
  // the run with RunInterrupted, naming `path`, which the same command resumes.
  template <class Write>
  void checkpoint_if_due(const Simulation& sim, const std::string& path, Write&& write) {
    const bool stop = stop_requested();
    if (options_.checkpoint_seconds > 0 && (stop || elapsed() - last_checkpoint_ >= options_.checkpoint_seconds)) {
      write();
      last_checkpoint_ = elapsed();
      if (stop)
        throw RunInterrupted("stopped by a signal at t = " + std::to_string(sim.time()) + "; the checkpoint " + path +
                             " resumes it");
    }
    if (stop && options_.checkpoint_seconds <= 0) throw RunInterrupted("stopped by a signal (no checkpoint)");
  }

  double elapsed() const;  // wall seconds of this sitting
  RunCosts costs() const;  // of the whole run so far
  // The progress line, at sim's time, with the speed since this sitting began.
  void report(const Simulation& sim);
  ProgressLine& line() { return line_; }
  std::int64_t first_step() const { return first_; }

 private:
  const Scene& scene_;
  const RunOptions& options_;
  Guards guards_;
  Grains last_good_;
  std::int64_t last_good_step_;
  ScopedStopSignals signals_;
  ProgressLine line_;
  RunCosts before_;
  int busy_cores_;
  std::int64_t first_;
  double last_checkpoint_ = 0;
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
  double cpu_start_ = process_cpu_seconds();
};

}  // namespace vibrochute
