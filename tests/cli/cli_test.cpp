// The binary's behaviour on bad input: exit code and a message naming file, key and reason.
#include <gtest/gtest.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <thread>

#include "core/hdf5_file.hpp"
#include "io/base_file.hpp"
#include "run_command.hpp"
#include "scene/scene.hpp"

extern char** environ;

namespace {

using vibrochute::testing::Result;
using vibrochute::testing::run;

const std::string paper = VIBROCHUTE_SOURCE_DIR "/campaigns/scenes/paper.toml";

std::string write_scene(const std::string& name, const std::string& text) {
  const auto path = (std::filesystem::temp_directory_path() / name).string();
  std::ofstream(path) << text;
  return path;
}

void expect_refused(const Result& r, std::initializer_list<const char*> words) {
  EXPECT_EQ(r.code, 2) << r.output;
  for (const char* w : words)
    EXPECT_NE(r.output.find(w), std::string::npos) << "missing '" << w << "' in: " << r.output;
}

}  // namespace

TEST(Cli, HelpOnEverySubcommand) {
  for (const char* sub : {"", "run", "base", "check", "keys", "show"}) {
    const auto r = run(std::string(sub) + " --help");
    EXPECT_EQ(r.code, 0) << sub;
    EXPECT_NE(r.output.find("Usage"), std::string::npos) << sub;
  }
}

TEST(Cli, UnknownKeyInFile) {
  const auto f = write_scene("vc_unknown.toml", "[gravity]\nangel = 23.0\n");
  expect_refused(run("check " + f), {"vc_unknown.toml", "gravity.angel", "unknown key"});
}

TEST(Cli, WrongType) {
  expect_refused(run("check " + paper + " --set grains.count=lots"), {"--set", "grains.count", "expected an integer"});
}

TEST(Cli, NegativeTimeStep) {
  expect_refused(run("run " + paper + " --set run.dt=-5e-5"), {"paper.toml", "run.dt", "must be > 0"});
}

TEST(Cli, TimeStepAboveStabilityBound) {
  expect_refused(run("run " + paper + " --set run.dt=1e-3"), {"run.dt", "stability bound"});
}

TEST(Cli, GrainCountThatDoesNotFit) {
  expect_refused(run("run " + paper + " --set grains.count=0"), {"grains.count", "[1, 1e7]"});
  expect_refused(run("run " + paper + " --set grains.count=100000000"), {"grains.count"});
}

TEST(Cli, MissingBaseFile) {
  const auto out = (std::filesystem::temp_directory_path() / "vc_missing_base.h5").string();
  const auto r = run("run " + paper + " --set base.file=/nonexistent/base.h5 --out " + out);
  expect_refused(r, {"base.file", "/nonexistent/base.h5"});
  EXPECT_FALSE(std::filesystem::exists(out));
  EXPECT_FALSE(std::filesystem::exists(out + ".partial"));
}

TEST(Cli, MalformedScene) {
  const auto f = write_scene("vc_malformed.toml", "[run\n");
  expect_refused(run("check " + f), {"vc_malformed.toml", "malformed TOML", "line 1"});
}

// Usage errors, as a new user makes them: exit 2 (not CLI11's 105, 106, 109) and one line
// `error: WHAT: reason` naming the file or the option, then where the options are listed.
TEST(Cli, NonexistentSceneFile) {
  expect_refused(run("run /nonexistent.toml"), {"error: /nonexistent.toml: no such file"});
  expect_refused(run("check /nonexistent.toml"), {"error: /nonexistent.toml: no such file"});
}

TEST(Cli, FolderGivenForASceneFile) {
  const auto dir = std::filesystem::temp_directory_path().string();
  const auto r = run("show " + dir);
  expect_refused(r, {": is a folder, not a scene file"});
  EXPECT_NE(r.output.find("error: " + dir + ":"), std::string::npos) << r.output;
}

TEST(Cli, MistypedOption) {
  const auto out = (std::filesystem::temp_directory_path() / "vc_mistyped.h5").string();
  const auto r = run("run " + paper + " --outt " + out);
  expect_refused(r, {"error: --outt", "not an option", "vibrochute run --help"});
  EXPECT_FALSE(std::filesystem::exists(out));
}

TEST(Cli, MissingRequiredOption) {
  expect_refused(run("campaign plan " VIBROCHUTE_SOURCE_DIR "/campaigns/fig-4.toml"),
                 {"error: --makefile: required", "vibrochute campaign plan --help"});
  expect_refused(run("run"), {"error: scene: required"});
}

TEST(Cli, BadOptionValue) {
  expect_refused(run("run " + paper + " --threads 0"), {"error: --threads", "not in range"});
  expect_refused(run("run " + paper + " --out"), {"error: --out"});
}

