// The steady-state detector on synthetic series of cycle-averaged v̄_x(t) with known character: plateaus
// reached at known times, slow creeps, exponential approaches, flows that stop and that accelerate.
// The noise is AR(1) on 1-time-unit blocks, with the two regimes measured on the paper's scene
// (cycle-averaged v̄_x about a cubic trend, tests/data/steady/): the fixed base at 26 deg, 2.7 % of
// v̄_x with tau_int = 6; vibrated bases, 0.33-0.37 % with tau_int = 1.4-6.4 (taken as 0.4 % and 6).
#include "observe/steady_state.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <numbers>

#include "core/rng.hpp"
#include "observe/cycle_average.hpp"

using namespace vibrochute;

namespace {
struct Series {
  std::vector<double> t, v;
};

struct Noise {
  double relative, tau_int;  // of the 1-unit block means
};
constexpr Noise kFixed{0.027, 6.0}, kVibrated{0.004, 6.0};

// v(t) = shape(t) (1 + relative e(t)) with e an AR(1) of unit variance and the given tau_int.
Series make(double t_end, const std::function<double(double)>& shape, Noise noise, std::uint64_t seed) {
  Rng rng(seed);
  Series s;
  const double a = (noise.tau_int - 1) / (noise.tau_int + 1);
  const double rel_noise = noise.relative;
  auto normal = [&] {
    const double u1 = 1.0 - rng.uniform(), u2 = rng.uniform();
    return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * std::numbers::pi * u2);
  };
  double e = normal();
  for (int k = 0; k + 0.5 <= t_end; ++k) {
    e = a * e + std::sqrt(1 - a * a) * normal();
    const double t = k + 0.5;
    s.t.push_back(t);
    s.v.push_back(shape(t) * (1 + rel_noise * e));
  }
  return s;
}

// The first verdict a run would take (not transient, not relaxing), checking every 5 time units.
SteadyVerdict first_verdict(const Series& s, const SteadyCriteria& c = steady_criteria(Scene{})) {
  SteadyVerdict v;
  for (double now = c.start_time; now <= s.t.back() + 0.5 + 1e-9; now += c.check_interval) {
    const auto n = static_cast<std::size_t>(std::llround(now));
    const std::vector<double> t(s.t.begin(), s.t.begin() + static_cast<std::ptrdiff_t>(n));
    const std::vector<double> x(s.v.begin(), s.v.begin() + static_cast<std::ptrdiff_t>(n));
    v = classify_flow(t, x, c);
    if (v.state != FlowState::transient && v.state != FlowState::relaxing) return v;
  }
  return v;
}

// A landing on the plateau p at T with zero slope there: p - a (1 - t/T)^2 before, p after.
std::function<double(double)> landing(double p, double a, double T) {
  return [=](double t) { return t < T ? p - a * (1 - t / T) * (1 - t / T) : p; };
}

// A plateau reached at T (landing from half its value): steady within T + `windows` windows, only once
// within the tolerance of the plateau, its mean right within 3 standard errors.
void expect_confirmed(double plateau, Noise noise, double windows) {
  const SteadyCriteria c = steady_criteria(Scene{});
  for (double T : {100.0, 300.0, 600.0}) {
    for (std::uint64_t seed = 1; seed <= 10; ++seed) {
      const auto shape = landing(plateau, 0.5 * plateau, T);
      const auto s = make(T + (windows + 1) * c.window, shape, noise, seed);
      const auto v = first_verdict(s, c);
      ASSERT_EQ(v.state, FlowState::steady) << "T = " << T << " seed " << seed << ": " << v.reason;
      EXPECT_LE(v.time, T + windows * c.window + 1e-9) << "T = " << T << " seed " << seed << ": " << v.reason;
      EXPECT_LE(std::abs(shape(v.time) - plateau), 0.01 * plateau) << "T = " << T << " at t = " << v.time;
      EXPECT_NEAR(v.mean, plateau, 3 * v.se + 0.005 * plateau) << "T = " << T << " seed " << seed;
    }
  }
}
}  // namespace

TEST(SteadyState, VibratedPlateauIsConfirmedWithinFiveWindowsOfItsArrival) {
  // Mostly by T + 2 windows. This landing has a kink at T that a cubic does not follow: where the
  // 6-window record that measures tau_int still holds it (T = 100), tau_int reads 4 times too large
  // and the verdict takes up to T + 5 windows. (The real runs' approaches are smooth: their verdicts
  // come 100-150 time units after the plateau, tests/unit/steady_state_real_test.cpp.)
  expect_confirmed(7.65, kVibrated, 5);
}

