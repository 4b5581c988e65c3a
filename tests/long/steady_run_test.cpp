// Opt-in (label long): the paper tier's sampler on a real run of the paper's scene at the paper's dt,
// 26 deg, A = 0.1 d, f = 3 f_g, from the loose start: the run ends once the detector confirms steady
// flow and its 4000 snapshots are taken, and the verdict comes before t = 600 (issue 15; its v̄_x is
// flat at 7.63-7.70 from t = 450). About 15 minutes on one core.
#include <gtest/gtest.h>

#include <filesystem>

#include "app/run.hpp"
#include "core/hdf5_file.hpp"
#include "scene/scene.hpp"

using namespace vibrochute;

TEST(LongSteady, Vibrated26A01F3IsSteadyBefore600AndStopsWhenSampled) {
  const std::string out = (std::filesystem::temp_directory_path() / "vibrochute_long_steady.h5").string();
  const Scene s = load_scene(VIBROCHUTE_SOURCE_DIR "/campaigns/scenes/paper.toml",
                             {"gravity.angle=26", "vibration.amplitude=0.1", "vibration.frequency=3",
                              "run.duration=3000", "steady.on_unsteady=sample", "run.progress=off"});
  const RunSummary sum = run_scene(s, RunOptions{out, "long"});
  auto f = H5File::open(out);
  const double verdict_time = f.read_double_attr("/steady", "verdict_time");
  std::printf("verdict %s at t = %g: %s\n", sum.steady.c_str(), verdict_time,
              f.read_string_attr("/steady", "reason").c_str());
  EXPECT_EQ(sum.steady, "steady");
  EXPECT_LT(verdict_time, 600.0);
  EXPECT_EQ(sum.snapshots, 4000u);
  // The run stops with its last snapshot: 100 cycles (+ up to one waiting for phase 0) after the verdict.
  EXPECT_LT(f.read_double_attr("/final", "time"), verdict_time + 101.0 / 3.0 + 0.01);
  std::filesystem::remove(out);
}