TEST(Cli, UnknownSubcommand) {
  expect_refused(run("frobnicate"), {"error: frobnicate: no such subcommand"});
  expect_refused(run(""), {"error: a subcommand is required"});
  expect_refused(run("campaign frob"), {"error: frob: no such subcommand", "vibrochute campaign --help"});
}

TEST(Cli, MissingFilesOfOtherCommands) {
  expect_refused(run("reduce /nonexistent.h5 --to /tmp/vc_reduce_none"), {"error: /nonexistent.h5: no such file"});
  expect_refused(run("campaign plan /nonexistent.toml --makefile /tmp/vc_none.mk"),
                 {"error: /nonexistent.toml: no such file"});
  expect_refused(run("campaign run-case /nonexistent-case"), {"error: /nonexistent-case: no such folder"});
  expect_refused(run("export-lammps " + paper + " --from /nonexistent.h5 --dir /tmp/vc_export_none"),
                 {"error: /nonexistent.h5: no such file"});
  expect_refused(run("export-lammps " + paper + " --from " + paper + " --time 1 --dir /tmp/vc_export_none"),
                 {"error: --from", "--time"});
}

// An amplitude without a frequency (or the reverse) would run a fixed base: refused, naming both keys.
TEST(Cli, HalfSpecifiedVibration) {
  const auto out = (std::filesystem::temp_directory_path() / "vc_half.h5").string();
  std::filesystem::remove(out);
  // A short run, should the refusal fail.
  expect_refused(run("run " + paper + " --set vibration.amplitude=0.5 --set run.duration=0.01 --out " + out),
                 {"key 'vibration.amplitude'", "vibration.frequency", "A = 0.5"});
  expect_refused(run("check " + paper + " --set vibration.frequency=3"),
                 {"key 'vibration.frequency'", "vibration.amplitude", "f = 3"});
  EXPECT_FALSE(std::filesystem::exists(out));
  const auto both = run("check " + paper + " --set vibration.amplitude=0.5 --set vibration.frequency=3");
  EXPECT_EQ(both.code, 0) << both.output;
  EXPECT_NE(both.output.find("Gamma"), std::string::npos) << both.output;
}

