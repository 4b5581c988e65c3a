// The steady-state detector on real runs of the fixed base at theta = 20, 26 and 32 degrees: below,
// inside and above the flow range (paper Sec. III: the flow stops below 23 deg and accelerates above
// 29 deg). Fast test fidelity, so each run takes seconds on two cores: a 5 x 5 d^2 box with N = 250
// (the paper's 10 d static layer on a quarter of its area) and dt = 8e-5 (just under t_c / 50).
// A quarter of the grains makes v̄_x four times noisier in variance (its 50-unit means wander by
// 6 % at 26 deg, measured), so the drift tolerance here is 5 % instead of the paper scene's 1 %.
// The detector on real runs of the paper's scene is tested on their recorded series
// (tests/unit/steady_state_real_test.cpp).
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>

#include "app/run.hpp"
#include "core/hdf5_file.hpp"
#include "scene/scene.hpp"

using namespace vibrochute;

namespace {

struct Outcome {
  std::string verdict;
  double verdict_time = 0, mean_vx = 0;
  double sampled_vx = 0;  // mean v_x over the snapshots (/samples/mean_vx): what the profiles average
  std::size_t snapshots = 0;
};

Outcome run_at(double theta, const std::string& on_unsteady = "stop", double duration = 400,
               const std::vector<std::string>& extra = {}) {
  const std::string out =
      (std::filesystem::temp_directory_path() / ("vibrochute_steady_" + std::to_string(int(theta)) + ".h5")).string();
  std::vector<std::string> sets{"box.length=5",
                                "box.width=5",
                                "grains.count=250",
                                "base.bed_count=150",
                                "run.dt=8e-5",
                                "run.duration=" + std::to_string(duration),
                                "sampling.snapshots=100",
                                "sampling.interval_steps=100",
                                "steady.on_unsteady=" + on_unsteady,
                                "run.progress=off",
                                "steady.drift_tolerance=0.05",
                                "gravity.angle=" + std::to_string(theta)};
  sets.insert(sets.end(), extra.begin(), extra.end());
  const Scene s = load_scene(VIBROCHUTE_SOURCE_DIR "/campaigns/scenes/paper.toml", sets);
  const RunSummary sum = run_scene(s, RunOptions{out, "test"});
  auto f = H5File::open(out);
  Outcome o;
  o.verdict = f.read_string_attr("/steady", "verdict");
  o.verdict_time = f.read_double_attr("/steady", "verdict_time");
  o.mean_vx = f.has_attr("/steady", "mean_vx") ? f.read_double_attr("/steady", "mean_vx") : 0.0;
  o.snapshots = static_cast<std::size_t>(f.read_int_attr("/samples", "snapshots"));
  if (o.snapshots > 0) {
    const auto v = f.read_doubles("/samples/mean_vx");
    for (double x : v) o.sampled_vx += x / static_cast<double>(v.size());
  }
  EXPECT_EQ(sum.steady, o.verdict);
  EXPECT_EQ(sum.snapshots, o.snapshots);
  testing::Test::RecordProperty("verdict", o.verdict);
  testing::Test::RecordProperty("verdict_time", std::to_string(o.verdict_time));
  std::filesystem::remove(out);
  return o;
}

}  // namespace

TEST(SteadyStateRuns, TwentyDegreesStops) {
  const Outcome o = run_at(20);
  EXPECT_EQ(o.verdict, "stopping");
  EXPECT_LT(o.verdict_time, 150.0);
  EXPECT_EQ(o.snapshots, 0u) << "on_unsteady = stop: no sampling";
}

