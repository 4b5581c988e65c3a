#include "setup/initial_packing.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>

#include "core/rng.hpp"
#include "setup/random_packing.hpp"
#include "sim/simulation.hpp"

namespace vibrochute {

double bulk_fraction(const Grains& g, const Box& box, double z_bottom) {
  double volume = 0, top = z_bottom;
  for (std::size_t k = 0; k < g.n_flowing; ++k) {
    volume += 4.0 / 3.0 * std::numbers::pi * g.radius[k] * g.radius[k] * g.radius[k];
    top = std::max(top, g.z[k] + g.radius[k]);
  }
  return volume / (box.area() * (top - z_bottom));
}

namespace {
// The placement's generator, which draws the diameters first.
Rng placement_rng(const Scene& scene) { return Rng(derive_seed(static_cast<std::uint64_t>(scene.seed), 0xf10)); }

std::vector<double> draw_diameters(const Scene& scene, Rng& rng) {
  const double d = scene.grains.diameter, p = scene.grains.polydispersity;
  std::vector<double> diameters(static_cast<std::size_t>(scene.grains.count));
  for (double& di : diameters) di = d * rng.uniform(1 - p, 1 + p);
  return diameters;
}
}  // namespace

std::vector<double> initial_radii(const Scene& scene) {
  Rng rng = placement_rng(scene);
  std::vector<double> r = draw_diameters(scene, rng);
  for (double& v : r) v *= 0.5;
  return r;
}

Grains make_initial_grains(const Scene& scene, const BumpyBase& base,
                           const std::function<void(double)>& settle_progress) {
  Rng rng = placement_rng(scene);
  const auto n = static_cast<std::size_t>(scene.grains.count);
  const double d = scene.grains.diameter;
  const std::vector<double> diameters = draw_diameters(scene, rng);
  const double z_lo = base.thickness + 0.05 * d;  // just above the highest base grain
  const double height = column_height(diameters, scene.box, scene.grains.loose_fraction);
  Placement place;
  if (!place_randomly(diameters, scene.box, z_lo, z_lo + height, rng, place)) {
    std::ostringstream why;
    why << "could not place " << n << " grains without overlap at phi_i = " << scene.grains.loose_fraction << " in a "
        << scene.box.length << " x " << scene.box.width << " column";
    throw SceneError("scene", "grains.loose_fraction", why.str());
  }
  Grains g;
  for (std::size_t k = 0; k < n; ++k) {
    const double r = 0.5 * diameters[k];
    g.add(place.x[k], place.y[k], place.z[k], r, scene.grain_mass(r), static_cast<std::int64_t>(k));
  }
  g.n_flowing = n;
  for (std::size_t k = 0; k < base.size(); ++k) {
    const double r = base.radius[k];
    g.add(base.x[k], base.y[k], base.z[k], r, scene.grain_mass(r), static_cast<std::int64_t>(n + k));
  }
  if (scene.grains.initial_packing == "dense") {
    Physics physics = physics_from_scene(scene);
    physics.gravity_angle = 0;
    physics.motion = BaseMotion{};
    physics.dt = scene.base.pour_dt;
    Simulation sim(std::move(g), physics);
    sim.setup();
    const double fall_time = std::sqrt(2 * height / std::max(scene.gravity.magnitude, 1e-12));
    const auto chunk = static_cast<std::int64_t>(std::ceil(0.25 / physics.dt));
    while (sim.time() < scene.grains.dense_settle_time) {
      sim.run(chunk);
      double vmax = 0;
      const Grains& s = sim.grains();
      for (std::size_t k = 0; k < s.n_flowing; ++k)
        vmax = std::max(vmax, std::sqrt(s.vx[k] * s.vx[k] + s.vy[k] * s.vy[k] + s.vz[k] * s.vz[k]));
      if (settle_progress) settle_progress(sim.time());
      if (sim.time() >= fall_time && vmax < scene.base.rest_speed * 10) break;
    }
    sim.neighbors().build(sim.grains());
    g = std::move(sim.grains());
    for (std::size_t k = 0; k < g.size(); ++k) {
      g.vx[k] = g.vy[k] = g.vz[k] = 0;
      g.wx[k] = g.wy[k] = g.wz[k] = 0;
      g.fx[k] = g.fy[k] = g.fz[k] = 0;
      g.tx[k] = g.ty[k] = g.tz[k] = 0;
    }
  }
  return g;
}

}  // namespace vibrochute
