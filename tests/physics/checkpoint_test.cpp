// A run resumed from a checkpoint continues bit for bit as if it had never stopped.
#include "io/checkpoint.hpp"

#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>

#include "scene/scene.hpp"
#include "setup/bumpy_base.hpp"
#include "setup/initial_packing.hpp"

using namespace vibrochute;

// With the energy ledger kept, as runs keep it: its running sums continue bit for bit too.
namespace {

// A run checkpointed `after_build` steps after a neighbour rebuild and resumed in a fresh simulation
// ends bit for bit where an uninterrupted run does.
void expect_resume_identical(std::int64_t after_build) {
  const Scene s =
      load_scene(VIBROCHUTE_SOURCE_DIR "/campaigns/scenes/paper.toml",
                 {"grains.count=300", "base.bed_count=250", "vibration.amplitude=0.1", "vibration.frequency=1"});
  Physics physics = physics_from_scene(s);
  physics.ledger = true;
  const BumpyBase base = build_bumpy_base(s);
  const Grains start = make_initial_grains(s, base);
  const std::int64_t total = 130000;

  Simulation straight(start, physics);
  straight.setup();
  straight.run(total);

  Simulation first(start, physics);
  first.setup();
  first.run(100000);
  const auto builds = first.neighbors().builds();
  while (first.neighbors().builds() == builds) first.step();
  for (std::int64_t k = 0; k < after_build; ++k) first.step();
  ASSERT_EQ(first.neighbors().builds(), builds + 1) << "the checkpoint should fall between two rebuilds";
  ASSERT_LT(first.steps(), total);
  const std::string path = (std::filesystem::temp_directory_path() / "vibrochute_checkpoint.h5").string();
  {
    auto f = H5File::create(path);
    write_simulation_state(f, "/state", first);
  }
  ASSERT_GT(first.neighbors().open_contacts(first.grains()).size(), 10u) << "test needs open contacts";

  Simulation resumed(start, physics);  // a fresh process would build this from the scene
  read_simulation_state(H5File::open(path), "/state", resumed);
  EXPECT_EQ(resumed.steps(), first.steps());
  resumed.run(total - resumed.steps());

  const Grains& a = straight.grains();
  const Grains& b = resumed.grains();
  EXPECT_TRUE(a.x == b.x && a.y == b.y && a.z == b.z) << "positions differ";
  EXPECT_TRUE(a.vx == b.vx && a.vy == b.vy && a.vz == b.vz) << "velocities differ";
  EXPECT_TRUE(a.wx == b.wx && a.wy == b.wy && a.wz == b.wz) << "angular velocities differ";
  const LedgerBalance la = straight.ledger_balance(), lb = resumed.ledger_balance();
  EXPECT_EQ(std::memcmp(&la, &lb, sizeof la), 0) << "the ledger differs";
  EXPECT_GT(la.dissipated_friction, 0.0);
}

}  // namespace

TEST(Checkpoint, ResumedRunIsBitIdenticalToAnUninterruptedOne) { expect_resume_identical(0); }

// Between two rebuilds the positions are unwrapped and the list is older than the state: the
// checkpoint keeps the list's reference positions (a flow at rest, which never rebuilds, can stop).
TEST(Checkpoint, ResumedBetweenRebuildsIsBitIdenticalToo) { expect_resume_identical(37); }
