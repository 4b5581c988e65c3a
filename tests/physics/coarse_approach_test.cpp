// The coarse-dt approach's switch (Simulation::switch_time_step): after it the simulation is the
// one a fresh simulation at the new dt would be from the same state, springs included, bit for bit.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "app/make_simulation.hpp"
#include "io/checkpoint.hpp"
#include "scene/scene.hpp"
#include "setup/bumpy_base.hpp"
#include "setup/initial_packing.hpp"

using namespace vibrochute;

namespace {
// Powers of two: s dt is exact in both, so a fresh fine-dt simulation can stand at the switch's time.
constexpr double kCoarse = 1.0 / 4096, kFine = 1.0 / 16384;

Scene small_vibrated(const std::string& amplitude = "0.3", const std::string& frequency = "3") {
  return load_scene(VIBROCHUTE_SOURCE_DIR "/campaigns/scenes/paper.toml",
                    {"grains.count=300", "base.bed_count=250", "vibration.amplitude=" + amplitude,
                     "vibration.frequency=" + frequency});
}

void expect_same_state(const Simulation& a, const Simulation& b) {
  const Grains& p = a.grains();
  const Grains& q = b.grains();
  EXPECT_TRUE(p.x == q.x && p.y == q.y && p.z == q.z) << "positions differ";
  EXPECT_TRUE(p.vx == q.vx && p.vy == q.vy && p.vz == q.vz) << "velocities differ";
  EXPECT_TRUE(p.wx == q.wx && p.wy == q.wy && p.wz == q.wz) << "angular velocities differ";
  EXPECT_EQ(a.time(), b.time());
}
}  // namespace

TEST(CoarseApproach, SwitchedSimulationIsAFreshOneAtTheNewDt) {
  const Scene s = small_vibrated("0.1", "1");  // gentle (S = 0.4): a dense layer with open springs
  Physics physics = physics_from_scene(s);
  physics.ledger = true;
  const BumpyBase base = build_bumpy_base(s);
  const Grains start = make_initial_grains(s, base);

  physics.dt = kCoarse;
  Simulation switched(start, physics);
  switched.setup();
  switched.run(10 * 4096);  // t = 10: settled onto the base, flowing
  const std::string path = (std::filesystem::temp_directory_path() / "vibrochute_coarse_switch.h5").string();
  {
    auto f = H5File::create(path);
    write_simulation_state(f, "/state", switched);
  }
  ASSERT_GT(switched.neighbors().open_contacts(switched.grains()).size(), 10u) << "test needs open springs";
  // What makes the two differ if the switch kept a stale integration factor or dt: planted once.
  switched.switch_time_step(kFine);
  EXPECT_EQ(switched.physics().dt, kFine);
  EXPECT_EQ(switched.time(), 10.0);

  // A fresh simulation at the fine dt, restored from the same state, its clock standing at t = 10.
  physics.dt = kFine;
  Simulation fresh(start, physics);
  read_simulation_state(H5File::open(path), "/state", fresh, /*ledger=*/false);
  fresh.set_steps(4 * 10 * 4096);
  ASSERT_EQ(fresh.time(), 10.0);
  // Both continue from the forces of the state they hold.
  switched.run(4000);
  fresh.run(4000);
  expect_same_state(switched, fresh);
}

// A simulation checkpointed after its switch resumes at the new dt with the same clock.
TEST(CoarseApproach, CheckpointAfterTheSwitchResumesBitForBit) {
  const Scene s = small_vibrated();
  Physics physics = physics_from_scene(s);
  physics.ledger = true;
  physics.dt = 2e-4;
  const BumpyBase base = build_bumpy_base(s);
  const Grains start = make_initial_grains(s, base);
  Simulation straight(start, physics);
  straight.setup();
  straight.run(10000);
  straight.switch_time_step(5e-5);
  straight.run(3000);
  const std::string path = (std::filesystem::temp_directory_path() / "vibrochute_coarse_resume.h5").string();
  {
    auto f = H5File::create(path);
    write_simulation_state(f, "/state", straight);
  }
  Simulation resumed(start, physics);
  read_simulation_state(H5File::open(path), "/state", resumed);
  EXPECT_EQ(resumed.clock().switch_step, 10000);
  EXPECT_EQ(resumed.physics().dt, 5e-5);
  straight.run(5000);
  resumed.run(5000);
  expect_same_state(straight, resumed);
  const LedgerBalance a = straight.ledger_balance(), b = resumed.ledger_balance();
  EXPECT_EQ(a.residual, b.residual);
}

// The energy ledger books the switch: its residual stays within the coarse dt's bound, the base's
// phase is continuous (no jolt), and a second switch is refused.
TEST(CoarseApproach, LedgerAndBasePhaseAreContinuousAcrossTheSwitch) {
  const Scene s = small_vibrated();
  Simulation sim = make_simulation(s, build_bumpy_base(s), {.ledger = true, .dt = 2e-4});
  sim.setup();
  sim.run(12345);
  const double t = sim.time();
  const double offset_before = sim.physics().motion.offset(t);
  const double residual_before = sim.ledger_balance().residual;
  sim.switch_time_step(5e-5);
  EXPECT_EQ(sim.time(), t);
  EXPECT_EQ(sim.physics().motion.offset(sim.time()), offset_before);
  sim.run(40000);  // 2 time units at the fine dt
  const LedgerBalance b = sim.ledger_balance();
  EXPECT_LT(std::abs(b.residual - residual_before), 1e-3 * b.scale) << "the switch broke the energy budget";
  EXPECT_THROW(sim.switch_time_step(1e-5), std::logic_error);
}
