#pragma once
// Guards that stay on in every run: they stop a run that is going numerically wrong instead of
// letting it write garbage. Cheap: one pass over the grains every check interval, the largest
// overlap the force loop already measures, and (ledger on) one pass over the pairs for the books.
#include <cstdint>
#include <exception>
#include <optional>
#include <string>

#include "sim/simulation.hpp"

namespace vibrochute {

struct GuardLimits {
  double max_overlap = 0.25;  // d: ~3.5x the worst impact overlap of the paper's cases (0.07 d at A = 0.5 d, f = 5 f_g)
  double max_speed = 200.0;   // sqrt(gd): ~10x the fastest base (A w at A = 0.5 d, f = 5 f_g is 15.7)
  double max_height = 1.0e4;  // d above z = 0: a grain higher than this has left the scene
  double min_height = -2.0;   // d: a flowing centre below this has fallen through the base
  // |ledger residual| / ledger scale (sim/energy_ledger.hpp), checked when the ledger is on. Measured
  // (worst of every check over 10 time units of the hard cases and the fixed base at 23 deg,
  // tests/physics/hard_cases_test.cpp): 5-7e-5 at the paper's dt, 1.2 % at 0.9x and 1.5 % at 1x the
  // stability bound (the largest dt a scene accepts: a margin of 6.8x), 4.9 % at 2x (2x); at 3x the
  // books are off by 21-27 % with no other guard tripping, and this one stops such a run.
  double max_energy_error = 0.1;
  // The rise of the kinetic energy (translational + rotational, flowing grains) between two checks,
  // in m_d g d per flowing grain: absolute, so that a layer at rest (K -> 0) never trips it on noise
  // and a factor of K is not needed. Measured, largest rise over guard.check_interval = 100 steps
  // (the base kicks the bottom layer every cycle; gravity alone adds ~0.01): 1.5-1.6 in the hard
  // cases (theta = 23 deg; A = 0.5 d, f = 5 f_g and A = 0.9 d, f = 2.5 f_g) over 100 time units at
  // the paper's dt, 2.2 at theta = 29 deg: a margin of 9x; at 0.9-2x the stability bound (100 steps
  // then span 14-31x the time) 5.3-6.1 (3.3x); a one-layer flow (N = 100) at the paper's dt 8.8
  // (2.3x). Velocities multiplied by 5 trip it wherever K > 0.83 m_d g d per grain.
  double max_energy_jump = 20.0;
};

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
