// Planted faults: each guard stops on the fault it exists for, naming what crossed what.
#include "observe/guards.hpp"

#include <gtest/gtest.h>

#include "paper_runs.hpp"
#include "scene/time_step.hpp"
#include "two_grain.hpp"

using namespace vibrochute;
using namespace vibrochute::testing;

namespace {
Simulation pair_at(double separation, bool ledger = false) {
  Grains g;
  g.add(5.0, 5.0, 5.0, 0.5, sphere_mass(1.0), 10);
  g.add(5.0 + separation, 5.0, 5.0, 0.5, sphere_mass(1.0), 11);
  g.n_flowing = 2;
  Physics p = paper_physics();
  p.ledger = ledger;
  Simulation sim(std::move(g), p);
  sim.setup();
  return sim;
}

void scale_velocities(Simulation& sim, double factor) {
  Grains& g = sim.grains();
  for (std::size_t k = 0; k < g.n_flowing; ++k) g.vx[k] *= factor, g.vy[k] *= factor, g.vz[k] *= factor;
}

GuardLimits without_energy_guards() {
  GuardLimits l;
  l.max_energy_error = l.max_energy_jump = 1e300;
  return l;
}
}  // namespace

TEST(Guards, QuietStateTripsNothing) {
  auto sim = pair_at(1.2);
  EXPECT_FALSE(check_guards(sim, GuardLimits{}).has_value());
}

TEST(Guards, OverlappingInitialPairIsNamed) {
  auto sim = pair_at(0.7);  // overlap 0.3 d
  const auto b = check_guards(sim, GuardLimits{});
  ASSERT_TRUE(b.has_value());
  EXPECT_EQ(b->what, "overlap");
  EXPECT_EQ(b->grain, 10);
  EXPECT_EQ(b->other, 11);
  EXPECT_NEAR(b->value, 0.3, 1e-12);
  EXPECT_NE(b->message().find("grains 10 and 11 overlap by 0.3"), std::string::npos) << b->message();
}

TEST(Guards, InjectedNaNVelocityIsCaught) {
  auto sim = pair_at(1.2);
  sim.grains().vy[1] = std::nan("");
  const auto b = check_guards(sim, GuardLimits{});
  ASSERT_TRUE(b.has_value());
  EXPECT_EQ(b->what, "non-finite");
  EXPECT_EQ(b->grain, 11);
}

TEST(Guards, RunawayAndEscapingGrainsAreCaught) {
  auto sim = pair_at(1.2);
  sim.grains().vx[0] = 500;
  auto b = check_guards(sim, GuardLimits{});
  ASSERT_TRUE(b.has_value());
  EXPECT_EQ(b->what, "speed");
  sim.grains().vx[0] = 0;
  sim.grains().z[1] = -5;  // fell through the base
  b = check_guards(sim, GuardLimits{});
  ASSERT_TRUE(b.has_value());
  EXPECT_EQ(b->what, "height");
  EXPECT_EQ(b->grain, 11);
}

TEST(Guards, AStepThatFailsIsABreach) {
  // A grain in contact jumps 3 d in one step (what an unstable run does between two checks): the
  // neighbour list loses the open contact, the step throws, and the run reports it as a breach.
  Physics p = paper_physics();
  Grains g;
  g.add(5.0, 5.0, 5.0, 0.5, sphere_mass(1.0), 10);
  g.add(5.98, 5.0, 5.0, 0.5, sphere_mass(1.0), 11);
  g.n_flowing = 2;
  g.vy[0] = 1.0;  // sliding: the spring of the contact is open
  Simulation sim(std::move(g), p);
  sim.setup();
  sim.run(10);
  ASSERT_GT(sim.neighbors().open_contacts(sim.grains()).size(), 0u);
  sim.grains().vx[1] = 3.0 / p.dt;
  try {
    sim.step();
    FAIL() << "the step should have thrown";
  } catch (const std::exception& e) {
    const GuardBreach b = step_failure(sim, e);
    EXPECT_EQ(b.what, "step");
    EXPECT_EQ(b.step, 11);
    EXPECT_NE(b.message().find("guard 'step' tripped at step 11"), std::string::npos) << b.message();
    EXPECT_NE(b.message().find("an open contact was lost"), std::string::npos) << b.message();
  }
}

