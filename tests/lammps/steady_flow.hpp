#pragma once
// Steady-flow statistics in both engines from the same state: the CTest check (short, dt = 2e-4)
// and `make validate` (the paper's dt and averaging length) share this code.
#include <string>
#include <vector>

#include "lammps_harness.hpp"
#include "sim/simulation.hpp"

namespace vibrochute::lammps_test {

struct SteadyFlowSpec {
  std::string name;               // label and scratch directory
  double skip = 10;               // time after the shared start left out of the window (sqrt(d/g))
  double window = 100;            // averaging window (sqrt(d/g))
  double sample_interval = 0.025; // time between samples (sqrt(d/g))
  std::size_t batches = 5;        // batch means for the standard errors
  double z_max = 3;               // verdict: |difference| <= z_max combined standard errors
};

struct QuantityRow {
  std::string quantity;
  BatchMean ours, theirs;
  double combined_se = 0;  // sqrt(se_ours^2 + se_lammps^2)
  double z = 0;            // |difference| / combined_se
  bool agrees = false;
};

struct SteadyFlowResult {
  std::vector<QuantityRow> rows;
  std::size_t samples = 0;
  double engine_seconds = 0, lammps_seconds = 0;
  bool all_agree() const;
};

// Runs `start` (contact history dropped, as LAMMPS must) for skip + window in the engine and, at the
// same time, in LAMMPS, sampling the flowing grains' mean v_x, translational and rotational kinetic
// energy per grain and mean height; compares the window means by batch means.
// lammps_dir: a directory already holding the exported state (state.in, .data, .mass), e.g. from
// `vibrochute export-lammps`; empty: export `start` into a scratch directory.
SteadyFlowResult compare_steady_flow(const std::string& lmp, const Simulation& start, const SteadyFlowSpec& spec,
                                     const std::string& lammps_dir = "");

void print_table(const std::string& title, const SteadyFlowSpec& spec, const SteadyFlowResult& result);

}  // namespace vibrochute::lammps_test
