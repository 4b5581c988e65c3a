// The energy ledger (sim/energy_ledger.hpp) closes: on an analytic collision, and on short runs of
// the paper's scene with the base fixed and vibrated, its residual stays below the advisor's bound
// ledger_bound_factor (omega0 dt)^2 and shrinks as dt^2; and it fails when energy goes unbooked.
#include <gtest/gtest.h>

#include <cmath>

#include "app/make_simulation.hpp"
#include "paper_runs.hpp"
#include "scene/time_step.hpp"
#include "two_grain.hpp"

using namespace vibrochute;
using namespace vibrochute::testing;

namespace {

Physics with_ledger(Physics p) {
  p.ledger = true;
  return p;
}

// Two grains of diameter d meeting at relative speed v, off-centre by `offset` (0: head-on).
Simulation collision(double v, double offset, const Physics& physics) {
  Grains g;
  g.add(5.0, 5.0, 5.0, 0.5, sphere_mass(1.0), 0);
  g.add(6.02, 5.0 + offset, 5.0, 0.5, sphere_mass(1.0), 1);
  g.n_flowing = 2;
  g.vx[0] = v;
  Simulation sim(std::move(g), physics);
  sim.setup();
  return sim;
}

}  // namespace

// Head-on: the books are K(0) = K(t) + D_normal, D_normal close to the closed form
// 1/2 m_eff v^2 (1 - e^2), e = exp(-gamma_n t_c / 2), t_c = pi / sqrt(kn/m_eff - gamma_n^2/4) (the
// linear spring-dashpot; the discrete collision differs by O(gamma_n dt), its damping read at half
// steps: 0.6 % of the loss here), and the residual is the trapezoid error of the contact's onset and
// end, below ledger_bound_factor (omega dt)^2 of the energy.
TEST(Ledger, HeadOnCollisionBooksTheRestitutionLoss) {
  const Physics p = with_ledger(paper_physics());
  Simulation sim = collision(2.0, 0.0, p);
  const double k0 = sim.mechanical_energy().total();
  sim.run(3000);  // t_c ~ 100 steps; the grains are apart again
  ASSERT_EQ(sim.stats().contacts, 0u);
  const LedgerBalance b = sim.ledger_balance();
  const double meff = 0.5, w = std::sqrt(p.contact.kn / meff - 0.25 * p.contact.gamma_n * p.contact.gamma_n);
  const double e = std::exp(-0.5 * p.contact.gamma_n * M_PI / w);
  EXPECT_NEAR(b.dissipated_normal, 0.5 * meff * 4.0 * (1 - e * e), 1e-2 * b.dissipated_normal);
  EXPECT_NEAR(b.dissipated_friction, 0.0, 1e-15);  // head-on: no tangential motion
  EXPECT_EQ(b.work_gravity, 0.0);
  EXPECT_NEAR(b.scale, k0,
              1e-3 * k0);  // no gravity: dissipated + held = the energy there was, to the residual
  const double omega_dt = std::sqrt(p.contact.kn / meff) * p.dt;
  EXPECT_LT(std::abs(b.relative_residual()), ledger_bound_factor * omega_dt * omega_dt);
  EXPECT_GT(std::abs(b.relative_residual()), 1e-7) << "the trapezoid error of the onset is there";
}

// Off-centre with friction: the tangential spring stores and the Coulomb cap dissipates; the books
// still close, and the friction loss is positive.
TEST(Ledger, GlancingCollisionBooksFriction) {
  Physics p = with_ledger(paper_physics());
  p.contact.mu = 0.2;
  Simulation sim = collision(3.0, 0.6, p);
  sim.grains().wz[0] = 20;  // a spinning grain: torques do work
  sim.setup();
  const double e0 = sim.mechanical_energy().total();
  double worst = 0;
  for (int k = 0; k < 300; ++k) {
    sim.run(10);
    worst = std::max(worst, std::abs(sim.ledger_balance().relative_residual()));
  }
  const LedgerBalance b = sim.ledger_balance();
  EXPECT_GT(b.dissipated_friction, 1e-3 * e0);
  EXPECT_GT(b.dissipated_normal, 1e-3 * e0);
  const double omega_dt = std::sqrt(p.contact.kn / 0.5) * p.dt;
  EXPECT_LT(worst, ledger_bound_factor * omega_dt * omega_dt);
  EXPECT_GT(sim.mechanical_energy().rotational, 0.0);
}

