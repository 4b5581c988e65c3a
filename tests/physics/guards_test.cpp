// Planted faults: each guard stops on the fault it exists for, naming what crossed what.
#include <gtest/gtest.h>

#include "observe/guards.hpp"
#include "two_grain.hpp"

using namespace vibrochute;
using namespace vibrochute::testing;

namespace {
Simulation pair_at(double separation) {
  Grains g;
  g.add(5.0, 5.0, 5.0, 0.5, sphere_mass(1.0), 10);
  g.add(5.0 + separation, 5.0, 5.0, 0.5, sphere_mass(1.0), 11);
  g.n_flowing = 2;
  Simulation sim(std::move(g), paper_physics());
  sim.setup();
  return sim;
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
