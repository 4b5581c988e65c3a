#pragma once
// `vibrochute reduce RUN.h5... --to DIR`: run files to plot-ready tables. Everything is recomputed
// from the per-snapshot bin sums in /samples, so changing a reduction never reruns a simulation.
// Per run (LABEL: the file's stem, or its folder's name for .../<id>/run.h5):
//   DIR/LABEL.timeseries.dat   v̄_x(t) from t = 0 (Fig. 2, A1)
//   DIR/LABEL.profile.dat      depth profiles with standard errors and the display rule
//   DIR/LABEL.phase.dat        phase-resolved profiles, one gnuplot index per phase (vibrated runs)
//   DIR/LABEL.bagnold.dat      the velocity profile with the Bagnold fits and residuals
//   DIR/summary.dat            one row per run: Q, Q_n, H, v_s, S, Gamma, fits, error-bar bookkeeping
// and the same numbers into each run file's /reduced group (replaced on every reduce; the tables
// are written after it, so they are never older than the run file). docs/hdf5-layout.md.
#include <cstddef>
#include <string>
#include <vector>

#include "observe/bagnold_fit.hpp"
#include "observe/depth_profile.hpp"
#include "observe/flow_rate.hpp"
#include "observe/phase_profile.hpp"
#include "scene/scene.hpp"

namespace vibrochute {

struct ReduceOptions {
  std::string to = ".";        // output folder (created)
  double z_min = 1.75;         // profiles start at the lowest flowing bin (paper Sec. III)
  double se_rule = 0.02;       // display rule: a point is shown when se <= se_rule |value|
  std::size_t batch_size = 0;  // snapshots per batch; 0: from tau_int (observe/batch_means.hpp)
  bool write_h5 = true;        // also write /reduced into each run file
  bool quiet = false;
};

struct ReducedRun {
  std::string path, label, verdict;
  double verdict_time = 0;  // when sampling began (the verdict's time), sqrt(d/g); NaN without one
  Scene scene;
  bool has_samples = false;
  bool complete = false;
  FlowSummary flow;
  DepthProfile profile;
  PhaseProfiles phases;                            // vibrated runs only
  BagnoldFit plain, general;                       // H = measured thickness (H - z_min); A_b (and v_x0) fitted
  BagnoldFit plain_free, general_free;             // H fitted too
  std::vector<double> fit_z;                       // heights used by the fits (d, lab frame)
  double sampled_drift = 0, sampled_drift_se = 0;  // v̄_x: second half of the snapshots minus first
  double Q_n = 0, Q_n_se = 0;  // Q / Q of the fixed-base run at the same theta (NaN when none given)
  std::string fixed_label;     // that run
};

// Reduces one run file (no output written).
ReducedRun reduce_run(const std::string& path, const ReduceOptions& options);
// Q_n for every vibrated run that has a fixed-base partner among `runs` (scene/fixed_partner.hpp: the
// same scene with the base at rest, however each was driven and observed).
void pair_with_fixed_base(std::vector<ReducedRun>& runs);
// The whole subcommand: reduce, pair, write /reduced and the tables. Returns the runs.
std::vector<ReducedRun> reduce_runs(const std::vector<std::string>& paths, const ReduceOptions& options);

}  // namespace vibrochute
