#pragma once
// SIGTERM (Slurm's time limit, `scancel`), SIGINT and SIGUSR1 ask a run to checkpoint and stop
// (app/run.cpp): while a ScopedStopSignals lives they set a flag the run polls once a step. Scopes
// nest (run_scene holds one from its set-up on, its loop another): the flag is cleared only when the
// outermost is made, so a signal during set-up stops the run at its first step, with a checkpoint,
// instead of killing it. A second SIGINT (Ctrl-C again) kills the run.
#include <csignal>

namespace vibrochute {

class ScopedStopSignals {
 public:
  ScopedStopSignals();
  ~ScopedStopSignals();
  ScopedStopSignals(const ScopedStopSignals&) = delete;
  ScopedStopSignals& operator=(const ScopedStopSignals&) = delete;

 private:
  struct sigaction old_term_ {
  }, old_int_{}, old_usr1_{};
};

// A stop signal arrived since the ScopedStopSignals was made.
bool stop_requested();

}  // namespace vibrochute
