#pragma once
// The flowing grains' initial state over the base: N polydisperse grains (diameters uniform in
// d(1 +- p)) placed at random without overlap at the loose fraction phi_i ~ 0.22, or, for the
// dense option (the paper's appendix A, phi_i ~ 0.55), the loose column settled under normal
// gravity on the fixed base until at rest, then released at t = 0 with zero velocity.
#include <functional>

#include "core/grains.hpp"
#include "scene/scene.hpp"
#include "setup/bumpy_base.hpp"

namespace vibrochute {

// Flowing grains in slots [0, N) with ids 0..N-1, base grains after them with ids N.. .
Grains make_initial_grains(const Scene& scene, const BumpyBase& base,
                           const std::function<void(double)>& settle_progress = {});

// The radii make_initial_grains gives slots [0, N), without placing them (warm starts check them).
std::vector<double> initial_radii(const Scene& scene);

// Volume fraction of the flowing grains between the base top and the highest grain top.
double bulk_fraction(const Grains& g, const Box& box, double z_bottom);

}  // namespace vibrochute