TEST(SteadyState, FixedBasePlateauIsConfirmedWhenItsNoiseIsResolved) {
  // 2.7 % noise with tau_int = 6: resolving 1 % over the 100-unit horizon at 95 % takes a record of
  // ~250 time units (se(D) = sigma sqrt(12 tau / R^3) H) with tau_int read right, ~400 with the
  // longest record's (landing included) reading: the verdict comes within T + 9 windows.
  expect_confirmed(1.47, kFixed, 9);
}

TEST(SteadyState, SlowCreepIsNeverSteady) {
  // The example: a constant 0.002 g on the fixed base at 26 deg (v̄_x ~ 1.3): 15 % over the
  // 100-unit averaging window. And creeps of twice the tolerance (2 % of v0 per 100 time units) at
  // any speed, with the vibrated bases' noise.
  const SteadyCriteria c = steady_criteria(Scene{});
  struct Creep {
    double v0, slope;
    Noise noise;
  };
  for (const Creep k : {Creep{1.3, 0.002, kFixed}, Creep{60.0, 0.02 * 60 / 100, kVibrated},
                        Creep{7.6, 0.02 * 7.6 / 100, kVibrated}, Creep{1.3, 0.02 * 1.3 / 100, kVibrated}}) {
    for (std::uint64_t seed = 1; seed <= 10; ++seed) {
      const auto s = make(
          1500, [=](double t) { return k.v0 + k.slope * t; }, k.noise, seed);
      const auto v = first_verdict(s, c);
      EXPECT_NE(v.state, FlowState::steady) << "v0 = " << k.v0 << ", slope " << k.slope << " g, seed " << seed << ": "
                                            << v.reason << " at t = " << v.time;
    }
  }
}

TEST(SteadyState, ExponentialApproachIsNeverAccelerating) {
  // v = a (1 - exp(-t / tau)): for tau up to 500 (the largest-S flows relax over several hundred time
  // units) never accelerating; steady only within about 1 % of the plateau, whatever tau.
  const SteadyCriteria c = steady_criteria(Scene{});
  for (double tau : {50.0, 150.0, 500.0}) {
    for (std::uint64_t seed = 1; seed <= 5; ++seed) {
      const double a = 60.0;
      const auto s = make(
          4000, [=](double t) { return a * (1 - std::exp(-t / tau)); }, kVibrated, seed);
      SteadyVerdict v;
      bool steady = false;
      for (double now = c.start_time; now <= 4000 && !steady; now += c.check_interval) {
        const auto n = static_cast<std::size_t>(std::llround(now));
        v = classify_flow(std::vector<double>(s.t.begin(), s.t.begin() + static_cast<std::ptrdiff_t>(n)),
                          std::vector<double>(s.v.begin(), s.v.begin() + static_cast<std::ptrdiff_t>(n)), c);
        ASSERT_NE(v.state, FlowState::accelerating)
            << "tau = " << tau << " seed " << seed << " at t = " << now << ": " << v.reason;
        steady = v.state == FlowState::steady;
      }
      ASSERT_TRUE(steady) << "tau = " << tau << " seed " << seed << ": " << v.reason;
      // The horizon t / ln(100) makes the verdict come within about 1 % of the plateau, for any tau.
      EXPECT_LE(std::exp(-v.time / tau), 0.015) << "tau = " << tau << " steady at t = " << v.time;
    }
  }
}

TEST(SteadyState, AcceleratingFlowIsAccelerating) {
  // Above the flow range (32 deg on the fixed base: dv/dt ~ 0.03 g).
  const auto s = make(
      400, [](double t) { return 1.5 + 0.03 * t; }, kFixed, 3);
  const auto v = first_verdict(s);
  EXPECT_EQ(v.state, FlowState::accelerating) << v.reason;
  EXPECT_LE(v.time, 250.0);
  EXPECT_NEAR(v.slope, 0.03, 0.01);
}

TEST(SteadyState, StoppingFlowIsStopping) {
  const auto s = make(
      300, [](double t) { return 1.5 * std::exp(-t / 8); }, kFixed, 2);
  const auto v = first_verdict(s);
  EXPECT_EQ(v.state, FlowState::stopping) << v.reason;
  EXPECT_LT(v.time, 90.0) << "the last window's mean falls below 0.01 at t ~ 75";
}

TEST(SteadyState, DeceleratingToRestIsStoppingNotSteady) {
  // A flow that runs down to rest at t = 35 (as at 20 deg): no steady verdict on the way down.
  const auto s = make(
      200, [](double t) { return t < 35 ? 0.9 * std::pow(1 - t / 35, 2) : 0.0; }, kFixed, 6);
  const auto v = first_verdict(s);
  EXPECT_EQ(v.state, FlowState::stopping) << v.reason << " at t = " << v.time;
  EXPECT_LT(v.time, 90.0);
}

