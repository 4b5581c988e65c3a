#pragma once
// Collision time and time-step bounds of the linear spring-dashpot (Silbert L3) contact.
#include "scene/scene.hpp"

namespace vibrochute {

struct TimeStepAdvice {
  double m_eff_min = 0;          // smallest effective mass of any contact (two smallest flowing grains)
  double omega0 = 0;             // sqrt(kn / m_eff_min), undamped contact frequency
  double collision_time = 0;     // t_c = pi / sqrt(kn/m_eff - gamma_n^2/4): the shortest contact
  double stability_limit = 0;    // dt above this is refused
  double accuracy_limit = 0;     // dt above this draws a warning
  double instability_limit = 0;  // 2 / omega0: above it a lone collision of the stiffest pair is unstable
  double restitution = 0;        // e = exp(-gamma_n t_c / 2) of that stiffest pair
  // The energy ledger's bound (sim/energy_ledger.hpp) at the scene's dt: |residual| / scale stays below
  // this, ledger_bound_factor (omega0 dt)^2.
  double ledger_bound = 0;
};

// The ledger's residual is the integrator's O(dt^2) error, mostly the trapezoid rule over each
// contact's onset and end (a kink of the force within a step): measured at 0.02-0.05 (omega0 dt)^2 of
// the dissipated + held energy on the paper's cases from 0.03 to 2 times the stability bound
// (tests/physics/ledger_test.cpp, hard_cases_test.cpp). The bound allows 4x that.
inline constexpr double ledger_bound_factor = 0.2;

// Stability: velocity Verlet on an oscillator is stable for omega dt < 2. A grain with Z contacts
// raises the largest eigenfrequency of the contact network to at most sqrt(Z) omega0 (Gershgorin
// bound on M^-1 K), so with Z = 12 the refusal bound is dt < 2 / (sqrt(12) omega0) ~ 0.18 t_c.
// It is a guarantee, not the edge: any network's top frequency is at least that of its stiffest
// contact, so above 2 / omega0 (sqrt(12) x the bound) a collision of the two smallest grains alone
// is unstable. In between stability depends on the packing; the paper's cases run stable to 2.5x the
// bound and trip a guard from 3.5x (tests/physics/hard_cases_test.cpp).
// Accuracy: Silbert et al. (2001) resolve a collision with >= 50 steps, so dt > t_c/50 is warned.
// For Hertz the Hookean kn bounds the stiffness from above while overlaps stay below 4 R_eff.
TimeStepAdvice advise_time_step(const Scene& scene);

}  // namespace vibrochute
