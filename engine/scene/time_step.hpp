#pragma once
// Collision time and time-step bounds of the linear spring-dashpot (Silbert L3) contact.
#include "scene/scene.hpp"

namespace vibrochute {

struct TimeStepAdvice {
  double m_eff_min = 0;       // smallest effective mass of any contact (two smallest flowing grains)
  double omega0 = 0;          // sqrt(kn / m_eff_min), undamped contact frequency
  double collision_time = 0;  // t_c = pi / sqrt(kn/m_eff - gamma_n^2/4): the shortest contact
  double stability_limit = 0; // dt above this is refused
  double accuracy_limit = 0;  // dt above this draws a warning
  double restitution = 0;     // e = exp(-gamma_n t_c / 2) of that stiffest pair
};

// Stability: velocity Verlet on an oscillator is stable for omega dt < 2. A grain with Z contacts
// raises the largest eigenfrequency of the contact network to at most sqrt(Z) omega0 (Gershgorin
// bound on M^-1 K), so with Z = 12 the refusal bound is dt < 2 / (sqrt(12) omega0) ~ 0.18 t_c.
// Accuracy: Silbert et al. (2001) resolve a collision with >= 50 steps, so dt > t_c/50 is warned.
// For Hertz the Hookean kn bounds the stiffness from above while overlaps stay below 4 R_eff.
TimeStepAdvice advise_time_step(const Scene& scene);

}  // namespace vibrochute
