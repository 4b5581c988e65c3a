#pragma once
// Small hand-built systems for the physics tests.
#include <cmath>
#include <numbers>

#include "sim/simulation.hpp"

namespace vibrochute::testing {

inline double sphere_mass(double diameter, double density = 6.0 / std::numbers::pi) {
  return density * std::numbers::pi / 6.0 * diameter * diameter * diameter;
}

// Paper contact parameters, no gravity, a box big enough for any grain used here.
inline Physics paper_physics(double box = 20.0) {
  Physics p;
  p.box = Box{box, box};
  p.contact = ContactParams{2e5, 2e5 * 2.0 / 7.0, 50.0, 0.0, 0.5};
  p.gravity = 0.0;
  p.dt = 5e-5;
  p.skin = 0.3;
  return p;
}

}  // namespace vibrochute::testing
