#pragma once
// The paper's scene run in-process for the stability and ledger tests: its base poured once and
// cached on disk (every CTest test is its own process), loose grains released at t = 0, the guards
// checked every guard.check_interval steps as `vibrochute run` does, the energy ledger kept.
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "app/make_simulation.hpp"
#include "campaign/plan.hpp"
#include "io/base_file.hpp"
#include "observe/guards.hpp"
#include "scene/scene.hpp"
#include "setup/bumpy_base.hpp"
#include "setup/initial_packing.hpp"
#include "sim/simulation.hpp"

namespace vibrochute::testing {

inline Scene paper_scene(const std::vector<std::string>& sets = {}) {
  return load_scene(VIBROCHUTE_SOURCE_DIR "/campaigns/scenes/paper.toml", sets);
}

// The paper's bumpy base (its pour takes seconds): cached in the temp folder, keyed by the scene's base.
inline BumpyBase paper_base(const Scene& scene) {
  const std::string path = (std::filesystem::temp_directory_path() /
                            ("vibrochute_test_base_" + hash_hex(to_toml(base_scene(scene))) + ".h5"))
                               .string();
  if (!std::filesystem::exists(path)) {
    const std::string partial = path + "." + std::to_string(getpid()) + ".partial";
    write_base_file(partial, build_bumpy_base(scene), scene, Provenance{"test", "base"});
    std::filesystem::rename(partial, path);  // atomic: a parallel test reads a whole file or pours its own
  }
  return read_base_file(path);
}

struct PaperRun {
  std::optional<GuardBreach> breach;
  double max_overlap = 0;              // d, the largest at any step checked
  double worst_relative_residual = 0;  // |ledger residual| / ledger scale, largest of the time-series rows
  double worst_time = 0;               // when
  LedgerBalance balance;               // at the end
  std::int64_t steps = 0;
  double time = 0;
};

struct PaperRunOptions {
  bool ledger = true;                           // `vibrochute run --no-ledger`: false
  std::optional<GuardLimits> limits;            // the scene's when empty
  std::function<void(Simulation&)> after_step;  // a planted fault, called after every step
};

// Runs `scene` (its base, its loose grains) at time step dt for `duration`, checking the guards every
// guard.check_interval steps (stopping at the first breach) and the ledger at every time-series row
// (run.timeseries_interval) of the run file; the overlap is read at every step.
inline PaperRun run_paper_scene(const Scene& scene, double dt, double duration, const PaperRunOptions& options = {}) {
  const BumpyBase base = paper_base(scene);
  Simulation sim = make_simulation(scene, base, {.ledger = options.ledger, .dt = dt});
  sim.setup();
  Guards guards(options.limits ? *options.limits : guard_limits(scene));  // the energy and kinetic ones too
  PaperRun r;
  r.breach = guards.check(sim);  // the starting state too, as `vibrochute run` checks it
  const auto total = static_cast<std::int64_t>(std::llround(duration / dt));
  const auto row_every = std::max<std::int64_t>(1, std::llround(scene.run.timeseries_interval / dt));
  while (!r.breach && sim.steps() < total) {
    try {
      sim.step();
    } catch (const std::exception& e) {
      r.breach = step_failure(sim, e);
      break;
    }
    if (options.after_step) options.after_step(sim);
    r.max_overlap = std::max(r.max_overlap, sim.stats().max_overlap);
    if (sim.steps() % scene.guard.check_interval == 0 || sim.steps() == total)
      if ((r.breach = guards.check(sim))) break;
    if (options.ledger && (sim.steps() % row_every == 0 || sim.steps() == total)) {
      const LedgerBalance b = sim.ledger_balance();
      if (!(std::abs(b.relative_residual()) <= r.worst_relative_residual)) {  // NaN counts as worse
        r.worst_relative_residual = std::abs(b.relative_residual());
        r.worst_time = sim.time();
      }
    }
  }
  if (options.ledger) r.balance = sim.ledger_balance();
  r.steps = sim.steps();
  r.time = sim.time();
  return r;
}

}  // namespace vibrochute::testing
