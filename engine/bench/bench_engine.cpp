// Google Benchmark cases of the engine on the paper's scene in steady flow: the cost of each effect
// and of the unoptimised path. Counters: ns per particle-step.
#include <benchmark/benchmark.h>

#include <algorithm>

#include "bench/flow_state.hpp"
#include "contact/pair_forces.hpp"
#include "io/frames.hpp"
#include "scene/scene.hpp"

using namespace vibrochute;

namespace {

const std::vector<std::string> kFixed = {"gravity.angle=26"};
const std::vector<std::string> kVibrated = {"gravity.angle=26", "vibration.amplitude=0.5", "vibration.frequency=5"};
const std::vector<std::string> kFrictionless = {"gravity.angle=26", "contact.friction=0"};

void report(benchmark::State& state, const Simulation& sim) {
  // Reported as a rate: particle-steps per second (1e9 / rate = ns per particle-step).
  state.counters["particle_steps"] =
      benchmark::Counter(static_cast<double>(sim.grains().size()), benchmark::Counter::kIsIterationInvariantRate);
  state.counters["contacts"] = static_cast<double>(sim.stats().contacts);
  state.counters["candidates"] = static_cast<double>(sim.neighbors().pairs().size());
  state.counters["near"] = static_cast<double>(sim.workspace().near.pairs.size());
}

// Builds of the neighbour list and of the near list per 1000 steps of the timed loop.
struct BuildRates {
  std::size_t builds, near_builds;
  explicit BuildRates(const Simulation& sim)
      : builds(sim.neighbors().builds()), near_builds(sim.workspace().near.builds) {}
  void report(benchmark::State& state, const Simulation& sim) const {
    const double per = 1000.0 / static_cast<double>(std::max<benchmark::IterationCount>(state.iterations(), 1));
    state.counters["builds_per_1000"] = per * static_cast<double>(sim.neighbors().builds() - builds);
    state.counters["near_builds_per_1000"] = per * static_cast<double>(sim.workspace().near.builds - near_builds);
  }
};

// With `ledger`, the same state stepped with the energy ledger kept (sim/energy_ledger.hpp), as
// `vibrochute run` steps it: BM_Step*Ledger / BM_Step* is the ledger's cost.
void step_scene(benchmark::State& state, const std::vector<std::string>& sets, bool ledger = false, int threads = 1) {
  auto sim = bench::flowing_state(VIBROCHUTE_SOURCE_DIR, sets, 20.0, ledger);
  sim->set_threads(threads);
  const BuildRates rates(*sim);
  for (auto _ : state) sim->step();
  report(state, *sim);
  rates.report(state, *sim);
}

void BM_StepFixed(benchmark::State& s) { step_scene(s, kFixed); }
void BM_StepFixedLedger(benchmark::State& s) { step_scene(s, kFixed, true); }
void BM_StepVibrated(benchmark::State& s) { step_scene(s, kVibrated); }
void BM_StepVibratedLedger(benchmark::State& s) { step_scene(s, kVibrated, true); }
void BM_StepFrictionless(benchmark::State& s) { step_scene(s, kFrictionless); }
// One case on several threads (Simulation::set_threads): the argument is the thread count.
void BM_StepFixedThreads(benchmark::State& s) { step_scene(s, kFixed, true, static_cast<int>(s.range(0))); }
void BM_StepVibratedThreads(benchmark::State& s) { step_scene(s, kVibrated, true, static_cast<int>(s.range(0))); }

// Frames (io/frames.hpp) in the step loop as `vibrochute run` has them, on the state of BM_StepFixed:
// off (frames.interval = 0, the default: one comparison a step) and on at a movie's rate (a frame every
// 0.02 time units, every 400 steps, kept in memory: under the 32 MiB of a segment).
void step_with_frames(benchmark::State& state, const std::string& interval) {
  auto sim = bench::flowing_state(VIBROCHUTE_SOURCE_DIR, kFixed);
  auto sets = kFixed;
  sets.insert(sets.end(), {"frames.interval=" + interval, "frames.start=" + std::to_string(sim->time())});
  FrameRecorder frames(load_scene(VIBROCHUTE_SOURCE_DIR "/campaigns/scenes/paper.toml", sets), "build/bench/frames.h5");
  frames.start();
  for (auto _ : state) {
    sim->step();
    frames.after_step(*sim);
  }
  report(state, *sim);
  state.counters["frames"] = static_cast<double>(frames.count());
  frames.remove_segments();
}
void BM_StepFixedFramesOff(benchmark::State& s) { step_with_frames(s, "0"); }
void BM_StepFixedFrames(benchmark::State& s) { step_with_frames(s, "0.02"); }

// The fixed-base state stepped by a simulation that composes the fixed-base kernel, and by one
// forced through the moving-base kernel (a base oscillating by 1e-12 d: the same physics to
// round-off, every per-step cost of a vibrated base paid). Both restart from the same grains.
void step_fixed_through(benchmark::State& state, bool moving_kernel) {
  auto flowing = bench::flowing_state(VIBROCHUTE_SOURCE_DIR, kFixed);
  Physics physics = flowing->physics();
  if (moving_kernel) physics.motion = BaseMotion{1e-12, 2 * 3.141592653589793 * 5};
  Simulation sim(flowing->grains(), physics);
  sim.setup();
  for (auto _ : state) sim.step();
  report(state, sim);
  state.SetLabel(sim.kernel_name());
}
void BM_StepFixedComposed(benchmark::State& s) { step_fixed_through(s, false); }
// One neighbour-list build (NeighborList::build) on the flowing state: its cost per build, which the
// step pays once every so many steps (the `candidates` counter: the pairs it makes).
void rebuild_pairs(benchmark::State& state, const std::vector<std::string>& sets) {
  auto sim = bench::flowing_state(VIBROCHUTE_SOURCE_DIR, sets);
  for (auto _ : state) sim->neighbors().build(sim->grains());
  state.counters["candidates"] = static_cast<double>(sim->neighbors().pairs().size());
  state.counters["grains"] = static_cast<double>(sim->grains().size());
}
void BM_NeighborRebuildFixed(benchmark::State& s) { rebuild_pairs(s, kFixed); }
void BM_NeighborRebuildVibrated(benchmark::State& s) { rebuild_pairs(s, kVibrated); }
void BM_StepFixedThroughMovingKernel(benchmark::State& s) { step_fixed_through(s, true); }

// Force evaluation alone: the production loop against the reference (unoptimised) loop, and a
// frictionless scene run through the friction kernel (what an engine without composition pays).
template <class Normal, class Tangential, bool Reference>
void forces(benchmark::State& state, const std::vector<std::string>& sets) {
  auto sim = bench::flowing_state(VIBROCHUTE_SOURCE_DIR, sets);
  // The loop's own workspace: the production loop lends the springs to it between calls, so they
  // come home from it before the simulation (and its workspace) reads the list again.
  ContactWorkspace ws;
  Grains& g = sim->grains();
  PairList& pl = sim->neighbors().pairs();
  const ContactParams c = sim->physics().contact;
  ContactStats st;
  for (auto _ : state) {
    g.zero_forces();
    // Springs advanced, as in a step.
    if constexpr (Reference)
      st = add_pair_forces_reference<Normal, Tangential>(g, pl, c, sim->physics().dt, true);
    else
      st = add_pair_forces<Normal, Tangential>(g, pl, c, sim->physics().dt, true, ws);
    benchmark::DoNotOptimize(st);
  }
  detail::return_springs(pl, ws);
  report(state, *sim);
  // This loop's own counts, not the simulation's (whose step did not run here).
  state.counters["contacts"] = static_cast<double>(st.contacts);
  state.counters["near"] = static_cast<double>(ws.near.pairs.size());
}
void BM_SelectContacts(benchmark::State& state) {
  auto sim = bench::flowing_state(VIBROCHUTE_SOURCE_DIR, kFixed);
  ContactWorkspace ws;
  for (auto _ : state) benchmark::DoNotOptimize(detail::select_contacts(sim->grains(), sim->neighbors().pairs(), ws));
  report(state, *sim);
  state.counters["near_builds"] = static_cast<double>(ws.near.builds);
  state.counters["near"] = static_cast<double>(ws.near.pairs.size());
}
void BM_ForcesProduction(benchmark::State& s) { forces<HookeNormal, HistoryTangential, false>(s, kFixed); }
void BM_ForcesReference(benchmark::State& s) { forces<HookeNormal, HistoryTangential, true>(s, kFixed); }
void BM_ForcesFrictionlessComposed(benchmark::State& s) { forces<HookeNormal, NoTangential, false>(s, kFrictionless); }
void BM_ForcesFrictionlessGeneric(benchmark::State& s) {
  forces<HookeNormal, HistoryTangential, false>(s, kFrictionless);
}

}  // namespace

