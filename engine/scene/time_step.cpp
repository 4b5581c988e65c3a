#include "scene/time_step.hpp"

#include <cmath>
#include <numbers>

namespace vibrochute {

TimeStepAdvice advise_time_step(const Scene& s) {
  TimeStepAdvice a;
  const double d_min = s.grains.diameter * (1.0 - s.grains.polydispersity);
  const double m_min = s.grain_mass(0.5 * d_min);
  a.m_eff_min = 0.5 * m_min;
  a.omega0 = std::sqrt(s.contact.kn / a.m_eff_min);
  const double w2 = s.contact.kn / a.m_eff_min - 0.25 * s.contact.gamma_n * s.contact.gamma_n;
  a.collision_time = w2 > 0 ? std::numbers::pi / std::sqrt(w2) : INFINITY;
  a.stability_limit = 2.0 / (std::sqrt(12.0) * a.omega0);
  a.accuracy_limit = a.collision_time / 50.0;
  a.instability_limit = 2.0 / a.omega0;
  a.ledger_bound = ledger_bound_factor * (a.omega0 * s.run.dt) * (a.omega0 * s.run.dt);
  a.restitution = std::exp(-0.5 * s.contact.gamma_n * a.collision_time);
  return a;
}

}  // namespace vibrochute
