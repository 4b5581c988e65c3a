// Opt-in long runs (CTest label `long`, not in `make test`: `make test-long`, or
// `ctest --preset long`), 1.5 minutes on two cores:
//  - energy conservation over 1e6 steps: the paper's scene with damping and friction off and the
//    base fixed, gravity normal to the base; velocity Verlet is symplectic, so the energy error must
//    oscillate within a bound and not drift;
//  - the hard cases of tests/physics/hard_cases_test.cpp at the paper's dt for ten times as many
//    cycles (500 at 5 f_g, 250 at 2.5 f_g): no guard trips, overlap below 0.07 d, the ledger within
//    its bound (measured: 0.064 d and 0.063 d, worst residual 6.6e-5 and 6.5e-5 against 2.7e-4).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "../physics/paper_runs.hpp"
#include "scene/time_step.hpp"

using namespace vibrochute;
using namespace vibrochute::testing;

TEST(Long, EnergyConservedOverAMillionSteps) {
  // theta = 0: the total energy K + U_elastic + M g z_cm is conserved; the ledger's residual
  // W_gravity - (E(t) - E(0)) is its error (W_gravity = -M g (z_cm(t) - z_cm(0))).
  const Scene s = paper_scene({"gravity.angle=0", "contact.gamma_n=0", "contact.friction=0"});
  Physics physics = physics_from_scene(s);
  ASSERT_EQ(physics.tangential, "none");
  physics.ledger = true;
  // The paper's base (poured with damping: an elastic bed would never come to rest).
  Simulation sim(make_initial_grains(s, paper_base(paper_scene())), physics);
  sim.setup();
  double potential0 = 0;
  for (std::size_t k = 0; k < sim.grains().n_flowing; ++k) potential0 += sim.grains().mass[k] * sim.grains().z[k];
  const double total0 = sim.mechanical_energy().total() + s.gravity.magnitude * potential0;
  const std::int64_t steps = 1000000, every = 2000;
  std::vector<double> error;  // (E_total(t) - E_total(0)) / E_total(0), every 2000 steps
  std::size_t contacts = 0;
  while (sim.steps() < steps) {
    sim.run(every);
    contacts += sim.stats().contacts;
    error.push_back(-sim.ledger_balance().residual / total0);
  }
  double worst = 0;
  for (double e : error) worst = std::max(worst, std::abs(e));
  // Drift: the mean error over the last tenth against the mean over the second tenth (the first
  // holds the fall onto the base).
  const std::size_t tenth = error.size() / 10;
  double early = 0, late = 0;
  for (std::size_t k = 0; k < tenth; ++k) early += error[tenth + k] / static_cast<double>(tenth);
  for (std::size_t k = error.size() - tenth; k < error.size(); ++k) late += error[k] / static_cast<double>(tenth);
  std::printf(
      "1e6 steps, E_total = %.5g m_d g d: largest |relative energy error| %.3g, mean over the second tenth "
      "%.3g, over the last tenth %.3g, drift %.3g; %zu contacts seen\n",
      total0, worst, early, late, late - early, contacts);
  std::printf("mean relative error by tenths:");
  for (std::size_t t = 0; t < 10; ++t) {
    double m = 0;
    for (std::size_t k = t * tenth; k < (t + 1) * tenth; ++k) m += error[k] / static_cast<double>(tenth);
    std::printf(" %.3g", m);
  }
  std::printf("\n");
  RecordProperty("worst_relative_error", std::to_string(worst));
  RecordProperty("drift", std::to_string(late - early));
  EXPECT_GT(contacts, 1000u) << "the layer must collide";
  // Measured: largest 1.8e-5, drift -3.0e-6 (the error wanders within [0, 1.8e-5] and comes back).
  EXPECT_LT(worst, 5e-5);
  EXPECT_LT(std::abs(late - early), 1e-5);
}

namespace {
void expect_stable_long(const std::vector<std::string>& sets, double duration) {
  const Scene s = paper_scene(sets);
  const PaperRun r = run_paper_scene(s, s.run.dt, duration);
  ASSERT_FALSE(r.breach.has_value()) << r.breach->message();
  const double bound = advise_time_step(s).ledger_bound;
  EXPECT_LT(r.worst_relative_residual, bound) << "at t = " << r.worst_time;
  EXPECT_LT(r.max_overlap, 0.07);  // d, as tests/physics/hard_cases_test.cpp
  std::printf("%g time units: max overlap %.4f d, worst ledger residual %.3g (bound %.3g), at the end %.3g\n", duration,
              r.max_overlap, r.worst_relative_residual, bound, r.balance.relative_residual());
}
}  // namespace

TEST(Long, HardestPaperCaseFor500Cycles) {
  expect_stable_long({"gravity.angle=23", "vibration.amplitude=0.5", "vibration.frequency=5"}, 100.0);
}

TEST(Long, MostExtremeExtraCaseFor250Cycles) {
  expect_stable_long({"gravity.angle=23", "vibration.amplitude=0.9", "vibration.frequency=2.5"}, 100.0);
}
