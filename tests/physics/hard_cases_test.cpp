// The hard cases stay numerically stable, and the time-step advisor's verdict matches what happens.
//
// The cases: the hardest of the paper (theta = 23 deg, A = 0.5 d, f = 5 f_g: base speed A omega = 15.7
// sqrt(g d), Gamma = 493) and the most extreme extra case of campaigns/fig-8.toml (theta = 23 deg,
// A = 0.9 d, f = 2.5 f_g: S = 200, the largest amplitude; (0.45 d, 5 f_g) has the same S and a
// smaller stroke), both from a loose packing at rest, so the base hits the layer from the first step.
// A fixed base at 23 deg (a dense layer that comes to rest: the contact network the advisor's
// bound is written for) joins them near the bound.
//
// At the paper's dt, for a fixed number of cycles: no guard trips, the largest overlap stays below
// 0.07 d (the advisor's estimate, `vibrochute check`: 2 A omega + sqrt(20 g d) against the stiffest
// contact, is 0.069 d and 0.063 d; measured 0.050 and 0.052 d here, 0.064 and 0.063 d over the ten
// times longer runs of tests/long/), the ledger closes within its bound. Near the stability bound:
//  - 0.9 x the bound: stable, and the ledger still within its dt^2-scaled bound;
//  - 2 x the bound: still stable (the bound is a guarantee, sqrt(Z = 12) times the single-contact
//    limit; these packings go unstable from 2.5-3.5x). A bound too high by 2.2x would trip here;
//  - 1.15 x the advisor's instability limit 2 / omega0 (4 x the bound), where a lone collision of
//    the two smallest grains is unstable: a guard trips. A bound too low by 1.4x would not.
// The opt-in label `long` (tests/long/) runs the paper-dt cases ten times longer.
#include <gtest/gtest.h>

#include "paper_runs.hpp"
#include "scene/time_step.hpp"

using namespace vibrochute;
using namespace vibrochute::testing;

namespace {

struct Case {
  const char* name;
  std::vector<std::string> sets;
  double cycles_duration;  // sqrt(d/g): 50 cycles at 5 f_g, 25 at 2.5 f_g
};

const Case kHardest{
    "hardest paper case", {"gravity.angle=23", "vibration.amplitude=0.5", "vibration.frequency=5"}, 10.0};
const Case kExtreme{"most extreme extra case",
                    {"gravity.angle=23", "vibration.amplitude=0.9", "vibration.frequency=2.5"},
                    10.0};
const Case kDense{"fixed base", {"gravity.angle=23"}, 10.0};
constexpr double kMaxOverlap = 0.07;  // d

// The advisor's estimate of the largest overlap (cli/main.cpp, `vibrochute check`).
double expected_overlap(const Scene& s) {
  const auto a = advise_time_step(s);
  const double A = s.vibrated() ? s.vibration.amplitude : 0.0;
  const double v = 2 * A * s.omega() + std::sqrt(2 * s.gravity.magnitude * 10.0 * s.grains.diameter);
  return v / std::sqrt(s.contact.kn / (2 * a.m_eff_min));
}

void expect_stable_at_paper_dt(const Case& c) {
  const Scene s = paper_scene(c.sets);
  const PaperRun r = run_paper_scene(s, s.run.dt, c.cycles_duration);
  ASSERT_FALSE(r.breach.has_value()) << c.name << ": " << r.breach->message();
  EXPECT_LT(r.max_overlap, kMaxOverlap) << c.name;
  const double bound = advise_time_step(s).ledger_bound;
  EXPECT_LT(r.worst_relative_residual, bound) << c.name << " at t = " << r.worst_time;
  std::printf(
      "%s at dt = %g for %g time units: max overlap %.4f d (estimate %.4f), worst ledger residual %.3g "
      "(bound %.3g)\n",
      c.name, s.run.dt, c.cycles_duration, r.max_overlap, expected_overlap(s), r.worst_relative_residual,
      bound);
}

// Runs a case at dt = factor x the stability bound; the ledger's bound is scaled to that dt.
PaperRun at_bound_factor(const Case& c, double factor, double duration, double* ledger_bound = nullptr) {
  Scene s = paper_scene(c.sets);
  const auto a = advise_time_step(s);
  s.run.dt = factor * a.stability_limit;  // past the scene's refusal: built here, not through validate()
  if (ledger_bound) *ledger_bound = advise_time_step(s).ledger_bound;
  PaperRun r = run_paper_scene(s, s.run.dt, duration);
  std::printf("%s at %.2f x the bound (dt = %.4g): %s, max overlap %.4f d, ledger residual %.3g\n", c.name,
              factor, s.run.dt, r.breach ? r.breach->message().c_str() : "no guard tripped", r.max_overlap,
              r.worst_relative_residual);
  return r;
}

void expect_stable_near_bound(const Case& c) {
  for (const double factor : {0.9, 2.0}) {
    double bound = 0;
    const PaperRun r = at_bound_factor(c, factor, c.cycles_duration, &bound);
    ASSERT_FALSE(r.breach.has_value())
        << c.name << " at " << factor << " x the bound: " << r.breach->message();
    EXPECT_LT(r.worst_relative_residual, bound) << c.name << " at " << factor << " x the bound";
  }
}

void expect_trip_above_instability(const Case& c) {
  const Scene s = paper_scene(c.sets);
  const auto a = advise_time_step(s);
  const double factor = 1.15 * a.instability_limit / a.stability_limit;
  const PaperRun r = at_bound_factor(c, factor, c.cycles_duration);
  ASSERT_TRUE(r.breach.has_value()) << c.name << " ran " << r.steps << " steps at " << factor
                                    << " x the bound without a guard tripping";
  EXPECT_LT(r.time, 0.5 * c.cycles_duration) << "the guard trips early";
}

}  // namespace

TEST(HardCases, HardestPaperCaseStableAtPaperTimeStep) { expect_stable_at_paper_dt(kHardest); }
TEST(HardCases, MostExtremeExtraCaseStableAtPaperTimeStep) { expect_stable_at_paper_dt(kExtreme); }

TEST(HardCases, HardestPaperCaseStableBelowTheBound) { expect_stable_near_bound(kHardest); }
TEST(HardCases, MostExtremeExtraCaseStableBelowTheBound) { expect_stable_near_bound(kExtreme); }
TEST(HardCases, FixedBaseStableBelowTheBound) { expect_stable_near_bound(kDense); }

TEST(HardCases, HardestPaperCaseTripsAboveTheInstabilityLimit) { expect_trip_above_instability(kHardest); }
TEST(HardCases, MostExtremeExtraCaseTripsAboveTheInstabilityLimit) {
  expect_trip_above_instability(kExtreme);
}
TEST(HardCases, FixedBaseTripsAboveTheInstabilityLimit) { expect_trip_above_instability(kDense); }

// The advisor's two numbers: the refusal bound is sqrt(12) below the single-contact limit.
TEST(HardCases, AdvisorBoundsForThePaperScene) {
  const auto a = advise_time_step(paper_scene());
  EXPECT_NEAR(a.instability_limit / a.stability_limit, std::sqrt(12.0), 1e-12);
  EXPECT_NEAR(a.stability_limit, 7.794e-4, 1e-6);  // m_eff of two 0.9 d grains: 0.3645 m_d
  EXPECT_NEAR(a.ledger_bound, 2.74e-4, 1e-6);
}
