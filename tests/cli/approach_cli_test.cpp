// The coarse-dt approach as a user runs it (scene [approach]): the transient at approach.dt, every
// snapshot at run.dt after the stated settling, the switch recorded in the run file; impossible
// settings refused with exit 2 naming the key.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <string>

#include "core/hdf5_file.hpp"
#include "run_command.hpp"

namespace fs = std::filesystem;
using vibrochute::H5File;
using vibrochute::testing::run;

namespace {
const std::string kScene = VIBROCHUTE_SOURCE_DIR "/campaigns/scenes/paper.toml";
const std::string kSmall = " --set grains.count=300 --set base.bed_count=250 --set run.progress=off";
}  // namespace

TEST(ApproachCli, SamplesOnlyAtRunDtAfterTheSettlingAndRecordsTheSwitch) {
  const std::string out =
      (fs::temp_directory_path() / ("vibrochute_approach_" + std::to_string(getpid()) + ".h5")).string();
  fs::remove(out);
  const auto r = run("run " + kScene + kSmall +
                     " --set vibration.amplitude=0.3 --set vibration.frequency=3 --set run.duration=12"
                     " --set steady.mode=fixed --set steady.start_time=4 --set sampling.snapshots=200"
                     " --set approach.dt=2e-4 --set approach.settle=2.5 --out " +
                     out);
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("approach: dt = 0.0002 until the verdict, run.dt = 5e-05 from t = 4"), std::string::npos)
      << r.output;
  const auto f = H5File::open(out);
  EXPECT_EQ(f.read_double_attr("/steady", "approach_dt"), 2e-4);
  EXPECT_EQ(f.read_double_attr("/steady", "switch_time"), 4.0);
  const std::int64_t switch_step = f.read_int_attr("/steady", "switch_step");
  EXPECT_EQ(switch_step, 20000);  // 4 / 2e-4
  const auto steps = f.read_ints("/samples/step");
  const auto t = f.read_doubles("/samples/t");
  const auto phase = f.read_doubles("/samples/phase");
  ASSERT_EQ(steps.size(), 200u);
  // The first snapshot: phase 0 of the first cycle after 4 + 2.5, at run.dt steps from the switch.
  EXPECT_NEAR(t.front(), 6.6666666666666667, 5e-5);
  EXPECT_EQ(steps.front(), switch_step + std::llround((t.front() - 4.0) / 5e-5));
  for (std::size_t k = 0; k < t.size(); ++k) {
    const double off = std::remainder(phase[k] - static_cast<double>(k) / 40.0, 1.0);  // phases wrap at 1
    EXPECT_LT(std::abs(off), 3 * 5e-5) << "snapshot " << k << " at phase " << phase[k];
  }
  // The time series runs on through the switch without a gap or a repeat.
  const auto ts = f.read_doubles("/timeseries/t");
  for (std::size_t k = 1; k < ts.size(); ++k) ASSERT_NEAR(ts[k] - ts[k - 1], 0.1, 1e-9) << "at t = " << ts[k];
  EXPECT_NEAR(ts.back(), t.back(), 0.1);
  fs::remove(out);
}

TEST(ApproachCli, RefusesAnUnstableOrPointlessApproach) {
  const std::string base = "run " + kScene + kSmall + " --set run.duration=1 --out /dev/null";
  auto r = run(base + " --set approach.dt=1e-3");
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("approach.dt"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("stability bound"), std::string::npos) << r.output;
  r = run(base + " --set approach.dt=5e-5");
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("must exceed run.dt"), std::string::npos) << r.output;
  r = run(base + " --set approach.dt=2e-4 --set steady.mode=off");
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("steady.mode"), std::string::npos) << r.output;
  r = run(base + " --set approach.dt=2e-4 --set approach.settle=-1");
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("approach.settle"), std::string::npos) << r.output;
}
