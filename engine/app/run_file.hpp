#pragma once
// The files a run leaves (docs/hdf5-layout.md): the run file OUT, and OUT.breach.h5 when a guard stops it.
#include <cstdint>
#include <string>

#include "app/progress.hpp"
#include "app/run.hpp"
#include "app/run_observers.hpp"
#include "io/warm_start.hpp"
#include "setup/bumpy_base.hpp"
#include "sim/simulation.hpp"

namespace vibrochute {

// What the run file records about the run itself, beside the scene and what was observed.
struct RunRecord {
  const RunSummary& summary;
  RunCosts costs;         // the whole run's, across its restarts
  double collision_time;  // t_c (scene/time_step.hpp)
  const WarmStart* warm;  // the predecessor of a warm start, or null
  // Which program stepped the grains (run.engine; app/lammps_run.hpp), its version, its MPI ranks.
  std::string engine = "vibrochute";
  std::string engine_version;  // empty: this engine's (io/version.hpp)
  std::int64_t ranks = 1;
};

// The summary of a run that has done `steps_done` steps in `wall_seconds` (this sitting), by `kernel`:
// its "done" line ends `line`, the sampler's report follows on stderr.
RunSummary finish_run(const Simulation& sim, const RunObservers& observers, std::int64_t steps_done,
                      double wall_seconds, const std::string& kernel, ProgressLine& line);

// Writes OUT.partial, its XDMF sidecar when it holds frames, then renames it to OUT: a present OUT
// is complete. A failure removes OUT.partial and throws.
void write_run_file(const Scene& scene, const RunOptions& options, const RunRecord& record, const Simulation& sim,
                    const BumpyBase& base, RunObservers& observers);
// OUT.breach.h5: the state at the last good guard check (`good`, at `good_step`) and at the breach.
void write_breach_file(const std::string& path, const Scene& scene, const RunOptions& options, const Grains& good,
                       std::int64_t good_step, const Simulation& sim, const std::string& breach);

}  // namespace vibrochute
