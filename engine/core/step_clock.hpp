#pragma once
// Steps <-> time for a run whose time step changes once: the coarse-dt approach (scene [approach],
// app/run_observers.cpp makes the switch) steps the transient at approach.dt and the rest at run.dt. Up to switch_step
// the step is dt0, from it dt1. Without a switch step_at(t) = llround(t / dt0) and time_at(s) = s dt0 exactly, so a run
// that never switches keeps every bit it had before clocks existed.
#include <cmath>
#include <cstdint>
#include <limits>

namespace vibrochute {

struct StepClock {
  double dt0 = 0;
  std::int64_t switch_step = std::numeric_limits<std::int64_t>::max();
  double switch_time = std::numeric_limits<double>::infinity();
  double dt1 = 0;

  StepClock() = default;
  explicit StepClock(double dt) : dt0(dt) {}

  bool switched() const { return switch_step != std::numeric_limits<std::int64_t>::max(); }
  double dt_at(std::int64_t step) const { return step < switch_step ? dt0 : dt1; }
  double time_at(std::int64_t step) const {
    return step < switch_step ? static_cast<double>(step) * dt0
                              : switch_time + static_cast<double>(step - switch_step) * dt1;
  }
  // The step nearest to time t.
  std::int64_t step_at(double t) const {
    return t < switch_time ? std::llround(t / dt0) : switch_step + std::llround((t - switch_time) / dt1);
  }
  // The first step of the current segment: 0, or the switch (periodic events count from it).
  std::int64_t segment_start(std::int64_t step) const { return step < switch_step ? 0 : switch_step; }
  // This clock with the step dt from `step` on.
  StepClock switched_at(std::int64_t step, double dt) const {
    StepClock c = *this;
    c.switch_time = time_at(step);
    c.switch_step = step;
    c.dt1 = dt;
    return c;
  }
};

}  // namespace vibrochute
