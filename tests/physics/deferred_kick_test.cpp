// A step without the ledger leaves its weight and second half kick to the next step's first pass
// (Simulation::finish_step): a run that is never looked at between steps must follow, bit for bit,
// the trajectory of one looked at after every step (each look finishes the step at once), over
// landings, rebuilds, near-list remakes and a switch of the time step, on one thread and on two.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <utility>

#include "contact/pair_forces.hpp"
#include "same_bits.hpp"
#include "scene/scene.hpp"
#include "setup/bumpy_base.hpp"
#include "setup/initial_packing.hpp"
#include "sim/simulation.hpp"

using namespace vibrochute;
using vibrochute::test::same_grain_state;
using vibrochute::test::same_springs;

namespace {

// Runs `steps` steps, then (if switch_dt > 0) switches the time step and runs `steps` more; with
// `look`, reads the grains after every step. `most_contacts`: the most contacts a step had.
Simulation run(const Grains& start, const Physics& physics, int threads, int steps, double switch_dt, bool look,
               std::size_t& most_contacts) {
  Simulation s(start, physics);
  s.set_threads(threads);
  s.setup();
  double seen = 0;  // what each look read (each look finishes the step there and then)
  const auto stretch = [&] {
    for (int k = 0; k < steps; ++k) {
      s.step();
      most_contacts = std::max(most_contacts, s.stats().contacts);
      if (look) seen += s.grains().vx[0];
    }
  };
  stretch();
  if (switch_dt > 0) {
    s.switch_time_step(switch_dt);
    stretch();
  }
  EXPECT_TRUE(std::isfinite(seen));
  return s;
}

// `steps`: enough for the fall and the landing (contacts that open and close).
void expect_same_trajectory(const std::vector<std::string>& sets, int steps, double switch_dt,
                            std::size_t min_contacts = 100) {
  const Scene scene = load_scene(VIBROCHUTE_SOURCE_DIR "/campaigns/scenes/paper.toml", sets);
  const Physics physics = physics_from_scene(scene);
  ASSERT_FALSE(physics.ledger) << "the ledger finishes each step at once: nothing deferred to test";
  const Grains start = make_initial_grains(scene, build_bumpy_base(scene));
  for (int threads : {1, 2}) {
    std::size_t most_contacts = 0;
    const Simulation looked = run(start, physics, threads, steps, switch_dt, true, most_contacts);
    const Simulation unseen = run(start, physics, threads, steps, switch_dt, false, most_contacts);
    ASSERT_GT(std::as_const(looked).neighbors().builds(), 3u) << "the test needs rebuilds";
    ASSERT_GT(most_contacts, min_contacts) << "the test needs contacts";
    EXPECT_TRUE(same_grain_state(looked.grains(), unseen.grains())) << threads << " thread(s): the trajectory differs";
    EXPECT_TRUE(same_springs(looked.neighbors().pairs(), unseen.neighbors().pairs()))
        << threads << " thread(s): the springs differ";
  }
}

}  // namespace

TEST(DeferredKick, UnseenStepsFollowTheLookedAtTrajectory_Fixed) {
  expect_same_trajectory({"grains.count=300", "base.bed_count=250", "gravity.angle=20"}, 160000, 0.0);
}

TEST(DeferredKick, UnseenStepsFollowTheLookedAtTrajectory_Vibrated) {
  expect_same_trajectory({"grains.count=300", "base.bed_count=250", "gravity.angle=20", "vibration.amplitude=0.1",
                          "vibration.frequency=1"},
                         160000, 0.0, 20);  // the shaken layer is a dense gas: fewer, shorter contacts
}

// The switch finishes the last step at the time step it ran at.
TEST(DeferredKick, UnseenStepsFollowTheLookedAtTrajectory_TimeStepSwitched) {
  expect_same_trajectory({"grains.count=300", "base.bed_count=250", "gravity.angle=20", "run.dt=1e-4"}, 100000, 5e-5);
}

// A step that left its sums in the force loop's rows (one thread, kick deferred) followed by steps
// on two threads (whose shared pass reads the columns): the first of them reads the rows on one
// thread, so the run follows the one-thread trajectory bit for bit.
TEST(DeferredKick, ASwitchToTwoThreadsMidRunFollowsOneThread) {
  const Scene scene = load_scene(VIBROCHUTE_SOURCE_DIR "/campaigns/scenes/paper.toml",
                                 {"grains.count=300", "base.bed_count=250", "gravity.angle=20"});
  const Physics physics = physics_from_scene(scene);
  const Grains start = make_initial_grains(scene, build_bumpy_base(scene));
  Simulation one(start, physics), switched(start, physics);
  one.setup(), switched.setup();
  const int landed = 150000, more = 4000;  // landed: the layer packed, the rows in use
  one.run(landed + more);
  switched.run(landed);
  ASSERT_TRUE(switched.workspace().forces_in_rows) << "the test needs the last step's sums left in the rows";
  switched.set_threads(2);
  switched.run(more);
  EXPECT_TRUE(same_grain_state(one.grains(), switched.grains())) << "the trajectory differs after the switch";
  EXPECT_TRUE(same_springs(one.neighbors().pairs(), switched.neighbors().pairs())) << "the springs differ";
}

// A scene of more grains than the rows written back may hold (kRowsUpTo) but fewer than the rows
// kept for the next pass may (kKeptRowsUpTo): one thread keeps its sums in the rows and reads them in
// the next step's pass; two threads' team loop never uses rows. From the same landed layer, both
// must follow the same trajectory bit for bit.
TEST(DeferredKick, RowsKeptBeyondTheWrittenBackLimitFollowTwoThreads) {
  const Scene scene = load_scene(
      VIBROCHUTE_SOURCE_DIR "/campaigns/scenes/paper.toml",
      {"box.length=30", "box.width=30", "base.tiles=3", "grains.count=5000", "gravity.angle=20", "run.dt=1e-4"});
  const Physics physics = physics_from_scene(scene);
  Simulation landing(make_initial_grains(scene, build_bumpy_base(scene)), physics);
  landing.setup();
  landing.run(60000);  // 6 time units: the layer has landed
  const Grains landed = landing.grains();
  ASSERT_GT(landed.n_flowing, detail::kRowsUpTo)
      << "the test needs more flowing grains than the written-back rows hold";
  ASSERT_LE(landed.size(), detail::kKeptRowsUpTo);
  Simulation one(landed, physics), two(landed, physics);
  two.set_threads(2);
  one.setup(), two.setup();
  const int steps = 3000;
  one.run(steps), two.run(steps);
  ASSERT_TRUE(one.workspace().forces_in_rows) << "the test needs the one-thread step's sums kept in the rows";
  ASSERT_GT(one.stats().contacts * 6, landed.size()) << "the test needs contacts";
  EXPECT_TRUE(same_grain_state(one.grains(), two.grains())) << "one thread's trajectory differs from two threads'";
  EXPECT_TRUE(same_springs(one.neighbors().pairs(), two.neighbors().pairs())) << "the springs differ";
}
