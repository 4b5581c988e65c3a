// The neighbour list's rebuild test, answered by the near list's while it can
// (Simulation::neighbour_list_outdated): the schedule must be the plain test's, step by step. A step
// that did not rebuild ran its test at the positions it ends with (the drift and the base's motion
// come before it; the force loop and the second half kick move no grain), so the plain test there
// must say no rebuild.
#include <gtest/gtest.h>

#include <utility>

#include "scene/scene.hpp"
#include "setup/bumpy_base.hpp"
#include "setup/initial_packing.hpp"
#include "sim/simulation.hpp"

using namespace vibrochute;

namespace {

// Counts the steps whose test the near list answered and the plain test would have answered
// otherwise; returns the rebuilds.
std::size_t check_schedule(const std::vector<std::string>& sets, int steps) {
  const Scene scene = load_scene(VIBROCHUTE_SOURCE_DIR "/campaigns/scenes/paper.toml", sets);
  Simulation s(make_initial_grains(scene, build_bumpy_base(scene)), physics_from_scene(scene));
  s.setup();
  const std::size_t first = s.neighbors().builds();
  for (int k = 0; k < steps; ++k) {
    const std::size_t before = s.neighbors().builds();
    s.step();
    const NeighborList& nl = std::as_const(s).neighbors();
    if (nl.builds() == before) {
      EXPECT_FALSE(nl.needs_rebuild(s.grains()))
          << "step " << s.steps() << " skipped a rebuild the plain test asks for";
      if (::testing::Test::HasFailure()) break;
    }
  }
  return s.neighbors().builds() - first;
}

}  // namespace

// Grains falling onto a vibrated base: fast, rebuilds every few tens of steps.
TEST(RebuildSchedule, NearListAnswersOnlyWhatThePlainTestWould_Vibrated) {
  const std::size_t rebuilds = check_schedule(
      {"grains.count=300", "base.bed_count=250", "vibration.amplitude=0.1", "vibration.frequency=1"}, 40000);
  EXPECT_GT(rebuilds, 10u);
}

// A settled, flowing layer on the fixed base: slow, so the near list answers most steps.
TEST(RebuildSchedule, NearListAnswersOnlyWhatThePlainTestWould_Fixed) {
  const std::size_t rebuilds = check_schedule({"grains.count=300", "base.bed_count=250"}, 40000);
  EXPECT_GT(rebuilds, 2u);
}
