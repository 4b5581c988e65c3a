// One case on several threads follows the same trajectory, bit for bit, as on one: positions,
// velocities, spins, springs and the energy ledger, over neighbour rebuilds, near-list remakes and
// contacts that open and close, for the fixed and the vibrated base.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>
#include <optional>

#include "app/make_simulation.hpp"
#include "same_bits.hpp"
#include "scene/scene.hpp"
#include "setup/bumpy_base.hpp"
#include "setup/initial_packing.hpp"
#include "sim/simulation.hpp"

using namespace vibrochute;
using vibrochute::test::same_grain_state;
using vibrochute::test::same_springs;

namespace {

void expect_same_trajectory_on(const std::vector<std::string>& sets, bool ledger, std::size_t min_contacts) {
  const Scene s = load_scene(VIBROCHUTE_SOURCE_DIR "/campaigns/scenes/paper.toml", sets);
  Physics physics = physics_from_scene(s);
  physics.ledger = ledger;
  const BumpyBase base = build_bumpy_base(s);
  const Grains start = make_initial_grains(s, base);
  const std::int64_t steps = 160000, chunk = 4000;  // the fall and landing: contacts open and close

  // The one-thread reference, kept at the end and at `early` (three threads on a two-core machine
  // wait on each other's time slices: they run the shorter stretch).
  const std::int64_t early = 40000;
  Simulation one(start, physics);
  one.setup();
  std::optional<Simulation> one_early;
  std::size_t most_contacts = 0;
  for (std::int64_t k = 0; k < steps; k += chunk) {
    if (k == early) one_early.emplace(one);
    one.run(chunk);
    most_contacts = std::max(most_contacts, one.stats().contacts);
  }
  ASSERT_GT(one.neighbors().builds(), 5u) << "the test needs neighbour rebuilds";
  ASSERT_GT(most_contacts, min_contacts) << "the test needs contacts";
  for (int threads : {2, 3}) {
    const Simulation& ref = threads == 2 ? one : *one_early;
    Simulation many(start, physics);
    many.set_threads(threads);
    ASSERT_EQ(many.threads(), threads);
    many.setup();
    many.run(ref.steps());
    EXPECT_TRUE(same_grain_state(ref.grains(), many.grains())) << threads << " threads: the trajectory differs";
    EXPECT_TRUE(same_springs(ref.neighbors().pairs(), many.neighbors().pairs())) << threads << " threads: springs";
    EXPECT_EQ(ref.neighbors().builds(), many.neighbors().builds());
    EXPECT_EQ(ref.stats().contacts, many.stats().contacts);
    EXPECT_EQ(ref.stats().max_overlap, many.stats().max_overlap);
    if (ledger) {
      const LedgerBalance la = ref.ledger_balance(), lb = many.ledger_balance();
      EXPECT_EQ(std::memcmp(&la, &lb, sizeof la), 0) << threads << " threads: the ledger differs";
    }
  }
}

}  // namespace

TEST(Threads, FixedBaseIsBitIdenticalOnTwoAndThreeThreads) {
  // Below the flow threshold: the layer lands and packs, many lasting contacts.
  expect_same_trajectory_on({"grains.count=300", "base.bed_count=250", "gravity.angle=20"}, true, 100);
}

TEST(Threads, VibratedBaseIsBitIdenticalOnTwoAndThreeThreads) {
  expect_same_trajectory_on({"grains.count=300", "base.bed_count=250", "gravity.angle=20", "vibration.amplitude=0.1",
                             "vibration.frequency=1"},
                            false, 20);  // the shaken layer is a dense gas: fewer, shorter contacts
}

TEST(Threads, ACopyRunsOnAsManyThreads) {
  const Scene s =
      load_scene(VIBROCHUTE_SOURCE_DIR "/campaigns/scenes/paper.toml", {"grains.count=50", "base.bed_count=250"});
  const BumpyBase base = build_bumpy_base(s);
  Simulation a = make_simulation(s, base);
  a.set_threads(2);
  const Simulation b = a;
  EXPECT_EQ(b.threads(), 2);
  EXPECT_THROW(a.set_threads(0), std::invalid_argument);
}