TEST(SteadyState, RelaxingWhileStillApproaching) {
  // Half-way up an exponential approach the verdict is relaxing, not transient, steady or accelerating.
  const auto s = make(
      300, [](double t) { return 10 * (1 - std::exp(-t / 150)); }, kVibrated, 7);
  const auto v = classify_flow(s.t, s.v, steady_criteria(Scene{}));
  EXPECT_EQ(v.state, FlowState::relaxing) << v.reason;
  EXPECT_GT(v.slope, 3 * v.slope_se);
}

TEST(SteadyState, NothingBeforeTwoWindows) {
  const auto s = make(
      90, [](double) { return 1.0; }, kVibrated, 5);
  EXPECT_EQ(classify_flow(s.t, s.v, steady_criteria(Scene{})).state, FlowState::transient)
      << "start_time 20 + two windows of 50 = 120 > 90";
}

TEST(SteadyState, RecordErrorBarsRespectTheCorrelation) {
  // On a stationary AR(1) of tau_int = 10, the standard errors of a 200-block record's mean and
  // slope, with tau_int from a 300-block record as the detector takes it, match the spread of those
  // estimates over realisations (within 25 %), where the naive ones would be sqrt(10) = 3.2 times
  // too small.
  const SteadyCriteria c = steady_criteria(Scene{});
  double sum_se = 0, sum = 0, sum2 = 0, sum_sse = 0, ssum = 0, ssum2 = 0;
  const int runs = 400;
  for (int r = 0; r < runs; ++r) {
    const auto s = make(
        600, [](double) { return 1.0; }, Noise{0.1, 10.0}, 1000 + static_cast<std::uint64_t>(r));
    const double tau = reference_tau(s.v, 300);
    const RecordStats st = record_stats(s.v, 400, 1.0, tau, c);
    EXPECT_GE(st.batches, c.min_batches);
    sum_se += st.se;
    sum += st.mean;
    sum2 += st.mean * st.mean;
    sum_sse += st.slope_se;
    ssum += st.slope;
    ssum2 += st.slope * st.slope;
  }
  const double spread = std::sqrt(sum2 / runs - (sum / runs) * (sum / runs));
  EXPECT_NEAR(sum_se / runs, spread, 0.25 * spread) << "mean";
  const double slope_spread = std::sqrt(ssum2 / runs - (ssum / runs) * (ssum / runs));
  EXPECT_NEAR(sum_sse / runs, slope_spread, 0.25 * slope_spread) << "slope";
}

TEST(CycleAverage, WholeCyclesCancelTheVibration) {
  // v̄_x(t) = 7 + 0.5 sin(2 pi f t) + 0.2 cos(4 pi f t) at f = 5 f_g and dt = 5e-5: the block means
  // hold no vibration, while the run's 0.1-spaced time series samples phases 0 and 1/2 only.
  const double f = 5, dt = 5e-5;
  auto v = [&](double t) {
    return 7 + 0.5 * std::sin(2 * std::numbers::pi * f * t) + 0.2 * std::cos(4 * std::numbers::pi * f * t);
  };
  CycleAverage c(f, 1.0, dt);
  EXPECT_NEAR(c.block_period(), 1.0, 1e-12);
  for (std::int64_t step = 0; step <= 200000; ++step)
    if (step == c.next_step()) c.probe(v(static_cast<double>(step) * dt));
  ASSERT_EQ(c.t().size(), 10u);
  for (std::size_t k = 0; k < c.t().size(); ++k) {
    EXPECT_NEAR(c.t()[k], 0.5 + static_cast<double>(k), 1e-12);
    EXPECT_NEAR(c.mean_vx()[k], 7.0, 1e-9);
  }
  double aliased = 0;
  for (int k = 0; k < 100; ++k) aliased += v(0.1 * k) / 100;
  EXPECT_GT(std::abs(aliased - 7.0), 0.1) << "the 0.1-spaced series aliases the second harmonic";
}

TEST(CycleAverage, BlocksAreWholeCyclesAtAnyFrequency) {
  for (double f : {1.0, 1.5, 2.5, 3.0, 4.0}) {
    CycleAverage c(f, 1.0, 5e-5);
    const double cycles = c.block_period() * f;
    EXPECT_NEAR(cycles, std::round(cycles), 1e-12) << "f = " << f;
    EXPECT_NEAR(c.block_period(), 1.0, 0.5 / f + 1e-12) << "f = " << f;
    EXPECT_EQ(c.probes_per_block(), static_cast<std::size_t>(std::llround(8 * cycles)));
  }
}