// The other instantiations keep the same books: Hertz (its elastic energy 2/5 kn delta^2 p) and a
// frictionless scene (no history, no rotation).
TEST(Ledger, HertzAndFrictionlessCollisionsClose) {
  Physics hertz = with_ledger(paper_physics());
  hertz.normal = "hertz";
  Physics frictionless = with_ledger(paper_physics());
  frictionless.tangential = "none";
  for (const Physics& p : {hertz, frictionless}) {
    Simulation sim = collision(3.0, 0.4, p);
    const double e0 = sim.mechanical_energy().total();
    double worst = 0, peak_elastic = 0;
    for (int k = 0; k < 300; ++k) {
      sim.run(10);
      worst = std::max(worst, std::abs(sim.ledger_balance().relative_residual()));
      peak_elastic = std::max(peak_elastic, sim.mechanical_energy().normal_elastic);
    }
    const LedgerBalance b = sim.ledger_balance();
    EXPECT_GT(peak_elastic, 0.1 * e0) << sim.kernel_name() << ": the grains must collide";
    EXPECT_GT(b.dissipated_normal, 1e-3 * e0) << sim.kernel_name();
    const double omega_dt = std::sqrt(p.contact.kn / 0.5) * p.dt;
    EXPECT_LT(worst, ledger_bound_factor * omega_dt * omega_dt) << sim.kernel_name();
  }
}

namespace {

// The largest ledger residual of a short paper run, as a multiple of the bound at its dt.
struct Closure {
  PaperRun run;
  double bound = 0;
};

Closure paper_closure(const std::vector<std::string>& sets, double duration, double dt = 5e-5) {
  Scene s = paper_scene(sets);
  s.run.dt = dt;
  Closure c;
  c.bound = advise_time_step(s).ledger_bound;
  c.run = run_paper_scene(s, dt, duration);
  return c;
}

void expect_closes(const Closure& c, const std::string& what) {
  ASSERT_FALSE(c.run.breach.has_value()) << c.run.breach->message();
  const LedgerBalance& b = c.run.balance;
  EXPECT_GT(b.work_gravity, 0.0);
  EXPECT_GT(b.dissipated_normal, 0.0);
  EXPECT_GT(b.dissipated_friction, 0.0);
  EXPECT_LT(c.run.worst_relative_residual, c.bound)
      << what << ": worst |residual| / scale " << c.run.worst_relative_residual << " at t = " << c.run.worst_time;
  std::printf("%s: residual %.3g of %.4g m_d g d (relative %.3g, worst %.3g at t = %.2f; bound %.3g)\n", what.c_str(),
              b.residual, b.scale, b.relative_residual(), c.run.worst_relative_residual, c.run.worst_time, c.bound);
}

}  // namespace

TEST(Ledger, ClosesOnThePaperSceneWithAFixedBase) {
  const Closure c = paper_closure({"gravity.angle=26"}, 5.0);
  expect_closes(c, "fixed base, theta = 26");
  EXPECT_EQ(c.run.balance.work_base, 0.0);
  RecordProperty("relative_residual", std::to_string(c.run.balance.relative_residual()));
}

TEST(Ledger, ClosesOnThePaperSceneWithAVibratedBase) {
  const Closure c = paper_closure({"gravity.angle=23", "vibration.amplitude=0.5", "vibration.frequency=5"}, 5.0);
  expect_closes(c, "vibrated base, A = 0.5 d, f = 5 f_g");
  EXPECT_GT(c.run.balance.work_base, 2 * c.run.balance.work_gravity) << "the base drives this flow";
  RecordProperty("relative_residual", std::to_string(c.run.balance.relative_residual()));
}

// The residual is the integrator's error: halving dt divides it by four (measured 4.08 here).
TEST(Ledger, ResidualShrinksAsDtSquared) {
  const Closure coarse = paper_closure({"gravity.angle=26"}, 5.0, 5e-5);
  const Closure fine = paper_closure({"gravity.angle=26"}, 5.0, 2.5e-5);
  const double ratio = coarse.run.balance.relative_residual() / fine.run.balance.relative_residual();
  std::printf("relative residual at t = 5: dt = 5e-5 %.4g, dt = 2.5e-5 %.4g, ratio %.3f\n",
              coarse.run.balance.relative_residual(), fine.run.balance.relative_residual(), ratio);
  EXPECT_GT(ratio, 3.3);
  EXPECT_LT(ratio, 4.8);
}

// The ledger can fail. Books without the friction term miss most of the dissipation; and an
// unbooked drag of 1e-7 of every flowing grain's velocity per step (energy that leaves the grains
// through no force the ledger knows of) shows as a residual far above the bound.
TEST(Ledger, UnbookedEnergyShowsAsAResidual) {
  const Closure c = paper_closure({"gravity.angle=26"}, 5.0);
  const LedgerBalance& b = c.run.balance;
  EXPECT_GT((b.residual + b.dissipated_friction) / b.scale, 100 * c.bound) << "friction dropped from the books";

  Scene s = paper_scene({"gravity.angle=26"});
  Simulation sim = make_simulation(s, paper_base(s), {.ledger = true});
  sim.setup();
  for (int k = 0; k < 100000; ++k) {
    sim.step();
    Grains& g = sim.grains();
    for (std::size_t i = 0; i < g.n_flowing; ++i) g.vx[i] *= 1 - 1e-7, g.vy[i] *= 1 - 1e-7, g.vz[i] *= 1 - 1e-7;
  }
  const LedgerBalance leak = sim.ledger_balance();
  std::printf("with the planted drag: relative residual %.3g (bound %.3g)\n", leak.relative_residual(), c.bound);
  EXPECT_GT(leak.relative_residual(), 5 * c.bound);
}
