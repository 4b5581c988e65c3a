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

#include <numbers>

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
const Case kExtreme{
    "most extreme extra case", {"gravity.angle=23", "vibration.amplitude=0.9", "vibration.frequency=2.5"}, 10.0};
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
      c.name, s.run.dt, c.cycles_duration, r.max_overlap, expected_overlap(s), r.worst_relative_residual, bound);
}

// Runs a case at dt = factor x the stability bound; the ledger's bound is scaled to that dt.
PaperRun at_bound_factor(const Case& c, double factor, double duration, double* ledger_bound = nullptr,
                         const PaperRunOptions& options = {}) {
  Scene s = paper_scene(c.sets);
  const auto a = advise_time_step(s);
  s.run.dt = factor * a.stability_limit;  // past the scene's refusal: built here, not through validate()
  if (ledger_bound) *ledger_bound = advise_time_step(s).ledger_bound;
  PaperRun r = run_paper_scene(s, s.run.dt, duration, options);
  std::printf("%s at %.2f x the bound (dt = %.4g): %s, max overlap %.4f d, ledger residual %.3g\n", c.name, factor,
              s.run.dt, r.breach ? r.breach->message().c_str() : "no guard tripped", r.max_overlap,
              r.worst_relative_residual);
  return r;
}

// Near the bound the energy guard (10 %) would stop a run before its books pass their own bound
// (0.2 (omega0 dt)^2: 5 % at 0.9x, 27 % at 2x), so it is off here and the ledger is checked on its own:
// within its bound at each dt, and following the dt^2 law from 0.9x to 2x (measured ratio 4.1-4.6
// against (2 / 0.9)^2 = 4.94). An error that does not scale as dt^2 (an unbooked force, a term booked
// at the wrong velocities) breaks the ratio long before the guard would trip.
struct NearBound {
  std::vector<double> residuals, bounds;  // at 0.9x and 2x
  std::vector<std::string> breaches;      // "" where no guard tripped
  double ratio() const { return residuals[1] / residuals[0]; }
};
constexpr double kLaw = (2.0 / 0.9) * (2.0 / 0.9);

NearBound near_bound(const Case& c, bool energy_guard, const PaperRunOptions& planted = {}) {
  PaperRunOptions options = planted;
  GuardLimits limits = guard_limits(paper_scene(c.sets));
  if (!energy_guard) limits.max_energy_error = INFINITY;
  options.limits = limits;
  NearBound nb;
  for (const double factor : {0.9, 2.0}) {
    double bound = 0;
    const PaperRun r = at_bound_factor(c, factor, c.cycles_duration, &bound, options);
    nb.residuals.push_back(r.worst_relative_residual);
    nb.bounds.push_back(bound);
    nb.breaches.push_back(r.breach ? r.breach->message() : "");
  }
  std::printf("%s: ledger residual ratio 2x / 0.9x = %.3g (dt^2 law: %.3g)\n", c.name, nb.ratio(), kLaw);
  return nb;
}

