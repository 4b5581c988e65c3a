// Stop signals (app/stop_signals.hpp): a signal that arrives while a run sets up (run_scene's scope)
// is still there when its loop installs its own scope, so the run stops at its first step with a
// checkpoint rather than being killed or running on; a new outermost scope starts clear; a second Ctrl-C kills.
#include "app/stop_signals.hpp"

#include <gtest/gtest.h>

#include <csignal>
#include <cstdlib>

using namespace vibrochute;

TEST(StopSignals, ASignalDuringSetUpReachesTheLoop) {
  const ScopedStopSignals set_up;
  EXPECT_FALSE(stop_requested());
  std::raise(SIGTERM);  // scancel while the base is poured
  EXPECT_TRUE(stop_requested());
  {
    const ScopedStopSignals loop;
    EXPECT_TRUE(stop_requested()) << "the loop's own scope forgot the stop asked for during set-up";
    std::raise(SIGUSR1);  // still caught, not fatal
  }
  EXPECT_TRUE(stop_requested());
}

TEST(StopSignals, ANewRunStartsClear) {
  {
    const ScopedStopSignals first;
    std::raise(SIGINT);
    EXPECT_TRUE(stop_requested());
  }
  const ScopedStopSignals next;
  EXPECT_FALSE(stop_requested()) << "a stop of the run before leaked into the next";
}

TEST(StopSignals, ASecondCtrlCKills) {
  EXPECT_EXIT(
      {
        const ScopedStopSignals run;
        std::raise(SIGINT);
        if (!stop_requested()) std::_Exit(3);
        std::raise(SIGINT);
        std::_Exit(0);
      },
      testing::KilledBySignal(SIGINT), "");
}
