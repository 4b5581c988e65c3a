#pragma once
// The cases the LAMMPS checks run, shared by the CTest binaries (validate.cpp lists its own).
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

#include "lammps_harness.hpp"
#include "scene/scene.hpp"

namespace vibrochute::lammps_test {

// The peer binary a parity check needs. Found: the check is recorded as run (make test counts them).
// Absent: the check FAILS. VIBROCHUTE_PEERS=off opts out of every peer check (each is skipped,
// loudly); a VIBROCHUTE_LMP / VIBROCHUTE_LIGGGHTS naming no file fails it in any case.
enum class PeerState { found, opted_out, missing };
inline PeerState find_peer(std::string (*find)(), const char* peer, std::string* path, std::string* why) {
  try {
    *path = find();
  } catch (const std::exception& e) {
    *why = e.what();
    return PeerState::missing;
  }
  if (peers_opted_out()) {
    *why = "VIBROCHUTE_PEERS=off";
    return PeerState::opted_out;
  }
  if (!path->empty()) {
    const auto* test = ::testing::UnitTest::GetInstance()->current_test_info();
    record_peer_check(std::string(test->test_suite_name()) + "." + test->name(), peer);
    return PeerState::found;
  }
  *why = std::string("no `") + peer + "` on PATH";
  return PeerState::missing;
}

#define REQUIRE_PEER(var, find, peer, package, debian, env)                                                          \
  std::string var;                                                                                                   \
  if (std::string why_##var; true) switch (find_peer(find, peer, &var, &why_##var)) {                                \
      case PeerState::found:                                                                                         \
        break;                                                                                                       \
      case PeerState::opted_out:                                                                                     \
        std::fprintf(stderr, "\n*** %s PARITY NOT CHECKED: VIBROCHUTE_PEERS=off ***\n\n", package);                  \
        GTEST_SKIP() << package << " parity check skipped (VIBROCHUTE_PEERS=off): it did NOT run";                   \
      case PeerState::missing:                                                                                       \
        FAIL() << package << " parity check cannot run: " << why_##var << ". Install Debian's " debian               \
               << " (make deps), set " env " to its path, or opt out of every peer check with VIBROCHUTE_PEERS=off"; \
    }

#define REQUIRE_LMP(var) REQUIRE_PEER(var, find_lmp, "lmp", "LAMMPS", "`lammps`", "VIBROCHUTE_LMP")

// Runs this very test binary on one test with extra environment (`env` words), PATH and the peer
// variables otherwise unset: exit code and output. The peer-requirement tests use it.
struct ChildRun {
  int code = -1;
  std::string output;
};
inline ChildRun run_self(const std::string& test, const std::string& env) {
  const std::string self = std::filesystem::read_symlink("/proc/self/exe").string();
  const std::string cmd = "/usr/bin/env -u VIBROCHUTE_PEERS -u VIBROCHUTE_LMP -u VIBROCHUTE_LIGGGHTS " + env + " '" +
                          self + "' --gtest_filter=" + test + " 2>&1";
  ChildRun r;
  FILE* pipe = popen(cmd.c_str(), "r");
  std::array<char, 4096> buf{};
  while (pipe && fgets(buf.data(), buf.size(), pipe)) r.output += buf.data();
  const int status = pipe ? pclose(pipe) : -1;
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

inline const std::vector<std::string> kFixed = {};
// The vibrated case, one definition for the tests and the fixture (tests/lammps/CMakeLists.txt).
inline const std::vector<std::string> kVibrated = {
    "vibration.amplitude=" + std::to_string(VIBROCHUTE_LAMMPS_AMPLITUDE),
    "vibration.frequency=" + std::to_string(VIBROCHUTE_LAMMPS_FREQUENCY)};

// The strongly vibrated case (A = 0.3 d, f = 3 f_g), compared by ensembles (steady_flow.hpp).
inline const std::vector<std::string> kStrong = {
    "vibration.amplitude=" + std::to_string(VIBROCHUTE_LAMMPS_STRONG_AMPLITUDE),
    "vibration.frequency=" + std::to_string(VIBROCHUTE_LAMMPS_STRONG_FREQUENCY)};

inline Scene scene_with(const std::vector<std::string>& case_sets, double dt) {
  auto sets = case_sets;
  char buf[64];
  std::snprintf(buf, sizeof buf, "run.dt=%.17g", dt);
  sets.push_back(buf);
  sets.push_back("run.progress=off");
  return load_scene(std::string(VIBROCHUTE_SOURCE_DIR) + "/campaigns/scenes/paper.toml", sets);
}

// The steady-flow state of a case, made by the CTest fixture lammps.spinup_<name>.
inline std::string spinup_file(const std::string& name) {
  const auto path = std::filesystem::path(VIBROCHUTE_LAMMPS_WORK) / ("spinup_" + name + ".h5");
  if (!std::filesystem::exists(path))
    throw std::runtime_error(path.string() + " is missing: the CTest fixture lammps.spinup_" + name + " makes it");
  return path.string();
}

}  // namespace vibrochute::lammps_test