void expect_stable_near_bound(const Case& c) {
  const NearBound nb = near_bound(c, false);
  for (std::size_t k = 0; k < 2; ++k) {
    EXPECT_EQ(nb.breaches[k], "") << c.name;
    EXPECT_LT(nb.residuals[k], nb.bounds[k]) << c.name;
  }
  EXPECT_GT(nb.ratio(), 0.6 * kLaw) << c.name << ": the books do not follow the dt^2 law";
  EXPECT_LT(nb.ratio(), 1.4 * kLaw) << c.name << ": the books do not follow the dt^2 law";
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

// The planted fault the near-bound ledger check is for: an unbooked drag (every flowing grain's
// velocity times 1 - k dt each step) small enough that the energy guard never trips and the books stay
// inside their bound at both time steps, so the former check (guard on, residual < bound) passes it;
// it breaks the dt^2 law.
TEST(HardCases, AnUnbookedDragBreaksTheDtSquaredLaw) {
  const double k = 1.5e-2;  // per sqrt(d/g)
  PaperRunOptions drag;
  drag.after_step = [k](Simulation& sim) {
    Grains& g = sim.grains();
    const double f = 1 - k * sim.physics().dt;
    for (std::size_t i = 0; i < g.n_flowing; ++i) g.vx[i] *= f, g.vy[i] *= f, g.vz[i] *= f;
  };
  const NearBound nb = near_bound(kHardest, true, drag);
  for (std::size_t i = 0; i < 2; ++i) {
    EXPECT_EQ(nb.breaches[i], "") << "the energy guard caught the drag: make it smaller";
    EXPECT_LT(nb.residuals[i], nb.bounds[i]) << "the bound alone caught the drag: make it smaller";
  }
  EXPECT_LT(nb.ratio(), 0.6 * kLaw) << "the dt^2 law missed an unbooked drag";
}

TEST(HardCases, HardestPaperCaseTripsAboveTheInstabilityLimit) { expect_trip_above_instability(kHardest); }
TEST(HardCases, MostExtremeExtraCaseTripsAboveTheInstabilityLimit) { expect_trip_above_instability(kExtreme); }
TEST(HardCases, FixedBaseTripsAboveTheInstabilityLimit) { expect_trip_above_instability(kDense); }

// The advisor's numbers for the paper scene, computed by hand: m_eff of two 0.9 d grains 0.3645 m_d.
TEST(HardCases, AdvisorBoundsForThePaperScene) {
  const auto a = advise_time_step(paper_scene());
  EXPECT_NEAR(a.m_eff_min, 0.5 * 0.729, 1e-12);
  EXPECT_NEAR(a.stability_limit, 7.794e-4, 1e-6);
  EXPECT_NEAR(a.ledger_bound, 2.74e-4, 1e-6);
}

namespace {

// A periodic chain of the scene's smallest grains along x, each pressed against its two neighbours
// (overlap 0.2 % of d), no gravity, no damping, no friction, started in its top mode (neighbours
// moving against each other, amplitude 1 % of the overlap, so no contact opens). Its frequency is
// 2 sqrt(kn/m) = sqrt(2) omega0, so velocity Verlet is unstable for dt > 2 / (sqrt(2) omega0) =
// instability_limit / sqrt(2). Returns the largest speed reached over `steps`, in units of the
// starting speed (infinite when a step failed).
double chain_speed_growth(const Scene& s, double dt, std::int64_t steps) {
  const auto a = advise_time_step(s);
  const double d = s.grains.diameter * (1 - s.grains.polydispersity);
  const double m = s.grain_mass(0.5 * d);
  const int n = 8;
  const double spacing = d * (1 - 2e-3);
  Physics p = physics_from_scene(s);
  p.box = Box{n * spacing, 4.0};
  p.motion = BaseMotion{};
  p.contact = ContactParams{s.contact.kn, 0.0, 0.0, 0.0, 0.0};
  p.tangential = "none";
  p.gravity = 0;
  p.dt = dt;
  Grains g;
  const double omega_top = std::sqrt(2.0) * a.omega0;
  const double v0 = 0.01 * (d - spacing) * omega_top;
  for (int k = 0; k < n; ++k) {
    const std::size_t i = g.add((k + 0.5) * spacing, 2.0, 5.0, 0.5 * d, m, k);
    g.vx[i] = k % 2 ? v0 : -v0;
  }
  g.n_flowing = g.size();
  Simulation sim(std::move(g), p);
  sim.setup();
  double fastest = 0;
  try {
    for (std::int64_t k = 0; k < steps; ++k) {
      sim.step();
      for (std::size_t i = 0; i < sim.grains().n_flowing; ++i)
        fastest = std::max(fastest, std::abs(sim.grains().vx[i]) / v0);
      if (!std::isfinite(fastest) || fastest > 1e6) return INFINITY;
    }
  } catch (const std::exception&) {
    return INFINITY;
  }
  return fastest;
}

}  // namespace

// The advisor's instability limit 2 / omega0 against the integrator and the contact law themselves:
// the chain's top mode (sqrt(2) omega0) stays bounded 3 % below 2 / (sqrt(2) omega0) and grows
// without bound 3 % above. A wrong m_eff or kn in the advisor (or an integrator that is not velocity
// Verlet) moves the measured edge away from the predicted one.
TEST(HardCases, InstabilityLimitMeasuredOnAChainOfTheSmallestGrains) {
  const Scene s = paper_scene();
  const double edge = advise_time_step(s).instability_limit / std::sqrt(2.0);
  const double below = chain_speed_growth(s, 0.97 * edge, 4000), above = chain_speed_growth(s, 1.03 * edge, 4000);
  std::printf(
      "chain of 0.9 d grains, top mode: largest speed / starting speed %.3g at 0.97 x and %.3g at 1.03 x "
      "the predicted edge dt = %.6g\n",
      below, above, edge);
  EXPECT_LT(below, 10.0) << "unstable below the advisor's limit";
  EXPECT_GT(above, 1e6) << "stable above the advisor's limit";
}