TEST(Cli, TrippedGuardStopsWithExit3AndLeavesFinishedResultsIntact) {
  const auto dir = std::filesystem::temp_directory_path() / "vc_guard";
  std::filesystem::create_directories(dir);
  const std::string out = (dir / "run.h5").string();
  std::ofstream(out) << "a finished result";
  std::filesystem::remove(out + ".breach.h5");
  // The loose column falls faster than 0.5 sqrt(gd) within a time unit: the speed guard trips.
  const auto r = run("run " + paper +
                     " --set grains.count=200 --set base.bed_count=150 --set guard.max_speed=0.5 "
                     "--set run.duration=5 --checkpoint-every 0 --out " +
                     out);
  EXPECT_EQ(r.code, 3) << r.output;
  EXPECT_NE(r.output.find("guard 'speed' tripped at step"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("guard.max_speed = 0.5"), std::string::npos) << r.output;
  std::ifstream in(out);
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_EQ(text, "a finished result") << "the earlier result must survive a failed run";
  EXPECT_TRUE(std::filesystem::exists(out + ".breach.h5"));
  EXPECT_FALSE(std::filesystem::exists(out + ".partial"));
}

// Planted fault: an overlapping initial pair. A base file with five base grains planted inside the
// loose column, where the flowing grains are placed without regard to them: the run stops at step 0
// on the overlap guard, naming the pair, with exit code 3, and a finished result survives.
TEST(Cli, OverlappingInitialPairStopsAtStepZero) {
  const auto dir = std::filesystem::temp_directory_path() / "vc_overlap";
  std::filesystem::create_directories(dir);
  const std::string out = (dir / "run.h5").string(), base_path = (dir / "base.h5").string();
  std::ofstream(out) << "a finished result";
  std::filesystem::remove(out + ".breach.h5");
  vibrochute::BumpyBase base;
  for (int ix = 0; ix < 10; ++ix)
    for (int iy = 0; iy < 10; ++iy) {
      base.x.push_back(ix + 0.5), base.y.push_back(iy + 0.5), base.z.push_back(0.5), base.radius.push_back(0.5);
    }
  base.thickness = 1.0;
  base.keep = "whole";
  for (const auto& [x, y, z] :
       {std::array{2.5, 2.5, 6.0}, {7.5, 2.5, 9.0}, {2.5, 7.5, 12.0}, {7.5, 7.5, 15.0}, {5.0, 5.0, 18.0}})
    base.x.push_back(x), base.y.push_back(y), base.z.push_back(z), base.radius.push_back(0.5);
  vibrochute::write_base_file(base_path, base, vibrochute::load_scene(paper), vibrochute::Provenance{"test", "base"});
  const auto r =
      run("run " + paper + " --set base.file=" + base_path + " --set run.duration=1 --checkpoint-every 0 --out " + out);
  EXPECT_EQ(r.code, 3) << r.output;
  EXPECT_NE(r.output.find("guard 'overlap' tripped at step 0 (t = 0)"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("> guard.max_overlap = 0.25 (the starting state overlaps"), std::string::npos) << r.output;
  std::ifstream in(out);
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_EQ(text, "a finished result");
  EXPECT_TRUE(std::filesystem::exists(out + ".breach.h5"));
  EXPECT_FALSE(std::filesystem::exists(out + ".partial"));
}

// Planted fault: energy from nowhere. A run is killed after its first checkpoint; every flowing
// grain of the checkpoint is kicked by 5 sqrt(g d) along x (12.5 m_d g d each, which no force
// brought); the resumed run stops at the checkpoint's step on the energy guard with exit code 3,
// names the books and the bound, and writes the breach file.
TEST(Cli, PlantedEnergyFaultStopsOnTheEnergyGuard) {
  namespace fs = std::filesystem;
  const auto dir = fs::temp_directory_path() / ("vc_energy_" + std::to_string(getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string out = (dir / "run.h5").string(), base = (dir / "base.h5").string();
  ASSERT_EQ(run("base " + paper + " --set base.bed_count=150 --set run.progress=off --out " + base).code, 0);
  const std::vector<std::string> args = {VIBROCHUTE_BINARY,
                                         "run",
                                         paper,
                                         "--set",
                                         "base.file=" + base,
                                         "--set",
                                         "grains.count=200",
                                         "--set",
                                         "run.duration=50",
                                         "--set",
                                         "run.progress=off",
                                         "--checkpoint-every",
                                         "0.05",
                                         "--out",
                                         out};
  std::vector<char*> argv;
  for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  pid_t pid = 0;
  ASSERT_EQ(posix_spawn(&pid, argv[0], nullptr, nullptr, argv.data(), environ), 0);
  const std::string checkpoint = out + ".checkpoint";
  const auto end = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (!fs::exists(checkpoint) && std::chrono::steady_clock::now() < end)
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  kill(pid, SIGKILL);
  waitpid(pid, nullptr, 0);
  ASSERT_TRUE(fs::exists(checkpoint)) << "no checkpoint appeared";
  ASSERT_FALSE(fs::exists(out)) << "the run finished before it could be killed: make it longer";
  std::int64_t step = 0;
  {
    auto f = vibrochute::H5File::open_rw(checkpoint);
    step = f.read_int_attr("/state", "step");
    const auto n = static_cast<std::size_t>(f.read_int_attr("/state", "n_flowing"));
    auto vx = f.read_doubles("/state/grains/vx");
    for (std::size_t k = 0; k < n; ++k) vx[k] += 5.0;
    f.remove("/state/grains/vx");
    f.write("/state/grains/vx", vx, {vx.size()});
  }
  std::string command;
  for (std::size_t k = 1; k < args.size(); ++k) command += " " + args[k];
  const auto r = run(command);
  EXPECT_EQ(r.code, 3) << r.output;
  for (const std::string& w : {std::string("resuming"), "guard 'energy' tripped at step " + std::to_string(step) + " ",
                               std::string("of their scale > guard.max_energy_error = 0.1"),
                               std::string("m_d g d appeared from nowhere (W_gravity "), std::string("- D_friction "),
                               std::string("has the most kinetic energy"), out + ".breach.h5"})
    EXPECT_NE(r.output.find(w), std::string::npos) << "missing '" << w << "' in: " << r.output;
  EXPECT_FALSE(fs::exists(out));
  EXPECT_FALSE(fs::exists(out + ".partial"));
  ASSERT_TRUE(fs::exists(out + ".breach.h5"));
  const auto breach = vibrochute::H5File::open(out + ".breach.h5");
  EXPECT_EQ(breach.read_string_attr("/", "breach").rfind("guard 'energy' tripped", 0), 0u);
  EXPECT_EQ(breach.read_int_attr("/before", "step"), step);
  const auto v = breach.read_doubles("/before/velocity");
  EXPECT_EQ(breach.read_int_attr("/before", "n_flowing"), 200);
  ASSERT_EQ(v.size(), 3 * breach.read_doubles("/before/radius").size());
  EXPECT_GT(v[0], 4.0) << "the state before the breach holds the kick";
  fs::remove_all(dir);
}
