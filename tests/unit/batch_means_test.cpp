// Batch means and the integrated autocorrelation time on synthetic AR(1) series, whose answers are
// known: x_t = a x_{t-1} + s e_t has var x = s^2 / (1 - a^2), rho(t) = a^t, tau_int = (1 + a)/(1 - a),
// and var(mean) -> var(x) tau_int / n.
#include "observe/batch_means.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "core/rng.hpp"

using namespace vibrochute;

namespace {
std::vector<double> ar1(std::size_t n, double a, std::uint64_t seed) {
  Rng rng(seed);
  auto normal = [&] {  // Box-Muller
    const double u1 = 1.0 - rng.uniform(), u2 = rng.uniform();
    return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * std::numbers::pi * u2);
  };
  std::vector<double> x(n);
  double v = normal() / std::sqrt(1 - a * a);  // start in the stationary state
  for (auto& xi : x) {
    v = a * v + normal();
    xi = v;
  }
  return x;
}
}  // namespace

TEST(BatchMeans, AutocorrelationTimeOfAr1) {
  for (double a : {0.0, 0.5, 0.9}) {
    const auto x = ar1(400000, a, 11);
    const auto tau = integrated_autocorrelation_time(x);
    const double exact = (1 + a) / (1 - a);
    EXPECT_NEAR(tau.tau, exact, 0.06 * exact) << "a = " << a;
    EXPECT_TRUE(tau.reliable);
  }
}

TEST(BatchMeans, StandardErrorRecoversTheKnownVarianceOfTheMean) {
  const double a = 0.9, var = 1.0 / (1 - a * a), tau = (1 + a) / (1 - a);
  const std::size_t n = 400000;
  const auto x = ar1(n, a, 5);
  const double exact = std::sqrt(var * tau / n);
  const auto bm = batch_means(x, choose_batch_size(n, integrated_autocorrelation_time(x).tau));
  // With 50 batches, se itself carries a relative error of about 1/sqrt(2 x 49) = 10 %.
  EXPECT_NEAR(bm.se, exact, 0.3 * exact);
  EXPECT_EQ(bm.batches, 50u);
  EXPECT_GE(bm.batch_size, 10 * 19u);
}

TEST(BatchMeans, ErrorBarsCoverTheTrueMeanAtTheNominalRate) {
  // 400 independent AR(1) series of 4000 values (the paper's snapshot count), a = 0.9: the interval
  // mean +- 1.96 se should hold the true mean 0 about 95 % of the time.
  int covered = 0;
  const int trials = 400;
  double se_sq = 0, err_sq = 0;
  for (int k = 0; k < trials; ++k) {
    const auto x = ar1(4000, 0.9, 1000 + static_cast<std::uint64_t>(k));
    const auto bm = batch_means(x, choose_batch_size(x.size(), integrated_autocorrelation_time(x).tau));
    if (std::abs(bm.mean) <= 1.96 * bm.se) ++covered;
    se_sq += bm.se * bm.se;
    err_sq += bm.mean * bm.mean;
  }
  const double rate = static_cast<double>(covered) / trials;
  EXPECT_GT(rate, 0.88);
  EXPECT_LT(rate, 0.99);
  // The mean squared se matches the actual scatter of the means within 20 %.
  EXPECT_NEAR(se_sq / err_sq, 1.0, 0.2);
}

TEST(BatchMeans, BatchSizeRules) {
  EXPECT_EQ(choose_batch_size(4000, 1.0), 80u);    // at least n / 50
  EXPECT_EQ(choose_batch_size(4000, 20.0), 200u);  // 10 tau_int
  EXPECT_EQ(choose_batch_size(4000, 80.0), 400u);  // at most n / 10
  EXPECT_TRUE(std::isnan(batch_standard_error({1.0})));
  EXPECT_TRUE(std::isnan(batch_standard_error({1.0, std::nan("")})));
  EXPECT_NEAR(batch_standard_error({1.0, 3.0}), 1.0, 1e-15);
}

// The sampled record's drift (reduce's check that a case stayed steady while it was sampled): a step
// between the halves is found, with an error bar; a flat record has none beyond its noise.
TEST(BatchMeans, DriftBetweenHalvesFindsAStepAndNotNoise) {
  std::vector<double> step(400, 1.0);
  for (std::size_t k = 200; k < step.size(); ++k) step[k] = 3.0;
  for (std::size_t k = 0; k < step.size(); ++k) step[k] += (k % 2 ? 0.01 : -0.01);
  const HalvesDrift d = drift_between_halves(step, 10);
  EXPECT_NEAR(d.value, 2.0, 1e-12);
  EXPECT_LT(d.se, 0.01);
  std::vector<double> flat(step.size());
  for (std::size_t k = 0; k < flat.size(); ++k) flat[k] = 1.0 + (k % 2 ? 0.01 : -0.01);
  EXPECT_NEAR(drift_between_halves(flat, 10).value, 0.0, 1e-12);
  EXPECT_EQ(drift_between_halves({1.0, 2.0, 3.0}, 10).value, 0.0);  // too short to say
}
