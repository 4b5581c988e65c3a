#pragma once
// Small hand-built systems for the physics tests.
#include <cmath>
#include <numbers>

#include "sim/simulation.hpp"

namespace vibrochute::testing {

// A grain of this diameter at the paper's density (Scene::grain_mass).
inline double sphere_mass(double diameter) { return Scene{}.grain_mass(0.5 * diameter); }

// The paper's physics (the default scene's), no gravity, a box big enough for any grain used here.
inline Physics paper_physics(double box = 20.0) {
  Physics p = physics_from_scene(Scene{});
  p.box = Box{box, box};
  p.gravity = 0.0;
  return p;
}

}  // namespace vibrochute::testing
