#include "app/stop_signals.hpp"

#include <csignal>

namespace vibrochute {
namespace {
volatile std::sig_atomic_t g_stop = 0;
// A second Ctrl-C kills the run (a set-up can take a while before the loop sees the first).
extern "C" void on_stop_signal(int signal) {
  if (g_stop != 0 && signal == SIGINT) {
    std::signal(SIGINT, SIG_DFL);
    std::raise(SIGINT);
    return;
  }
  g_stop = 1;
}
// Scopes alive: only the outermost starts with the flag clear, so that a stop asked for while a run
// sets up (run_scene's scope) still stops it once its loop (RunLoop's scope) begins.
int g_depth = 0;
}  // namespace

ScopedStopSignals::ScopedStopSignals() {
  if (g_depth++ == 0) g_stop = 0;
  struct sigaction sa {};
  sa.sa_handler = on_stop_signal;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGTERM, &sa, &old_term_);
  sigaction(SIGINT, &sa, &old_int_);
  sigaction(SIGUSR1, &sa, &old_usr1_);
}

ScopedStopSignals::~ScopedStopSignals() {
  --g_depth;
  sigaction(SIGTERM, &old_term_, nullptr);
  sigaction(SIGINT, &old_int_, nullptr);
  sigaction(SIGUSR1, &old_usr1_, nullptr);
}

bool stop_requested() { return g_stop != 0; }

}  // namespace vibrochute
