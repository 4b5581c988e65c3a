// Frames through the binary (issue 22): a run killed after a checkpoint and resumed writes the same
// frames and XDMF sidecar as one never interrupted; export-frames refuses bad input with exit 2,
// naming the option or file and the reason, and writes nothing.
#include <gtest/gtest.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>

#include "core/hdf5_file.hpp"
#include "run_command.hpp"

extern char** environ;
namespace fs = std::filesystem;
using vibrochute::H5File;

namespace {

const std::string kTmp = (fs::temp_directory_path() / ("vibrochute_frames_cli_" + std::to_string(getpid()))).string();

std::vector<std::string> run_args(const std::string& out, double checkpoint_every, const std::string& frames = "0.02") {
  return {VIBROCHUTE_BINARY,
          "run",
          VIBROCHUTE_SOURCE_DIR "/campaigns/scenes/paper.toml",
          "--out",
          out,
          "--checkpoint-every",
          std::to_string(checkpoint_every),
          "--set",
          "base.file=" + kTmp + "/base.h5",
          "--set",
          "grains.count=300",
          "--set",
          "run.duration=12",
          "--set",
          "steady.mode=off",
          "--set",
          "vibration.amplitude=0.3",
          "--set",
          "vibration.frequency=3",
          "--set",
          "frames.interval=" + frames,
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

using vibrochute::testing::Result;
using vibrochute::testing::run;

std::string text_of(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

class FramesCli : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    fs::create_directories(kTmp);
    const auto pid = spawn({VIBROCHUTE_BINARY, "base", VIBROCHUTE_SOURCE_DIR "/campaigns/scenes/paper.toml", "--set",
                            "base.bed_count=250", "--set", "run.progress=off", "--out", kTmp + "/base.h5"});
    ASSERT_EQ(wait_exit(pid), 0);
    ASSERT_EQ(wait_exit(spawn(run_args(kTmp + "/straight.h5", 0))), 0);
    ASSERT_EQ(wait_exit(spawn(run_args(kTmp + "/plain.h5", 0, "0"))), 0);
  }
  static void TearDownTestSuite() { fs::remove_all(kTmp); }
};

void expect_refused(const Result& r, std::initializer_list<const char*> words) {
  EXPECT_EQ(r.code, 2) << r.output;
  for (const char* w : words)
    EXPECT_NE(r.output.find(w), std::string::npos) << "missing '" << w << "' in: " << r.output;
}

}  // namespace

TEST_F(FramesCli, KilledRunResumesToTheSameFrames) {
  const std::string out = kTmp + "/killed.h5";
  // A checkpoint every 0.05 s of a run of ~0.4 s (2026-12-24, 2.4e8 particle-steps/s): killed well before its end.
  const pid_t pid = spawn(run_args(out, 0.05));
  ASSERT_TRUE(wait_for(out + ".checkpoint", 60)) << "no checkpoint appeared";
  ASSERT_TRUE(fs::exists(out + ".frames")) << "the checkpoint committed the frames taken so far to a segment";
  kill(pid, SIGKILL);
  wait_exit(pid);
  ASSERT_FALSE(fs::exists(out)) << "the run finished before it could be killed: make it longer";
  EXPECT_EQ(wait_exit(spawn(run_args(out, 0.05))), 0);
  EXPECT_FALSE(fs::exists(out + ".frames")) << "a finished run removes its frame segments";
  const auto a = H5File::open(kTmp + "/straight.h5"), b = H5File::open(out);
  EXPECT_EQ(a.read_int_attr("/frames", "count"), 601);
  for (const char* d : {"/frames/t", "/frames/base_offset", "/frames/flowing/position", "/frames/flowing/velocity",
                        "/frames/flowing/angular_velocity", "/frames/base/position", "/frames/base/velocity",
                        "/frames/flowing/radius", "/final/position"})
    EXPECT_TRUE(a.read_doubles(d) == b.read_doubles(d)) << d << " differs after the resume";
  EXPECT_TRUE(a.read_ints("/frames/step") == b.read_ints("/frames/step"));
  // The sidecar names its own run file and is otherwise the same.
  std::string xa = text_of(kTmp + "/straight.xdmf"), xb = text_of(kTmp + "/killed.xdmf");
  ASSERT_FALSE(xa.empty());
  for (std::size_t p; (p = xa.find("straight.h5")) != std::string::npos;) xa.replace(p, 11, "killed.h5");
  EXPECT_EQ(xa, xb);
}

TEST_F(FramesCli, ExportRefusesBadInput) {
  const std::string straight = kTmp + "/straight.h5", plain = kTmp + "/plain.h5";
  expect_refused(run("export-frames " + plain + " --format lammps-dump"), {"plain.h5", "frames.interval", "no frames"});
  EXPECT_FALSE(fs::exists(kTmp + "/plain.lammpstrj"));
  expect_refused(run("export-frames " + straight + " --format pdb"), {"--format", "unknown format 'pdb'", "extxyz"});
  expect_refused(run("export-frames " + straight + " --format extxyz --every 0"), {"--every", "'0'"});
  expect_refused(run("export-frames " + straight + " --format extxyz --every two"), {"--every", "'two'"});
  expect_refused(run("export-frames " + kTmp + "/none.h5 --format extxyz"), {"none.h5", "no such run file"});
  std::ofstream(kTmp + "/not.h5") << "not HDF5\n";
  expect_refused(run("export-frames " + kTmp + "/not.h5 --format extxyz"), {"not.h5", "not a vibrochute run file"});
  expect_refused(run("export-frames " + straight + " --format xdmf --every 2"), {"--every", "XDMF"});
  EXPECT_FALSE(fs::exists(kTmp + "/straight.extxyz"));
}

TEST_F(FramesCli, FramesKeysAreValidated) {
  expect_refused(run("run " VIBROCHUTE_SOURCE_DIR "/campaigns/scenes/paper.toml --set frames.interval=1e-6"),
                 {"frames.interval", "at least run.dt"});
  expect_refused(run("run " VIBROCHUTE_SOURCE_DIR "/campaigns/scenes/paper.toml --set frames.interval=-1"),
                 {"frames.interval", ">= 0"});
  expect_refused(run("run " VIBROCHUTE_SOURCE_DIR "/campaigns/scenes/paper.toml --set frames.start=-2"),
                 {"frames.start", ">= 0"});
}

TEST_F(FramesCli, ExportWritesEveryKthFrame) {
  const std::string straight = kTmp + "/straight.h5";
  const auto r = run("export-frames " + straight + " --format extxyz --every 100 --out " + kTmp + "/every.extxyz");
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("7 frames"), std::string::npos) << r.output;  // frames 0, 100, ..., 600
  std::ifstream in(kTmp + "/every.extxyz");
  int headers = 0;
  for (std::string line; std::getline(in, line);) headers += line.rfind("Lattice=", 0) == 0;
  EXPECT_EQ(headers, 7);
}
