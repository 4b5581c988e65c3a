#pragma once
// Steady-flow statistics in both engines from the same state: the CTest check (short, dt = 2e-4)
// and `make validate` (the paper's dt and averaging length) share this code.
#include <string>
#include <vector>

#include "lammps_harness.hpp"
#include "sim/simulation.hpp"

namespace vibrochute::lammps_test {

struct SteadyFlowSpec {
  std::string name;                // label and scratch directory
  double skip = 10;                // time after the shared start left out of the window (sqrt(d/g))
  double window = 100;             // averaging window (sqrt(d/g))
  double sample_interval = 0.025;  // time between samples (sqrt(d/g))
  std::size_t batches = 5;         // batch means for the standard errors
  double z_max = 3;                // verdict: |difference| <= z_max combined standard errors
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

// A flow that does not settle in reach (a strongly vibrated base accelerates for hundreds of time
// units, tests/lammps/README.md): batch means inside one run would count the drift as noise, so the
// errors come from independent realisations instead. Each engine runs `members` copies of the same
// state, member 0 the state itself and member m its flowing grains displaced by 1e-6 d in a
// pseudo-random direction (chaos parts them within ~1 sqrt(d/g)), for skip + window; per member the
// window means of the same four quantities. Verdict per quantity: the two-sample t of the ensembles
// (pooled variance, 2 members - 2 degrees of freedom) within t_max.
struct EnsembleFlowSpec {
  std::string name;
  double skip = 5, window = 20, sample_interval = 0.02;
  int members = 6;
  double t_max = 4;
};

struct EnsembleRow {
  std::string quantity;
  double ours = 0, ours_sd = 0, theirs = 0, theirs_sd = 0;  // ensemble means and member sds
  double resolution = 0;                                    // the difference of means at which |t| = t_max
  double t = 0;
  bool agrees = false;
};

struct EnsembleFlowResult {
  std::vector<EnsembleRow> rows;
  double engine_seconds = 0, lammps_seconds = 0;
};

// lammps_mutation: text of the LAMMPS script to replace, and its replacement (a planted fault); empty
// for none.
EnsembleFlowResult compare_flow_ensembles(const std::string& lmp, const Simulation& start, const EnsembleFlowSpec& spec,
                                          const std::pair<std::string, std::string>& lammps_mutation = {});

void print_table(const std::string& title, const EnsembleFlowSpec& spec, const EnsembleFlowResult& result);

}  // namespace vibrochute::lammps_test