// A fixed number of steps, so that with and without the ledger the same trajectory is timed (the
// ledger changes no force: tests/unit/pair_forces_test.cpp, tests/physics/ledger_test.cpp).
BENCHMARK(BM_NeighborRebuildFixed)->MinTime(1.0);
BENCHMARK(BM_NeighborRebuildVibrated)->MinTime(1.0);
BENCHMARK(BM_StepFixed)->Iterations(60000);
BENCHMARK(BM_StepFixedLedger)->Iterations(60000);
BENCHMARK(BM_StepFixedFramesOff)->Iterations(60000);
BENCHMARK(BM_StepFixedFrames)->Iterations(60000);
BENCHMARK(BM_StepVibrated)->Iterations(60000);
BENCHMARK(BM_StepVibratedLedger)->Iterations(60000);
BENCHMARK(BM_StepFrictionless)->MinTime(2.0);
BENCHMARK(BM_StepFixedComposed)->Iterations(60000);
BENCHMARK(BM_StepFixedThroughMovingKernel)->Iterations(60000);
BENCHMARK(BM_StepFixedThreads)->Arg(1)->Arg(2)->Iterations(40000)->UseRealTime();
BENCHMARK(BM_StepVibratedThreads)->Arg(1)->Arg(2)->Iterations(40000)->UseRealTime();
BENCHMARK(BM_SelectContacts)->MinTime(1.0);
BENCHMARK(BM_ForcesProduction)->MinTime(1.0);
BENCHMARK(BM_ForcesReference)->MinTime(1.0);
BENCHMARK(BM_ForcesFrictionlessComposed)->MinTime(1.0);
BENCHMARK(BM_ForcesFrictionlessGeneric)->MinTime(1.0);
BENCHMARK_MAIN();