// The energy guard reads the ledger: kinetic energy that no force brought (grains set moving after
// the books opened) is a residual of the whole scale here (no gravity, nothing dissipated yet).
TEST(Guards, EnergyFromNowhereTripsTheEnergyGuard) {
  auto sim = pair_at(1.2, true);
  EXPECT_FALSE(check_guards(sim, GuardLimits{}).has_value());
  sim.grains().vx[0] = 3.0, sim.grains().vx[1] = 2.0;  // 6.5 m_d g d appear
  auto b = check_guards(sim, GuardLimits{});
  ASSERT_TRUE(b.has_value());
  EXPECT_EQ(b->what, "energy");
  EXPECT_NEAR(b->value, 1.0, 1e-12);
  EXPECT_EQ(b->grain, 10) << "the grain with the most kinetic energy";
  EXPECT_NEAR(b->grain_kinetic, 4.5, 1e-9);
  EXPECT_NEAR(b->books.residual, -6.5, 1e-9);
  const std::string m = b->message();
  for (const char* w :
       {"guard 'energy' tripped at step 0 (t = 0)", "off by 1 of their scale > guard.max_energy_error = 0.1",
        "6.5 m_d g d appeared from nowhere", "W_gravity 0 + W_base 0 - D_normal 0 - D_friction 0 = 0", "changed by 6.5",
        "grain 10 has the most kinetic energy, 4.5 m_d g d at 3 sqrt(g d)"})
    EXPECT_NE(m.find(w), std::string::npos) << "missing '" << w << "' in: " << m;
  // The bound is the scene's: at 1.5 the same books pass.
  GuardLimits loose;
  loose.max_energy_error = 1.5;
  EXPECT_FALSE(check_guards(sim, loose).has_value());
  // With the ledger off there are no books, and this guard is silent.
  auto off = pair_at(1.2);
  off.grains().vx[0] = 3.0;
  EXPECT_FALSE(check_guards(off, GuardLimits{}).has_value());
}

TEST(Guards, EnergyThatVanishesTripsTheEnergyGuard) {
  auto sim = pair_at(1.2, true);
  sim.grains().vx[0] = 2.0;
  sim.setup();  // the books open with the grain moving: 2 m_d g d
  sim.run(10);
  ASSERT_FALSE(check_guards(sim, GuardLimits{}).has_value());
  scale_velocities(sim, 0.5);  // 1.5 of the 2 vanish, and no force took them
  const auto b = check_guards(sim, GuardLimits{});
  ASSERT_TRUE(b.has_value());
  EXPECT_EQ(b->what, "energy");
  EXPECT_NEAR(b->value, 3.0, 1e-9);  // residual 1.5 of scale 0.5 (what is held)
  EXPECT_NE(b->message().find("1.5 m_d g d vanished without a force to take it"), std::string::npos) << b->message();
}

// The kinetic guard compares with the previous check, in m_d g d per flowing grain: absolute, so a
// layer at rest never trips it (a factor of K would: K goes from 0 to anything), and a rise the
// size of the hardest cases' base kicks passes.
TEST(Guards, KineticEnergyJumpTripsTheKineticGuard) {
  auto sim = pair_at(1.2);
  Guards guards{GuardLimits{}};
  EXPECT_FALSE(guards.check(sim).has_value()) << "the first check has no reference";
  sim.grains().vx[0] = 1e-4;  // from rest: an infinite factor, nothing per grain
  sim.run(100);
  EXPECT_FALSE(guards.check(sim).has_value());
  sim.grains().vx[0] = 3.0, sim.grains().vx[1] = 2.0;  // 3.25 m_d g d per grain: a base kick's size
  sim.run(100);
  EXPECT_FALSE(guards.check(sim).has_value());
  sim.run(100);
  scale_velocities(sim, 5.0);  // 6.5 -> 162.5: 78 per grain
  const auto b = guards.check(sim);
  ASSERT_TRUE(b.has_value());
  EXPECT_EQ(b->what, "kinetic");
  EXPECT_EQ(b->step, 300);
  EXPECT_EQ(b->since_step, 200);
  EXPECT_NEAR(b->value, 78.0, 1e-9);
  EXPECT_NEAR(b->kinetic_before, 6.5, 1e-9);
  EXPECT_EQ(b->grain, 10);
  const std::string m = b->message();
  for (const char* w :
       {"guard 'kinetic' tripped at step 300", "rose by 78 m_d g d per flowing grain since the check at step 200",
        "from 6.5 to 162.5 m_d g d over 2 grains", "> guard.max_energy_jump = 20",
        "grain 10 has the most, 112.5 m_d g d at 15 sqrt(g d)"})
    EXPECT_NE(m.find(w), std::string::npos) << "missing '" << w << "' in: " << m;
  // The threshold is the scene's.
  GuardLimits loose;
  loose.max_energy_jump = 100;
  Guards lenient{loose};
  auto again = pair_at(1.2);
  again.grains().vx[0] = 3.0, again.grains().vx[1] = 2.0;
  EXPECT_FALSE(lenient.check(again).has_value());
  scale_velocities(again, 5.0);
  EXPECT_FALSE(lenient.check(again).has_value());
}

