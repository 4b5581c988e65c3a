// `make validate`: the steady-flow comparison with LAMMPS at the paper's time step, dt = 5e-5, with
// the paper's snapshot interval (500 steps; 40 per cycle at f = 1 f_g), over 300 sqrt(d/g) per
// engine: three times the paper's 4000-snapshot averaging, so that each of the 5 batch means spans
// 3-4 correlation times of mean v_x (tests/lammps/README.md). Prints the table; exit status 1 if a
// quantity disagrees, 2 if LAMMPS is missing.
// The strongly vibrated case (A = 0.3 d, f = 3 f_g), which does not settle, by ensembles of 6
// realisations per engine over 5 + 20 sqrt(d/g) (steady_flow.hpp).
//   lammps_validate [fixed] [vibrated] [strong]     (default: all three)
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "app/export_lammps.hpp"
#include "lammps_harness.hpp"
#include "scene/scene.hpp"
#include "steady_flow.hpp"

using namespace vibrochute;
using namespace vibrochute::lammps_test;

namespace {

struct Case {
  std::string name;
  std::vector<std::string> sets;
  double spinup_time;  // as the CTest fixture lammps.spinup_<name>
};

Scene scene_for(const Case& c, const char* dt) {
  auto sets = c.sets;
  sets.push_back(std::string("run.dt=") + dt);
  sets.push_back("run.progress=off");
  return load_scene(std::string(VIBROCHUTE_SOURCE_DIR) + "/campaigns/scenes/paper.toml", sets);
}

// The fixture's steady state if the tests made it, else the same spin-up here (dt = 2e-4).
std::string spinup(const Case& c) {
  const auto path = std::filesystem::path(VIBROCHUTE_LAMMPS_WORK) / ("spinup_" + c.name + ".h5");
  if (!std::filesystem::exists(path)) {
    std::printf("spinning up the %s case (%g sqrt(d/g) at dt = 2e-4) ...\n", c.name.c_str(), c.spinup_time);
    std::fflush(stdout);
    const Scene scene = scene_for(c, "2e-4");
    write_state_file(path.string(), flow_state(scene, c.spinup_time), scene, "lammps_validate spin-up");
  }
  return path.string();
}

}  // namespace

int main(int argc, char** argv) {
  std::string lmp;
  try {
    lmp = find_lmp();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "lammps_validate: %s\n", e.what());
    return 2;
  }
  if (lmp.empty()) {
    std::fprintf(stderr, "lammps_validate: no `lmp` on PATH (install Debian's `lammps`, or set VIBROCHUTE_LMP)\n");
    return 2;
  }
  const std::vector<Case> cases = {{"fixed", {}, 80.0},
                                   {"vibrated",
                                    {"vibration.amplitude=" + std::to_string(VIBROCHUTE_LAMMPS_AMPLITUDE),
                                     "vibration.frequency=" + std::to_string(VIBROCHUTE_LAMMPS_FREQUENCY)},
                                    120.0},
                                   {"strong",
                                    {"vibration.amplitude=" + std::to_string(VIBROCHUTE_LAMMPS_STRONG_AMPLITUDE),
                                     "vibration.frequency=" + std::to_string(VIBROCHUTE_LAMMPS_STRONG_FREQUENCY)},
                                    60.0}};
  std::vector<std::string> wanted(argv + 1, argv + argc);
  bool all_agree = true;
  try {
    for (const auto& c : cases) {
      if (!wanted.empty() && std::find(wanted.begin(), wanted.end(), c.name) == wanted.end()) continue;
      const std::string file = spinup(c);
      const Scene scene = scene_for(c, "5e-5");
      if (c.name == "strong") {  // accelerating: ensembles of realisations (steady_flow.hpp)
        EnsembleFlowSpec spec;
        spec.name = "validate_strong";
        spec.sample_interval = 0.025;
        std::printf("running strong: %d members x %g sqrt(d/g) at dt = 5e-5 in both engines ...\n", spec.members,
                    spec.skip + spec.window);
        std::fflush(stdout);
        const auto result = compare_flow_ensembles(lmp, state_from_run_file(scene, file), spec);
        print_table(
            "flow from the same state, strongly vibrated base (A = 0.3 d, f = 3 f_g), theta = 26 deg, "
            "dt = 5e-5 (the paper's)",
            spec, result);
        for (const auto& r : result.rows) all_agree = all_agree && r.agrees;
        continue;
      }
      SteadyFlowSpec spec;
      spec.name = "validate_" + c.name;
      spec.skip = 20;  // re-equilibration after the switch from the spin-up's dt = 2e-4
      spec.window = 300;
      spec.sample_interval = 0.025;  // 500 steps; at f = 1 f_g also the paper's 40 snapshots per cycle
      spec.batches = 5;
      std::printf("running %s: %g sqrt(d/g) at dt = 5e-5 in both engines ...\n", c.name.c_str(),
                  spec.skip + spec.window);
      std::fflush(stdout);
      const auto result = compare_steady_flow(lmp, state_from_run_file(scene, file), spec);
      print_table("steady flow, " + c.name + " base, theta = 26 deg, dt = 5e-5 (the paper's)", spec, result);
      all_agree = all_agree && result.all_agree();
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "lammps_validate: %s\n", e.what());
    return 1;
  }
  std::printf("\n%s\n", all_agree ? "validate: every quantity agrees" : "validate: DISAGREEMENT (see the tables)");
  return all_agree ? 0 : 1;
}