// The steady flow's mean v_x against realisations of this very scene: seeds 1-8 (this run is seed 1)
// gave, at the steady verdict of the detector before its revision of 2026-12-18, 1.45 1.09 1.43 1.34
// 1.23 1.25 1.21 1.57 (mean 1.32, sd 0.16) and over the snapshots 1.42 1.12 1.37 1.46 1.47 1.26 1.26
// 1.38 (mean 1.34, sd 0.12): 250 grains in a 5 x 5 d^2 box fluctuate slowly, by 12 % between
// realisations and up to 0.24 between the verdict's window and the snapshots of one run. Both must lie
// within 4 sd of those means (this run, with the revised detector: 1.44 and 1.51).
TEST(SteadyStateRuns, TwentySixDegreesIsSteadyAndSampled) {
  // The 5 x 5 cell wanders by 6 % over 50-unit means: its record first resolves the tolerance at t ~ 405.
  const Outcome o = run_at(26, "stop", 600);
  EXPECT_EQ(o.verdict, "steady");
  EXPECT_LT(o.verdict_time, 590.0);
  std::printf("mean v_x at the verdict %.4f, over the snapshots %.4f\n", o.mean_vx, o.sampled_vx);
  EXPECT_NEAR(o.mean_vx, 1.32, 4 * 0.16) << "the detector's mean v_x is not the 26 deg flow's";
  EXPECT_NEAR(o.sampled_vx, 1.34, 4 * 0.12) << "the snapshots' mean v_x is not the 26 deg flow's";
  EXPECT_EQ(o.snapshots, 100u);
}

TEST(SteadyStateRuns, ThirtyTwoDegreesAccelerates) {
  const Outcome o = run_at(32);
  EXPECT_EQ(o.verdict, "accelerating");
  EXPECT_LT(o.verdict_time, 300.0);
}

TEST(SteadyStateRuns, WaitKeepsWaitingThroughAnAcceleratingFlowUntilTheBound) {
  // The paper tier's setting: an accelerating verdict may be a slow relaxation, so it is not taken;
  // above the flow range no steady state comes, and sampling starts at the bound (150 - 0.8).
  const Outcome o = run_at(32, "wait", 150);
  EXPECT_EQ(o.verdict, "bound");
  EXPECT_NEAR(o.verdict_time, 149.2, 0.1);
  EXPECT_EQ(o.snapshots, 100u);
}

TEST(SteadyStateRuns, CoarseApproachGoesOnThroughAnAcceleratingCallUntilTheBound) {
  // approach.accelerating = wait (the default): the accelerating call at the coarse dt (t = 285,
  // measured) does not end the approach; with no steady state above the flow range it runs to the
  // bound, 450 - 0.8 (sampling) - 50 (approach.settle), then switches. final: the call ends it.
  const std::vector<std::string> coarse{"approach.dt=2e-4", "approach.settle=50"};
  const Outcome waited = run_at(32, "sample", 450, coarse);
  EXPECT_EQ(waited.verdict, "bound");
  EXPECT_NEAR(waited.verdict_time, 399.2, 0.1);
  EXPECT_EQ(waited.snapshots, 100u);
  auto final_call = coarse;
  final_call.push_back("approach.accelerating=final");
  const Outcome taken = run_at(32, "sample", 450, final_call);
  EXPECT_EQ(taken.verdict, "accelerating");
  EXPECT_LT(taken.verdict_time, 399.0);
  EXPECT_EQ(taken.snapshots, 100u);
}

TEST(SteadyStateRuns, BoundIsReportedAndTheSnapshotsStillFit) {
  // run.duration = 3 leaves no time to reach steady state: sampling starts at the bound, t = 3 minus
  // the sampling time (40 x 50 steps x 8e-5 = 0.16), flagged "bound", and all snapshots fit.
  const std::string out = (std::filesystem::temp_directory_path() / "vibrochute_steady_bound.h5").string();
  const Scene s =
      load_scene(VIBROCHUTE_SOURCE_DIR "/campaigns/scenes/paper.toml",
                 {"box.length=5", "box.width=5", "grains.count=250", "base.bed_count=150", "run.dt=8e-5",
                  "run.duration=3", "sampling.snapshots=40", "sampling.interval_steps=50", "run.progress=off"});
  const RunSummary sum = run_scene(s, RunOptions{out, "test"});
  EXPECT_EQ(sum.steady, "bound");
  EXPECT_EQ(sum.snapshots, 40u);
  auto f = H5File::open(out);
  EXPECT_NEAR(f.read_double_attr("/steady", "bound_time"), 3.0 - 0.16, 1e-9);
  EXPECT_NEAR(f.read_double_attr("/steady", "verdict_time"), 2.84, 1e-3);
  EXPECT_EQ(f.read_int_attr("/samples", "complete"), 1);
  const auto t = f.read_doubles("/samples/t");
  EXPECT_LE(t.back(), 3.0 + 1e-9);
  EXPECT_EQ(f.read_string_attr("/steady", "verdict"), "bound");
  std::filesystem::remove(out);
}
