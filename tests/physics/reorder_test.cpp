// run.reorder = "cells" (the grains renumbered in cell order at each neighbour rebuild): the same
// physics as creation order to round-off, deterministic, the same bits on any thread count and
// after a resume, and outputs list grains by id whatever the slots.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <map>

#include "io/checkpoint.hpp"
#include "scene/scene.hpp"
#include "setup/bumpy_base.hpp"
#include "setup/initial_packing.hpp"
#include "sim/simulation.hpp"

using namespace vibrochute;

namespace {

struct Fixture {
  Scene scene;
  Grains start;
  Physics physics;
};

// 300 grains landing on a vibrated base: rebuilds, contacts opening and closing.
const Fixture& fixture() {
  static const Fixture f = [] {
    Fixture x;
    x.scene =
        load_scene(VIBROCHUTE_SOURCE_DIR "/campaigns/scenes/paper.toml",
                   {"grains.count=300", "base.bed_count=250", "vibration.amplitude=0.1", "vibration.frequency=1"});
    x.start = make_initial_grains(x.scene, build_bumpy_base(x.scene));
    x.physics = physics_from_scene(x.scene);
    x.physics.ledger = true;
    return x;
  }();
  return f;
}

Physics reordering() {
  Physics p = fixture().physics;
  p.reorder = true;
  return p;
}

bool same_bits(const Grains& a, const Grains& b) {
  for (auto m : {&Grains::x, &Grains::y, &Grains::z, &Grains::vx, &Grains::vy, &Grains::vz, &Grains::wx, &Grains::wy,
                 &Grains::wz, &Grains::fx, &Grains::fy, &Grains::fz})
    if ((a.*m).size() != (b.*m).size() || std::memcmp((a.*m).data(), (b.*m).data(), (a.*m).size() * 8) != 0)
      return false;
  return a.id == b.id;
}

}  // namespace

TEST(Reorder, RenumbersTheSlotsAndStaysDeterministic) {
  Simulation a(fixture().start, reordering()), b(fixture().start, reordering());
  a.setup(), b.setup();
  a.run(140000), b.run(140000);
  EXPECT_FALSE(slots_by_id(a.grains()).empty()) << "the slots were never renumbered";
  EXPECT_TRUE(same_bits(a.grains(), b.grains()));
  Grains copy;
  const Grains& ordered = in_id_order(a.grains(), copy);
  for (std::size_t k = 0; k < ordered.size(); ++k) ASSERT_EQ(ordered.id[k], static_cast<std::int64_t>(k));
}

TEST(Reorder, IsTheSamePhysicsAsCreationOrderToRoundOff) {
  // A layer landing and packing on the fixed base at 20 deg (many lasting contacts), from a state in
  // creation order, 2000 steps both ways: every grain where the other run has it, to round-off
  // grown over the steps (not bit for bit: the sums run in another order).
  const Scene scene = load_scene(VIBROCHUTE_SOURCE_DIR "/campaigns/scenes/paper.toml",
                                 {"grains.count=300", "base.bed_count=250", "gravity.angle=20"});
  Physics creation = physics_from_scene(scene), cells = creation;
  cells.reorder = true;
  Simulation off(make_initial_grains(scene, build_bumpy_base(scene)), creation);
  off.setup();
  off.run(140000);  // t = 7: landing
  Simulation on(off.grains(), cells);
  on.setup();
  off = Simulation(off.grains(), creation);
  off.setup();
  const auto builds = on.neighbors().builds();
  std::size_t most_contacts = 0;
  for (int k = 0; k < 20; ++k) {
    off.run(100), on.run(100);
    most_contacts = std::max(most_contacts, off.stats().contacts);
  }
  ASSERT_GT(on.neighbors().builds(), builds) << "the test needs a renumbering rebuild";
  ASSERT_FALSE(slots_by_id(on.grains()).empty());
  std::map<std::int64_t, std::size_t> slot;
  for (std::size_t k = 0; k < on.grains().size(); ++k) slot[on.grains().id[k]] = k;
  double worst = 0;
  for (std::size_t k = 0; k < off.grains().size(); ++k) {
    const std::size_t q = slot.at(off.grains().id[k]);
    worst =
        std::max({worst, std::abs(off.grains().x[k] - on.grains().x[q]), std::abs(off.grains().z[k] - on.grains().z[q]),
                  std::abs(off.grains().vx[k] - on.grains().vx[q])});
  }
  EXPECT_LT(worst, 1e-9) << "another trajectory, not another rounding";
  EXPECT_GT(most_contacts, 50u) << "the test needs contacts";
}

TEST(Reorder, TheSameBitsOnTwoThreads) {
  Simulation one(fixture().start, reordering()), two(fixture().start, reordering());
  two.set_threads(2);
  one.setup(), two.setup();
  one.run(140000), two.run(140000);
  EXPECT_TRUE(same_bits(one.grains(), two.grains()));
  const LedgerBalance la = one.ledger_balance(), lb = two.ledger_balance();
  EXPECT_EQ(std::memcmp(&la, &lb, sizeof la), 0);
}

TEST(Reorder, AResumedRunContinuesBitForBit) {
  Simulation straight(fixture().start, reordering());
  straight.setup();
  straight.run(150000);
  Simulation first(fixture().start, reordering());
  first.setup();
  first.run(130000);
  ASSERT_FALSE(slots_by_id(first.grains()).empty());
  const std::string path = (std::filesystem::temp_directory_path() / "vibrochute_reorder_checkpoint.h5").string();
  {
    auto f = H5File::create(path);
    write_simulation_state(f, "/state", first);
  }
  Simulation resumed(fixture().start, reordering());  // a fresh process: slots in creation order
  read_simulation_state(H5File::open(path), "/state", resumed);
  resumed.run(150000 - resumed.steps());
  EXPECT_TRUE(same_bits(straight.grains(), resumed.grains()));
  const LedgerBalance la = straight.ledger_balance(), lb = resumed.ledger_balance();
  EXPECT_EQ(std::memcmp(&la, &lb, sizeof la), 0);
  std::filesystem::remove(path);
}
