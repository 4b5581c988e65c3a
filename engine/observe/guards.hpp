#pragma once
// Guards that stay on in every run: they stop a run that is going numerically wrong instead of
// letting it write garbage. Cheap: one pass over the grains every check interval, the largest
// overlap the force loop already measures, and (ledger on) one pass over the pairs for the books.
#include <cstdint>
#include <exception>
#include <optional>
#include <string>

#include "scene/scene.hpp"
#include "sim/simulation.hpp"

namespace vibrochute {

// The limits are the scene's [guard] section: its defaults, and the measurements behind them, are in
// scene/scene.hpp (Scene::GuardSpec).
using GuardLimits = Scene::GuardSpec;

// The limits a scene's [guard] section sets.
GuardLimits guard_limits(const Scene& scene);

struct GuardBreach {
  std::string what;  // "overlap", "non-finite", "speed", "height", "energy", "kinetic", "step"
  std::int64_t step = 0;
  double time = 0;
  std::int64_t grain = -1, other = -1;  // grain ids (other: the second grain of an overlap)
  double value = 0, limit = 0;
  std::string detail;  // "step": why the step failed
  // "energy" and "kinetic": `grain` is the grain with the most kinetic energy, this much (m_d g d),
  // moving at grain_speed (sqrt(g d)).
  double grain_kinetic = 0, grain_speed = 0;
  LedgerBalance books;  // "energy": the books at the breach
  // "kinetic": the kinetic energy of the flowing grains at the previous check (since_step) and now.
  double kinetic_before = 0, kinetic_now = 0;
  std::int64_t since_step = 0, n_flowing = 0;
  std::string message() const;
};

// The first breach in the current state, if any: every guard but "kinetic", which compares with the
// previous check (Guards).
std::optional<GuardBreach> check_guards(const Simulation& sim, const GuardLimits& limits);

// The guards of one run: check_guards, and the kinetic guard against the last check passed.
class Guards {
 public:
  explicit Guards(const GuardLimits& limits) : limits_(limits) {}
  // The first breach in the current state, if any. A check passed is the next one's reference; the
  // first check (step 0, or the first after a resume) has none, so the kinetic guard starts there.
  std::optional<GuardBreach> check(const Simulation& sim);
  const GuardLimits& limits() const { return limits_; }

 private:
  GuardLimits limits_;
  bool have_reference_ = false;
  double reference_kinetic_ = 0;
  std::int64_t reference_step_ = 0;
};

// A step that threw is a breach too: between two checks a run going unstable can move a grain past
// its neighbour-list skin in one step (the list then loses an open contact) or to a non-finite place.
GuardBreach step_failure(const Simulation& sim, const std::exception& e);

}  // namespace vibrochute
