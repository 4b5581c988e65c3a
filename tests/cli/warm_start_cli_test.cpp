// `vibrochute run --from RUN.h5`: a warm start from a run file on the same base, grain set, N and
// box runs; anything else is refused with exit 2, naming the file, the key and the reason, and
// writes nothing.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "core/hdf5_file.hpp"
#include "run_command.hpp"

namespace fs = std::filesystem;
using vibrochute::H5File;

namespace {

const std::string kTmp = (fs::temp_directory_path() / ("vibrochute_warm_cli_" + std::to_string(getpid()))).string();
const std::string kPaper = VIBROCHUTE_SOURCE_DIR "/campaigns/scenes/paper.toml";

using vibrochute::testing::Result;
using vibrochute::testing::run;

// A short run of 300 grains on the small base; `extra` overrides.
std::string run_args(const std::string& out, const std::string& extra) {
  return "run " + kPaper + " --set base.file=" + kTmp + "/base.h5 --set grains.count=300 --set run.duration=0.3" +
         " --set steady.mode=off --set run.progress=off --checkpoint-every 0 --out " + out + " " + extra;
}

class WarmStartCli : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    fs::create_directories(kTmp);
    for (const char* seed : {"1", "2"}) {
      const std::string base = kTmp + (seed[0] == '1' ? "/base.h5" : "/other_base.h5");
      ASSERT_EQ(run("base " + kPaper + " --set base.bed_count=250 --set base.seed=" + seed +
                    " --set run.progress=off --out " + base)
                    .code,
                0);
    }
    const auto r = run(run_args(kTmp + "/pred.h5", ""));
    ASSERT_EQ(r.code, 0) << r.output;
  }
  static void TearDownTestSuite() { fs::remove_all(kTmp); }

  static void expect_refused(const std::string& extra, std::initializer_list<const char*> words) {
    const std::string out = kTmp + "/refused.h5";
    const auto r = run(run_args(out, extra));
    EXPECT_EQ(r.code, 2) << r.output;
    for (const char* w : words)
      EXPECT_NE(r.output.find(w), std::string::npos) << "missing '" << w << "' in: " << r.output;
    EXPECT_FALSE(fs::exists(out)) << "a refused run wrote its file";
  }
};

}  // namespace

TEST_F(WarmStartCli, RunsFromAFinishedRunAndNamesIt) {
  const std::string out = kTmp + "/warm.h5";
  const auto r =
      run(run_args(out, "--from " + kTmp + "/pred.h5 --set vibration.amplitude=0.1 --set vibration.frequency=3"));
  ASSERT_EQ(r.code, 0) << r.output;
  const auto f = H5File::open(out), p = H5File::open(kTmp + "/pred.h5");
  EXPECT_EQ(f.read_string_attr("/", "from"), kTmp + "/pred.h5");
  EXPECT_EQ(f.read_string_attr("/", "from_identity"), p.read_string_attr("/", "identity"));
  EXPECT_NE(f.read_string_attr("/", "identity"), p.read_string_attr("/", "identity"));
  EXPECT_NE(f.read_string_attr("/", "scene").find("from = \"" + kTmp + "/pred.h5\""), std::string::npos);
  EXPECT_EQ(f.read_doubles("/timeseries/mean_vx").front(), p.read_doubles("/timeseries/mean_vx").back());
  // The same through the scene key.
  const auto k = run(run_args(kTmp + "/warm_key.h5", "--set run.from=" + kTmp + "/pred.h5"));
  ASSERT_EQ(k.code, 0) << k.output;
  EXPECT_EQ(H5File::open(kTmp + "/warm_key.h5").read_string_attr("/", "from_start"), "exact");
}

TEST_F(WarmStartCli, AnotherNIsRefused) {
  expect_refused("--from " + kTmp + "/pred.h5 --set grains.count=200",
                 {"pred.h5", "run.from", "another N", "300", "200"});
}

TEST_F(WarmStartCli, AnotherBoxIsRefused) {
  expect_refused("--from " + kTmp + "/pred.h5 --set box.length=12", {"pred.h5", "run.from", "another box"});
}

TEST_F(WarmStartCli, AnotherGrainSetIsRefused) {
  expect_refused("--from " + kTmp + "/pred.h5 --set seed=2", {"pred.h5", "run.from", "another grain set", "radius"});
  expect_refused("--from " + kTmp + "/pred.h5 --set grains.polydispersity=0.05", {"pred.h5", "another grain set"});
}

TEST_F(WarmStartCli, AnotherBaseIsRefused) {
  expect_refused("--from " + kTmp + "/pred.h5 --set base.file=" + kTmp + "/other_base.h5",
                 {"pred.h5", "run.from", "another base"});
}

TEST_F(WarmStartCli, MissingOrForeignFilesAreRefused) {
  expect_refused("--from " + kTmp + "/nothing.h5", {"nothing.h5", "run.from", "no such run file"});
  expect_refused("--from " + kTmp + "/base.h5", {"base.h5", "run.from", "not a finished run file"});
  const std::string text = kTmp + "/text.h5";
  { std::ofstream(text) << "not hdf5\n"; }
  expect_refused("--from " + text, {"text.h5", "run.from", "unreadable"});
  // A run file from before warm starts: no springs to continue from.
  const std::string old = kTmp + "/old.h5";
  fs::copy_file(kTmp + "/pred.h5", old, fs::copy_options::overwrite_existing);
  H5File::open_rw(old).remove("/final/contacts");
  expect_refused("--from " + old, {"old.h5", "run.from", "before warm starts"});
}
