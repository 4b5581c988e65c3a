#include "setup/bumpy_base.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "core/rng.hpp"
#include "setup/random_packing.hpp"
#include "sim/simulation.hpp"

namespace vibrochute {

BumpyBase slice_bed(const std::vector<double>& x, const std::vector<double>& y, const std::vector<double>& z,
                    double radius, double slab_thickness, const std::string& keep) {
  BumpyBase base;
  base.keep = keep;
  std::vector<double> sorted = z;
  std::sort(sorted.begin(), sorted.end());
  const std::size_t n = sorted.size();
  base.slab_mid = n % 2 ? sorted[n / 2] : 0.5 * (sorted[n / 2 - 1] + sorted[n / 2]);
  // "whole": the grain lies wholly inside the slab, so its centre lies in the middle t_b - d.
  const double half = keep == "whole" ? 0.5 * slab_thickness - radius : 0.5 * slab_thickness;
  for (std::size_t k = 0; k < z.size(); ++k) {
    if (std::abs(z[k] - base.slab_mid) <= half) {
      base.x.push_back(x[k]);
      base.y.push_back(y[k]);
      base.z.push_back(z[k]);
      base.radius.push_back(radius);
    }
  }
  if (base.size() == 0) throw std::runtime_error("base: the slab holds no grain");
  const double bottom = *std::min_element(base.z.begin(), base.z.end()) - radius;
  for (double& v : base.z) v -= bottom;
  base.thickness = *std::max_element(base.z.begin(), base.z.end()) + radius;
  return base;
}

SettledBed pour_bed(const Scene& scene, const PourProgress& progress) {
  const auto& b = scene.base;
  Rng rng(derive_seed(static_cast<std::uint64_t>(b.seed), 0xba5e));
  std::vector<double> diameters(static_cast<std::size_t>(b.bed_count), b.diameter);
  const double height = column_height(diameters, scene.box, 0.2);
  Placement place;
  if (!place_randomly(diameters, scene.box, 0.0, height, rng, place))
    throw SceneError("base", "base.bed_count", "could not place the pour column without overlap");

  const double radius = 0.5 * b.diameter;
  const double mass = scene.grain_mass(radius);
  Grains g;
  for (std::size_t k = 0; k < diameters.size(); ++k)
    g.add(place.x[k], place.y[k], place.z[k], radius, mass, static_cast<std::int64_t>(k));
  g.n_flowing = g.size();

  Physics physics = physics_from_scene(scene);
  physics.gravity_angle = 0;  // poured under vertical gravity
  physics.motion = BaseMotion{};
  physics.dt = b.pour_dt;
  physics.floor = true;
  Simulation sim(std::move(g), physics);
  sim.setup();

  const double fall_time = std::sqrt(2 * height / std::max(scene.gravity.magnitude, 1e-12));
  const auto chunk = static_cast<std::int64_t>(std::ceil(0.25 / b.pour_dt));
  double max_speed = 0;
  while (true) {
    sim.run(chunk);
    const Grains& s = sim.grains();
    max_speed = 0;
    for (std::size_t k = 0; k < s.size(); ++k)
      max_speed = std::max(max_speed, std::sqrt(s.vx[k] * s.vx[k] + s.vy[k] * s.vy[k] + s.vz[k] * s.vz[k]));
    if (progress) progress(sim.time(), max_speed);
    if (!std::isfinite(max_speed)) throw std::runtime_error("base: the pour became unstable (non-finite speed)");
    if (sim.time() >= fall_time && max_speed < b.rest_speed) break;
    if (sim.time() > b.max_pour_time)
      throw SceneError("base", "base.max_pour_time",
                       "the bed did not come to rest (max speed " + std::to_string(max_speed) + " > base.rest_speed)");
  }
  sim.neighbors().build(sim.grains());  // wraps x, y into the box
  const Grains& s = sim.grains();
  SettledBed bed;
  bed.x.assign(s.x.begin(), s.x.end());
  bed.y.assign(s.y.begin(), s.y.end());
  bed.z.assign(s.z.begin(), s.z.end());
  bed.radius = radius;
  bed.pour_time = sim.time();
  bed.max_speed = max_speed;
  return bed;
}

BumpyBase tile_base(const BumpyBase& tile, const Box& tile_box, std::int64_t tiles) {
  BumpyBase base = tile;
  base.x.clear(), base.y.clear(), base.z.clear(), base.radius.clear();
  for (std::int64_t ty = 0; ty < tiles; ++ty)
    for (std::int64_t tx = 0; tx < tiles; ++tx)
      for (std::size_t k = 0; k < tile.size(); ++k) {
        base.x.push_back(tile.x[k] + static_cast<double>(tx) * tile_box.length);
        base.y.push_back(tile.y[k] + static_cast<double>(ty) * tile_box.width);
        base.z.push_back(tile.z[k]);
        base.radius.push_back(tile.radius[k]);
      }
  return base;
}

BumpyBase build_bumpy_base(const Scene& scene, const PourProgress& progress) {
  // Tiles: the pour on one tile's box, the slab repeated (every tile's bed the same, so the base is
  // periodic on the tile and on the whole box alike).
  Scene tile = scene;
  tile.box.length = scene.box.length / static_cast<double>(scene.base.tiles);
  tile.box.width = scene.box.width / static_cast<double>(scene.base.tiles);
  const SettledBed bed = pour_bed(tile, progress);
  BumpyBase base = slice_bed(bed.x, bed.y, bed.z, bed.radius, scene.base.slab_thickness, scene.base.keep);
  if (scene.base.tiles > 1) base = tile_base(base, tile.box, scene.base.tiles);
  base.bed_count = scene.base.bed_count;
  base.pour_time = bed.pour_time;
  base.max_speed_at_rest = bed.max_speed;
  return base;
}

}  // namespace vibrochute
