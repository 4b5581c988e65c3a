// The steady-state detector on synthetic series of v̄_x(t) with known character: a flow that settles,
// one that stops, one that accelerates, and a slow relaxation that must not be taken for acceleration.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <numbers>

#include "core/rng.hpp"
#include "observe/steady_state.hpp"

using namespace vibrochute;

namespace {
struct Series {
  std::vector<double> t, v;
};

// v(t) = shape(t) + correlated noise (AR(1) with correlation time 1 and the given amplitude), every 0.1.
Series make(double t_end, const std::function<double(double)>& shape, double noise, std::uint64_t seed) {
  Rng rng(seed);
  Series s;
  const double dt = 0.1, a = std::exp(-dt / 1.0);
  double e = 0;
  for (int k = 0; k * dt <= t_end + 1e-9; ++k) {
    const double u1 = 1.0 - rng.uniform(), u2 = rng.uniform();
    const double g = std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * std::numbers::pi * u2);
    e = a * e + std::sqrt(1 - a * a) * g;
    s.t.push_back(k * dt);
    s.v.push_back(shape(k * dt) + noise * e);
  }
  return s;
}

// The verdicts a run would get, checking every 5 time units: the first non-transient one.
SteadyVerdict first_verdict(const Series& s, const SteadyCriteria& c = {}) {
  SteadyVerdict v;
  for (double now = c.start_time; now <= s.t.back() + 1e-9; now += c.check_interval) {
    const auto n = static_cast<std::size_t>(std::llround(now / 0.1)) + 1;
    const std::vector<double> t(s.t.begin(), s.t.begin() + static_cast<std::ptrdiff_t>(n));
    const std::vector<double> x(s.v.begin(), s.v.begin() + static_cast<std::ptrdiff_t>(n));
    v = classify_flow(t, x, c);
    if (v.state != FlowState::transient) return v;
  }
  return v;
}
}  // namespace

TEST(SteadyState, MserFindsTheEndOfAStepTransient) {
  std::vector<double> x(2000);
  for (std::size_t k = 0; k < x.size(); ++k) x[k] = (k < 300 ? 5.0 : 1.0) + 0.01 * std::sin(0.7 * k);
  const auto m = mser(x, 5, 1);
  EXPECT_TRUE(m.accepted);
  EXPECT_NEAR(static_cast<double>(m.truncation), 300.0, 5.0);
  std::vector<double> ramp(2000);
  for (std::size_t k = 0; k < ramp.size(); ++k) ramp[k] = 0.01 * k;
  EXPECT_FALSE(mser(ramp, 5, 10).accepted) << "a ramp has no steady part";
}

TEST(SteadyState, SettlingFlowIsSteadyOnlyAfterItsTransient) {
  const auto s = make(600, [](double t) { return 2.5 * (1 - std::exp(-t / 40)); }, 0.03, 1);
  const auto v = first_verdict(s);
  ASSERT_EQ(v.state, FlowState::steady) << v.reason;
  // Within 1 % of the final value only after 40 ln 100 = 184; MSER's rule needs twice its transient.
  EXPECT_GT(v.time, 150.0);
  EXPECT_LT(v.time, 500.0);
  EXPECT_NEAR(v.mean, 2.5, 0.03);
  EXPECT_GT(v.truncation_time, 60.0);
}

TEST(SteadyState, StoppingFlowIsStopping) {
  const auto s = make(300, [](double t) { return 1.5 * std::exp(-t / 8); }, 1e-4, 2);
  const auto v = first_verdict(s);
  EXPECT_EQ(v.state, FlowState::stopping) << v.reason;
  EXPECT_LT(v.time, 80.0);
}

TEST(SteadyState, DeceleratingToRestIsStoppingNotSteady) {
  // A flow that runs down to rest at t = 35 (as at 20 deg): no steady verdict on the way down.
  const auto s = make(200, [](double t) { return t < 35 ? 0.9 * std::pow(1 - t / 35, 2) : 0.0; }, 1e-3, 6);
  const auto v = first_verdict(s);
  EXPECT_EQ(v.state, FlowState::stopping) << v.reason << " at t = " << v.time;
  EXPECT_LT(v.time, 70.0);
}

TEST(SteadyState, AcceleratingFlowIsAccelerating) {
  const auto s = make(300, [](double t) { return 1.5 + 0.03 * t; }, 0.05, 3);
  const auto v = first_verdict(s);
  EXPECT_EQ(v.state, FlowState::accelerating) << v.reason;
  EXPECT_LE(v.time, 100.0);
  EXPECT_NEAR(v.slope, 0.03, 0.01);
}

TEST(SteadyState, SlowRelaxationIsNotAcceleration) {
  // tau = 100, amplitude 5: slopes of 0.05 falling below accel_threshold only at t = 160, decaying by
  // e^{-50/100} = 0.61 over three windows (the vibrated base at 26 deg looks like this): a transient,
  // then steady, never accelerating.
  const auto s = make(1200, [](double t) { return 5.0 * (1 - std::exp(-t / 100)); }, 0.03, 4);
  const auto v = first_verdict(s);
  EXPECT_EQ(v.state, FlowState::steady) << v.reason << " at t = " << v.time;
}

TEST(SteadyState, NothingBeforeTheStartTime) {
  const auto s = make(15, [](double) { return 0.0; }, 0.0, 5);
  SteadyCriteria c;
  EXPECT_EQ(classify_flow(s.t, s.v, c).state, FlowState::transient);
}
