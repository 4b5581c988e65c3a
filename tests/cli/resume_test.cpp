// A killed run resumes from its checkpoint and ends with the same run file, bit for bit, as a run
// that was never interrupted; a stop signal checkpoints and exits 75; finished results survive.
#include <gtest/gtest.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <thread>

#include "core/hdf5_file.hpp"

extern char** environ;
namespace fs = std::filesystem;
using vibrochute::H5File;

namespace {

// One folder per process: ctest runs each test in its own process, in parallel.
const std::string kTmp = (fs::temp_directory_path() / ("vibrochute_resume_" + std::to_string(getpid()))).string();

std::vector<std::string> run_args(const std::string& out, double every) {
  return {VIBROCHUTE_BINARY,
          "run",
          VIBROCHUTE_SOURCE_DIR "/campaigns/scenes/paper.toml",
          "--out",
          out,
          "--checkpoint-every",
          std::to_string(every),
          "--set",
          "base.file=" + kTmp + "/base.h5",
          "--set",
          "grains.count=300",
          "--set",
          "run.duration=14",
          "--set",
          "steady.mode=fixed",
          "--set",
          "steady.start_time=2",
          "--set",
          "sampling.snapshots=400",
          "--set",
          "sampling.interval_steps=500",
          "--set",
          "run.progress=off"};
}

pid_t spawn(const std::vector<std::string>& args) {
  std::vector<char*> argv;
  for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  pid_t pid = 0;
  EXPECT_EQ(posix_spawn(&pid, argv[0], nullptr, nullptr, argv.data(), environ), 0);
  return pid;
}

int wait_exit(pid_t pid) {
  int status = 0;
  waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

bool wait_for(const std::string& path, double seconds) {
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  while (std::chrono::steady_clock::now() < end) {
    if (fs::exists(path)) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return false;
}

// Waits until process `pid` catches SIGTERM (its handler installed: /proc/PID/status, SigCgt), so
// the signal is sent during the run on any machine, however fast.
bool wait_for_term_handler(pid_t pid, double seconds) {
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  while (std::chrono::steady_clock::now() < end) {
    std::ifstream status("/proc/" + std::to_string(pid) + "/status");
    for (std::string line; std::getline(status, line);)
      if (line.rfind("SigCgt:", 0) == 0 && (std::stoull(line.substr(7), nullptr, 16) >> (SIGTERM - 1)) & 1u)
        return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  return false;
}

void expect_same_run(const std::string& a, const std::string& b) {
  const auto fa = H5File::open(a), fb = H5File::open(b);
  for (const char* d :
       {"/final/position", "/final/velocity", "/final/angular_velocity", "/timeseries/t", "/timeseries/mean_vx",
        "/timeseries/kinetic_energy", "/timeseries/work_gravity", "/timeseries/dissipated_friction",
        "/timeseries/ledger_residual", "/samples/bins/sum_vx", "/samples/bins/volume", "/samples/t"})
    EXPECT_TRUE(fa.read_doubles(d) == fb.read_doubles(d)) << d << " differs";
  EXPECT_TRUE(fa.read_ints("/timeseries/neighbor_builds") == fb.read_ints("/timeseries/neighbor_builds"));
}

class Resume : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    fs::create_directories(kTmp);
    if (!fs::exists(kTmp + "/base.h5")) {
      const auto pid = spawn({VIBROCHUTE_BINARY, "base", VIBROCHUTE_SOURCE_DIR "/campaigns/scenes/paper.toml", "--set",
                              "base.bed_count=250", "--out", kTmp + "/base.h5"});
      ASSERT_EQ(wait_exit(pid), 0);
    }
    fs::remove(kTmp + "/straight.h5");
    ASSERT_EQ(wait_exit(spawn(run_args(kTmp + "/straight.h5", 0))), 0);
  }
  static void TearDownTestSuite() { fs::remove_all(kTmp); }
};

}  // namespace

TEST_F(Resume, KilledRunResumesBitForBit) {
  const std::string out = kTmp + "/killed.h5";
  fs::remove(out);
  fs::remove(out + ".checkpoint");
  const pid_t pid = spawn(run_args(out, 0.3));
  ASSERT_TRUE(wait_for(out + ".checkpoint", 60)) << "no checkpoint appeared";
  kill(pid, SIGKILL);  // a crash: nothing gets to clean up
  wait_exit(pid);
  ASSERT_FALSE(fs::exists(out)) << "the run finished before it could be killed: make it longer";
  EXPECT_EQ(wait_exit(spawn(run_args(out, 0.3))), 0);
  EXPECT_FALSE(fs::exists(out + ".checkpoint")) << "a finished run removes its checkpoint";
  expect_same_run(kTmp + "/straight.h5", out);
}

TEST_F(Resume, OneCaseOnTwoThreadsWritesTheSameRunFile) {
  const std::string out = kTmp + "/two_threads.h5";
  fs::remove(out);
  auto args = run_args(out, 0);
  args.insert(args.end(), {"--threads", "2"});
  ASSERT_EQ(wait_exit(spawn(args)), 0);
  expect_same_run(kTmp + "/straight.h5", out);
}

TEST_F(Resume, StopSignalCheckpointsAndExits75) {
  const std::string out = kTmp + "/stopped.h5";
  fs::remove(out);
  fs::remove(out + ".checkpoint");
  const pid_t pid = spawn(run_args(out, 1000));  // no scheduled checkpoint before the signal
  ASSERT_TRUE(wait_for_term_handler(pid, 60)) << "the run never installed its stop-signal handler";
  kill(pid, SIGTERM);
  EXPECT_EQ(wait_exit(pid), 75);
  EXPECT_TRUE(fs::exists(out + ".checkpoint"));
  EXPECT_FALSE(fs::exists(out));
  EXPECT_EQ(wait_exit(spawn(run_args(out, 1000))), 0);
  expect_same_run(kTmp + "/straight.h5", out);
}

TEST_F(Resume, ACheckpointOfAnotherSceneIsNotUsed) {
  const std::string out = kTmp + "/other.h5";
  fs::remove(out);
  fs::copy_file(kTmp + "/straight.h5", out + ".checkpoint", fs::copy_options::overwrite_existing);  // not a checkpoint
  EXPECT_EQ(wait_exit(spawn(run_args(out, 0))), 0) << "an unreadable checkpoint must not stop the run";
  expect_same_run(kTmp + "/straight.h5", out);
}

// A checkpoint of this scene that fails half-read (the grains restored, the time series missing) is
// refused, not started over from a simulation that is no longer the start, and is left in place.
TEST_F(Resume, ADamagedCheckpointOfTheSceneIsRefusedAndKept) {
  const std::string out = kTmp + "/damaged.h5";
  fs::remove(out);
  fs::remove(out + ".checkpoint");
  const pid_t pid = spawn(run_args(out, 1000));
  ASSERT_TRUE(wait_for_term_handler(pid, 60)) << "the run never installed its stop-signal handler";
  kill(pid, SIGTERM);
  ASSERT_EQ(wait_exit(pid), 75);
  H5File::open_rw(out + ".checkpoint").remove("/timeseries/t");  // read after /state
  EXPECT_NE(wait_exit(spawn(run_args(out, 1000))), 0) << "a half-read checkpoint must stop the run";
  EXPECT_FALSE(fs::exists(out));
  EXPECT_TRUE(fs::exists(out + ".checkpoint")) << "the damaged checkpoint is the user's to look at or remove";
}

// A warm-started run (`--from`, io/warm_start.hpp) killed midway resumes from its own checkpoint and
// ends with the same run file as the same warm start uninterrupted.
TEST_F(Resume, WarmStartedRunResumesBitForBit) {
  const auto warm_args = [](const std::string& out, double every) {
    auto args = run_args(out, every);
    // 4000 snapshots (133 cycles) run to run.duration: long enough to be killed on a fast machine.
    args.insert(args.end(), {"--from", kTmp + "/straight.h5", "--set", "vibration.amplitude=0.1", "--set",
                             "vibration.frequency=3", "--set", "sampling.snapshots=4000"});
    return args;
  };
  const std::string straight = kTmp + "/warm_straight.h5", out = kTmp + "/warm_killed.h5";
  fs::remove(straight);
  ASSERT_EQ(wait_exit(spawn(warm_args(straight, 0))), 0);
  fs::remove(out);
  fs::remove(out + ".checkpoint");
  const pid_t pid = spawn(warm_args(out, 0.1));
  ASSERT_TRUE(wait_for(out + ".checkpoint", 60)) << "no checkpoint appeared";
  kill(pid, SIGKILL);
  wait_exit(pid);
  ASSERT_FALSE(fs::exists(out)) << "the run finished before it could be killed: make it longer";
  EXPECT_EQ(wait_exit(spawn(warm_args(out, 0.1))), 0);
  expect_same_run(straight, out);
  EXPECT_EQ(H5File::open(out).read_string_attr("/", "from_digest"),
            H5File::open(kTmp + "/straight.h5").read_string_attr("/final", "digest"));
}

// A coarse-dt approach run (scene [approach]) killed after its switch to run.dt resumes at run.dt,
// with the same clock, and ends with the same run file as the same run uninterrupted.
TEST_F(Resume, CoarseApproachRunResumesAfterItsSwitchBitForBit) {
  const auto coarse_args = [](const std::string& out, double every) {
    auto args = run_args(out, every);
    args.insert(args.end(),
                {"--set", "approach.dt=2e-4", "--set", "approach.settle=1", "--set", "steady.start_time=0.5", "--set",
                 "vibration.amplitude=0.1", "--set", "vibration.frequency=3", "--set", "sampling.snapshots=4000"});
    return args;
  };
  const std::string straight = kTmp + "/coarse_straight.h5", out = kTmp + "/coarse_killed.h5";
  fs::remove(straight);
  ASSERT_EQ(wait_exit(spawn(coarse_args(straight, 0))), 0);
  fs::remove(out);
  fs::remove(out + ".checkpoint");
  const pid_t pid = spawn(coarse_args(out, 0.1));
  ASSERT_TRUE(wait_for(out + ".checkpoint", 60)) << "no checkpoint appeared";
  kill(pid, SIGKILL);
  wait_exit(pid);
  ASSERT_FALSE(fs::exists(out)) << "the run finished before it could be killed: make it longer";
  // The coarse part (0.5 time units) is over long before the first checkpoint: it resumes at run.dt.
  EXPECT_TRUE(H5File::open(out + ".checkpoint").has_attr("/state", "switch_step")) << "checkpoint before the switch";
  EXPECT_EQ(wait_exit(spawn(coarse_args(out, 0.1))), 0);
  expect_same_run(straight, out);
  EXPECT_EQ(H5File::open(out).read_double_attr("/steady", "switch_time"), 0.5);
}

// run.reorder = "cells" renumbers the slots at every rebuild: a killed run still resumes bit for
// bit (the checkpoint keeps the slot order), and the run file lists the grains by id.
TEST_F(Resume, ARenumberingRunResumesBitForBitAndListsGrainsById) {
  auto with_reorder = [](std::vector<std::string> args) {
    args.insert(args.end(), {"--set", "run.reorder=cells"});
    return args;
  };
  const std::string straight = kTmp + "/cells_straight.h5", out = kTmp + "/cells_killed.h5";
  fs::remove(straight);
  ASSERT_EQ(wait_exit(spawn(with_reorder(run_args(straight, 0)))), 0);
  fs::remove(out);
  fs::remove(out + ".checkpoint");
  const pid_t pid = spawn(with_reorder(run_args(out, 0.3)));
  ASSERT_TRUE(wait_for(out + ".checkpoint", 60)) << "no checkpoint appeared";
  kill(pid, SIGKILL);
  wait_exit(pid);
  ASSERT_FALSE(fs::exists(out)) << "the run finished before it could be killed: make it longer";
  EXPECT_EQ(wait_exit(spawn(with_reorder(run_args(out, 0.3)))), 0);
  expect_same_run(straight, out);
  const auto ids = H5File::open(out).read_ints("/final/id");
  ASSERT_EQ(ids.size(), 300u);
  for (std::size_t k = 0; k < ids.size(); ++k) ASSERT_EQ(ids[k], static_cast<std::int64_t>(k));
  // Another summation order than creation order: the same flow, not the same bits.
  EXPECT_FALSE(H5File::open(straight).read_doubles("/final/position") ==
               H5File::open(kTmp + "/straight.h5").read_doubles("/final/position"));
}

// Under run.reorder = "cells" the raw snapshots and the frames list grains by id: early in the
// landing they match a creation-order run's grain for grain, to round-off (slot order would not).
TEST_F(Resume, ARenumberingRunsSnapshotsAndFramesListGrainsById) {
  auto args = [](const std::string& out, const std::string& reorder) {
    return std::vector<std::string>{VIBROCHUTE_BINARY,
                                    "run",
                                    VIBROCHUTE_SOURCE_DIR "/campaigns/scenes/paper.toml",
                                    "--out",
                                    out,
                                    "--checkpoint-every",
                                    "0",
                                    "--set",
                                    "base.file=" + kTmp + "/base.h5",
                                    "--set",
                                    "grains.count=300",
                                    "--set",
                                    "run.duration=2",
                                    "--set",
                                    "steady.mode=off",
                                    "--set",
                                    "run.snapshot_interval=1",
                                    "--set",
                                    "frames.interval=1",
                                    "--set",
                                    "run.progress=off",
                                    "--set",
                                    "run.reorder=" + reorder};
  };
  const std::string off = kTmp + "/ids_off.h5", cells = kTmp + "/ids_cells.h5";
  fs::remove(off), fs::remove(cells);
  ASSERT_EQ(wait_exit(spawn(args(off, "off"))), 0);
  ASSERT_EQ(wait_exit(spawn(args(cells, "cells"))), 0);
  const auto fo = H5File::open(off), fc = H5File::open(cells);
  for (const char* d : {"/snapshots/position", "/frames/flowing/position"}) {
    const auto a = fo.read_doubles(d), b = fc.read_doubles(d);
    ASSERT_EQ(a.size(), b.size()) << d;
    ASSERT_GT(a.size(), 900u) << d;
    double worst = 0;
    for (std::size_t k = 0; k < a.size(); ++k) worst = std::max(worst, std::abs(a[k] - b[k]));
    EXPECT_LT(worst, 1e-9) << d << ": grains listed in another order";
  }
  const auto ids = fc.read_ints("/frames/flowing/id");
  for (std::size_t k = 0; k < ids.size(); ++k) ASSERT_EQ(ids[k], static_cast<std::int64_t>(k));
}
