// The physics version (engine/sim/physics_version.hpp) names the trajectories the engine computes:
// two short reference runs (base pour, loose packing, fixed and vibrated flow) must end with the
// final-state digests stored for it in tests/data/physics-version.txt. A change that alters any bit
// of a trajectory fails here until kPhysicsVersion is bumped and the new digests are stored (the
// message says how); published results made with another version then fail results.published.
#include "sim/physics_version.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>

#include "core/hdf5_file.hpp"
#include "run_command.hpp"

namespace fs = std::filesystem;
using vibrochute::H5File;
using vibrochute::testing::run;

namespace {
const std::string kStore = VIBROCHUTE_SOURCE_DIR "/tests/data/physics-version.txt";
const std::map<std::string, std::string> kRuns = {
    {"fixed", ""},
    {"vibrated", " --set vibration.amplitude=0.3 --set vibration.frequency=3"},
};

std::string digest_of(const std::string& name, const std::string& extra) {
  const std::string out =
      (fs::temp_directory_path() / ("vibrochute_physics_" + name + "_" + std::to_string(getpid()) + ".h5")).string();
  const auto r = run("run " VIBROCHUTE_SOURCE_DIR
                     "/campaigns/scenes/paper.toml --set grains.count=300"
                     " --set base.bed_count=250 --set run.duration=2 --set steady.mode=off --set run.progress=off" +
                     extra + " --out " + out);
  EXPECT_EQ(r.code, 0) << r.output;
  const std::string digest = H5File::open(out).read_string_attr("/final", "digest");
  fs::remove(out);
  return digest;
}
}  // namespace

TEST(PhysicsVersion, ReferenceRunsEndWhereThisVersionSays) {
  std::ifstream in(kStore);
  ASSERT_TRUE(in) << kStore << ": missing";
  int version = -1;
  std::map<std::string, std::string> stored;
  for (std::string line; std::getline(in, line);) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream words(line);
    std::string key, value;
    words >> key >> value;
    if (key == "version")
      version = std::stoi(value);
    else
      stored[key] = value;
  }
  std::ostringstream now;
  bool same = true;
  for (const auto& [name, extra] : kRuns) {
    const std::string d = digest_of(name, extra);
    now << name << " " << d << "\n";
    same = same && stored[name] == d;
  }
  if (same) {
    EXPECT_EQ(version, vibrochute::kPhysicsVersion)
        << "the trajectories are those of physics version " << version << " but the engine says "
        << vibrochute::kPhysicsVersion << ": a version is bumped only when trajectories change";
  } else {
    ADD_FAILURE() << "the reference trajectories changed: this is new physics. Bump kPhysicsVersion in "
                     "engine/sim/physics_version.hpp, store in "
                  << kStore << ":\nversion " << vibrochute::kPhysicsVersion + (version == vibrochute::kPhysicsVersion)
                  << "\n"
                  << now.str()
                  << "and regenerate the published results (README, Results: make publish FIDELITY=paper).";
  }
}
