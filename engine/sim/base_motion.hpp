#pragma once
// Kinematics of the rigid base, moved normal to itself: z_b(t) = A sin(omega t),
// dz_b/dt = A omega cos(omega t) (LAMMPS fix move wiggle). Base grains get the true velocity so that
// damping sees the real relative velocity.
#include <cmath>

#include "core/grains.hpp"

namespace vibrochute {

struct BaseMotion {
  double amplitude = 0;  // A
  double omega = 0;      // 2 pi f

  bool moving() const { return amplitude > 0 && omega > 0; }
  double offset(double t) const { return amplitude * std::sin(omega * t); }
  double velocity(double t) const { return amplitude * omega * std::cos(omega * t); }

  void apply(Grains& g, double t) const {
    const double dz = offset(t), vz = velocity(t);
    for (std::size_t k = g.n_flowing; k < g.size(); ++k) {
      g.z[k] = g.z_rest[k] + dz;
      g.vz[k] = vz;
    }
  }
};

}  // namespace vibrochute
