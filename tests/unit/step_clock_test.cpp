// The clock of a run whose time step changes once (core/step_clock.hpp, the coarse-dt approach).
#include "core/step_clock.hpp"

#include <gtest/gtest.h>

#include <cmath>

using vibrochute::StepClock;

// Without a switch the clock is the old arithmetic, bit for bit: runs without an approach keep
// their trajectories, schedules and files.
TEST(StepClock, UnswitchedIsStepsTimesDt) {
  const double dt = 5e-5;
  const StepClock c(dt);
  EXPECT_FALSE(c.switched());
  for (std::int64_t s : {0LL, 1LL, 833LL, 12345677LL, 60000000LL}) EXPECT_EQ(c.time_at(s), static_cast<double>(s) * dt);
  for (double t : {0.0, 0.025, 1.0 / 3.0, 20.0, 966.6666666, 3000.0}) EXPECT_EQ(c.step_at(t), std::llround(t / dt));
  EXPECT_EQ(c.segment_start(123456), 0);
}

TEST(StepClock, SwitchedKeepsTimeContinuousAndCountsInTheNewStep) {
  const StepClock coarse(2e-4);
  const StepClock c = coarse.switched_at(50000, 5e-5);  // t = 10
  EXPECT_TRUE(c.switched());
  EXPECT_DOUBLE_EQ(c.switch_time, 10.0);
  EXPECT_EQ(c.time_at(49999), coarse.time_at(49999));  // before the switch, nothing changed
  EXPECT_EQ(c.time_at(50000), c.switch_time);
  EXPECT_DOUBLE_EQ(c.time_at(50000 + 20000), 11.0);  // 20000 steps of 5e-5
  EXPECT_EQ(c.step_at(9.0), 45000);                  // coarse steps before
  EXPECT_EQ(c.step_at(11.0), 70000);                 // fine steps after
  EXPECT_EQ(c.dt_at(49999), 2e-4);
  EXPECT_EQ(c.dt_at(50000), 5e-5);
  EXPECT_EQ(c.segment_start(49999), 0);
  EXPECT_EQ(c.segment_start(60000), 50000);
  for (std::int64_t s = 50000; s < 50100; ++s) EXPECT_EQ(c.step_at(c.time_at(s)), s);
}
