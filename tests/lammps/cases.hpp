#pragma once
// The cases the LAMMPS checks run, shared by the CTest binaries (validate.cpp lists its own).
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

#include "lammps_harness.hpp"
#include "scene/scene.hpp"

namespace vibrochute::lammps_test {

// Skips loudly, and only when there is no LAMMPS binary at all.
#define REQUIRE_LMP(var)                                                                                   \
  const std::string var = find_lmp();                                                                      \
  if (var.empty()) {                                                                                       \
    std::fprintf(stderr, "\n*** LAMMPS PARITY NOT CHECKED: no `lmp` on PATH (install Debian's `lammps`, " \
                         "or set VIBROCHUTE_LMP) ***\n\n");                                                \
    GTEST_SKIP() << "LAMMPS (lmp) is not installed: the LAMMPS parity check did NOT run";                  \
  }

inline const std::vector<std::string> kFixed = {};
// The vibrated case, one definition for the tests and the fixture (tests/lammps/CMakeLists.txt).
inline const std::vector<std::string> kVibrated = {
    "vibration.amplitude=" + std::to_string(VIBROCHUTE_LAMMPS_AMPLITUDE),
    "vibration.frequency=" + std::to_string(VIBROCHUTE_LAMMPS_FREQUENCY)};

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
