#pragma once
// A run's checkpoint (OUT.checkpoint): the simulation's whole state (io/checkpoint.hpp), what the
// observers have recorded (app/run_observers.hpp) and the cost so far, under the scene's text, so any
// step resumes bit for bit and a checkpoint of another scene is never resumed.
#include <optional>
#include <string>

#include "app/progress.hpp"
#include "app/run_observers.hpp"
#include "sim/simulation.hpp"

namespace vibrochute {

// Writes path.partial, then renames it: a checkpoint is replaced only by a complete one.
void write_run_checkpoint(const std::string& path, const std::string& scene_text, const RunCosts& costs,
                          const Simulation& sim, RunObservers& observers);
// If path holds a checkpoint of this scene: reads it into sim and observers and returns the costs so
// far. None, not a checkpoint, another scene's, unopenable: nullopt (with a warning but for none), sim
// and observers untouched. Throws when a checkpoint of this scene fails half-read (sim is no longer
// the start).
std::optional<RunCosts> resume_run(const std::string& path, const std::string& scene_text, Simulation& sim,
                                   RunObservers& observers);

}  // namespace vibrochute
