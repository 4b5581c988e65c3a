// The step loop allocates nothing once its buffers have grown to size: every scratch array lives in
// the simulation (workspace, neighbour list, team), so a long run touches the allocator only while it
// warms up. Counted by replacing the global operator new in this test binary.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>

#include "app/make_simulation.hpp"
#include "scene/scene.hpp"
#include "setup/bumpy_base.hpp"
#include "setup/initial_packing.hpp"
#include "sim/simulation.hpp"

namespace {
std::atomic<std::size_t> g_allocations{0};
}  // namespace

// Out of line, so GCC does not see malloc and free meet a new-expression once inlined (its
// -Wmismatched-new-delete would take this, a valid replacement, for a mismatch).
[[gnu::noinline]] void* operator new(std::size_t size) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(size ? size : 1)) return p;
  throw std::bad_alloc();
}
[[gnu::noinline]] void operator delete(void* p) noexcept { std::free(p); }
[[gnu::noinline]] void operator delete(void* p, std::size_t) noexcept { std::free(p); }

using namespace vibrochute;

namespace {

std::size_t allocations_in_steps(int threads, bool vibrated, bool reorder = false) {
  std::vector<std::string> sets = {"grains.count=300", "base.bed_count=250", "gravity.angle=24"};
  if (reorder) sets.push_back("run.reorder=cells");
  if (vibrated) sets.insert(sets.end(), {"vibration.amplitude=0.2", "vibration.frequency=2"});
  const Scene s = load_scene(VIBROCHUTE_SOURCE_DIR "/campaigns/scenes/paper.toml", sets);
  // The ledger on, as runs step it.
  Simulation sim = make_simulation(s, build_bumpy_base(s), {.ledger = true, .threads = threads});
  sim.setup();
  // Landed and flowing (t = 20): the lists have grown to their working size (buffers keep 25 %
  // headroom over their largest size, engine/contact/pair_forces.hpp grow_to). Before t ~ 10 the
  // layer still compacts and its pair count still climbs, which rightly allocates.
  sim.run(400000);
  const auto builds = sim.neighbors().builds();
  const std::size_t before = g_allocations.load();
  sim.run(40000);
  const std::size_t during = g_allocations.load() - before;
  EXPECT_GT(sim.neighbors().builds(), builds) << "the counted stretch should include neighbour rebuilds";
  EXPECT_GT(sim.stats().contacts, 0u);
  return during;
}

}  // namespace

TEST(NoAllocation, StepsOfAFlowAllocateNothingOnceWarm) {
  EXPECT_EQ(allocations_in_steps(1, false), 0u) << "fixed base, one thread";
  EXPECT_EQ(allocations_in_steps(1, true), 0u) << "vibrated base, one thread";
  EXPECT_EQ(allocations_in_steps(2, true), 0u) << "vibrated base, two threads";
  EXPECT_EQ(allocations_in_steps(1, true, true), 0u) << "vibrated base, slots renumbered at each rebuild";
}

TEST(NoAllocation, TheCounterSeesAnAllocation) {
  const std::size_t before = g_allocations.load();
  auto* v = new std::vector<double>(100);
  EXPECT_GE(g_allocations.load() - before, 2u);
  delete v;
}
