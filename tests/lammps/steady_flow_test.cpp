// Parity with LAMMPS, (3): steady-flow statistics from the same state (tests/lammps/README.md).
// A binary of its own so that CTest can book two processors for it: LAMMPS and the engine run at once.
#include "steady_flow.hpp"

#include <gtest/gtest.h>

#include "app/export_lammps.hpp"
#include "cases.hpp"

using namespace vibrochute;
using namespace vibrochute::lammps_test;

namespace {

// (3) Steady flow from the same state: window means agree within z_max = 3 combined batch-means
// standard errors (README.md). The integrated autocorrelation time of mean v_x is 13-21 sqrt(d/g)
// in this scene, so an honest error needs batches of >= 3 of them: 5 batches of 60 after 20 of
// re-equilibration. To keep that within CI minutes the time step is dt = 4e-4 (t_c / 10.6, stable,
// the same in both engines: the check compares implementations of one discrete model); `make
// validate` runs the paper's dt = 5e-5.
void steady_flow_parity(const std::string& lmp, const std::string& name, const std::vector<std::string>& sets) {
  const Scene scene = scene_with(sets, 4e-4);
  const Simulation start = state_from_run_file(scene, spinup_file(name));
  SteadyFlowSpec spec;
  spec.name = name;
  spec.skip = 20;
  spec.window = 300;
  spec.sample_interval = 0.02;
  spec.batches = 5;
  const auto result = compare_steady_flow(lmp, start, spec);
  print_table("steady flow, " + name + " base, theta = 26 deg, dt = 4e-4 (CI length)", spec, result);
  for (const auto& r : result.rows) EXPECT_TRUE(r.agrees) << r.quantity << ": z = " << r.z;
}

// (3b) The strongly vibrated base (A = 0.3 d, f = 3 f_g, Gamma = 107) accelerates for hundreds of time
// units (from v_x 12 at t = 66 to 27 at t = 966 at the paper's dt): no steady window within CI
// minutes, and batch means would count the drift as noise. Both engines run 6 realisations from the
// fixture's state (t = 60), 5 + 20 sqrt(d/g) at dt = 4e-4; the window means' ensembles are compared
// (README.md gives each quantity's resolution).
void strong_flow_parity(const std::string& lmp, const std::pair<std::string, std::string>& mutation = {}) {
  const Scene scene = scene_with(kStrong, 4e-4);
  EnsembleFlowSpec spec;
  spec.name = "strong";
  const auto result = compare_flow_ensembles(lmp, state_from_run_file(scene, spinup_file("strong")), spec, mutation);
  print_table(
      "flow from the same state, strongly vibrated base (A = 0.3 d, f = 3 f_g), theta = 26 deg, dt = 4e-4 "
      "(CI length)",
      spec, result);
  for (const auto& r : result.rows) EXPECT_TRUE(r.agrees) << r.quantity << ": t = " << r.t;
}

}  // namespace

TEST(LammpsParity, FlowStronglyVibratedBase) {
  REQUIRE_LMP(lmp);
  strong_flow_parity(lmp);
}

TEST(LammpsParity, SteadyFlowFixedBase) {
  REQUIRE_LMP(lmp);
  steady_flow_parity(lmp, "fixed", kFixed);
}

TEST(LammpsParity, SteadyFlowVibratedBase) {
  REQUIRE_LMP(lmp);
  steady_flow_parity(lmp, "vibrated", kVibrated);
}