TEST(Guards, WithTheLedgerOnTheBooksNameTheFaultFirst) {
  auto sim = pair_at(1.2, true);
  sim.grains().vx[0] = 3.0;
  sim.setup();
  Guards guards{GuardLimits{}};
  ASSERT_FALSE(guards.check(sim).has_value());
  scale_velocities(sim, 5.0);
  const auto b = guards.check(sim);
  ASSERT_TRUE(b.has_value());
  EXPECT_EQ(b->what, "energy");
}

// Planted faults in the paper's hardest case (theta = 23 deg, A = 0.5 d, f = 5 f_g), as `vibrochute
// run` checks it. Velocities multiplied by 5 at t = 5 (step 100000, a check): with the ledger on the
// energy guard stops the run at that check (the books off by 0.72 of their scale), with it off the
// kinetic guard (+125 m_d g d per grain); the older guards alone never trip (measured to t = 30: the
// layer dissipates what was added).
TEST(Guards, VelocitiesTimesFiveTripTheEnergyOrKineticGuardAtOnce) {
  const Scene s = paper_scene({"gravity.angle=23", "vibration.amplitude=0.5", "vibration.frequency=5"});
  const std::int64_t fault = 100000;
  PaperRunOptions o;
  o.after_step = [&](Simulation& sim) {
    if (sim.steps() == fault) scale_velocities(sim, 5.0);
  };
  for (const bool ledger : {true, false}) {
    o.ledger = ledger;
    const PaperRun r = run_paper_scene(s, s.run.dt, 5.5, o);
    ASSERT_TRUE(r.breach.has_value()) << "ledger " << ledger;
    EXPECT_EQ(r.breach->what, ledger ? "energy" : "kinetic") << r.breach->message();
    EXPECT_EQ(r.breach->step, fault) << r.breach->message();
    std::printf("ledger %s: %s\n", ledger ? "on" : "off", r.breach->message().c_str());
  }
  o.ledger = false;
  o.limits = without_energy_guards();
  const PaperRun r = run_paper_scene(s, s.run.dt, 8.0, o);
  EXPECT_FALSE(r.breach.has_value()) << "the other guards miss this fault: " << r.breach->message();
}

// dt = 3x the stability bound (past the scene's refusal): the run stays finite, no other guard trips
// in 10 time units, and its books are off by 21-27 %; the energy guard stops it at step 600 (t = 1.4).
// The kinetic guard does not see it (no jump: the error accumulates).
TEST(Guards, ThreeTimesTheStabilityBoundTripsTheEnergyGuard) {
  Scene s = paper_scene({"gravity.angle=23", "vibration.amplitude=0.5", "vibration.frequency=5"});
  s.run.dt = 3.0 * advise_time_step(s).stability_limit;
  const PaperRun r = run_paper_scene(s, s.run.dt, 10.0);
  ASSERT_TRUE(r.breach.has_value());
  EXPECT_EQ(r.breach->what, "energy") << r.breach->message();
  EXPECT_LT(r.time, 5.0);
  std::printf("%s\n", r.breach->message().c_str());
  PaperRunOptions o;
  o.limits = GuardLimits{};
  o.limits->max_energy_error = 1e300;
  const PaperRun without = run_paper_scene(s, s.run.dt, 10.0, o);
  EXPECT_FALSE(without.breach.has_value()) << without.breach->message();
  EXPECT_GT(without.worst_relative_residual, 0.1);
}
