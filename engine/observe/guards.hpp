#pragma once
// Guards that stay on in every run: they stop a run that is going numerically wrong instead of
// letting it write garbage. Cheap: one pass over the grains every check interval, and the largest
// overlap the force loop already measures.
#include <cstdint>
#include <exception>
#include <optional>
#include <string>

#include "sim/simulation.hpp"

namespace vibrochute {

struct GuardLimits {
  double max_overlap = 0.25;    // d: ~3.5x the worst impact overlap of the paper's cases (0.07 d at A = 0.5 d, f = 5 f_g)
  double max_speed = 200.0;     // sqrt(gd): ~10x the fastest base (A w at A = 0.5 d, f = 5 f_g is 15.7)
  double max_height = 1.0e4;    // d above z = 0: a grain higher than this has left the scene
  double min_height = -2.0;     // d: a flowing centre below this has fallen through the base
};

struct GuardBreach {
  std::string what;      // "overlap", "non-finite", "speed", "height", "step"
  std::int64_t step = 0;
  double time = 0;
  std::int64_t grain = -1, other = -1;  // grain ids (other: the second grain of an overlap)
  double value = 0, limit = 0;
  std::string detail;    // "step": why the step failed
  std::string message() const;
};

// The first breach in the current state, if any.
std::optional<GuardBreach> check_guards(const Simulation& sim, const GuardLimits& limits);

// A step that threw is a breach too: between two checks a run going unstable can move a grain past
// its neighbour-list skin in one step (the list then loses an open contact) or to a non-finite place.
GuardBreach step_failure(const Simulation& sim, const std::exception& e);

}  // namespace vibrochute
