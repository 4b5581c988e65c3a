#pragma once
// The bumpy base, built by the paper's procedure (Sec. II): monodisperse grains poured under
// gravity into the periodic L x W box onto a flat floor, settled to rest, and the grains lying
// within a slab of thickness t_b around the bed's mid-plane kept, shifted so that the plane
// tangent to their bottoms is z = 0.
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "scene/scene.hpp"

namespace vibrochute {

struct BumpyBase {
  std::vector<double> x, y, z, radius;  // z at rest (z_b = 0)
  double thickness = 0;                 // top of the highest grain above z = 0
  double slab_mid = 0;                  // bed mid-plane (median of centre heights) in the pour frame
  std::int64_t bed_count = 0;
  double pour_time = 0;  // simulated time until the bed was at rest
  double max_speed_at_rest = 0;
  std::string keep;

  std::size_t size() const { return x.size(); }
};

// A settled bed of monodisperse grains (centres), before the slab is cut from it.
struct SettledBed {
  std::vector<double> x, y, z;
  double radius = 0.0;  // base.diameter / 2
  double pour_time = 0, max_speed = 0;
};

// Progress callback: simulated time of the pour so far.
using PourProgress = std::function<void(double t, double max_speed)>;

// Pours, settles and slices (on one tile's box when base.tiles > 1, then repeated). Rest criterion: every grain slower
// than base.rest_speed, checked every 0.25 time units once the column has had time to fall (t >= sqrt(2 h / g)). Same
// scene, same base.
BumpyBase build_bumpy_base(const Scene& scene, const PourProgress& progress = {});
SettledBed pour_bed(const Scene& scene, const PourProgress& progress = {});

// The base repeated tiles x tiles times over a box tiles times the tile's in x and y.
BumpyBase tile_base(const BumpyBase& tile, const Box& tile_box, std::int64_t tiles);

// Keeps the grains of a settled bed that the slab rule selects, shifted to z = 0 at the bottom.
BumpyBase slice_bed(const std::vector<double>& x, const std::vector<double>& y, const std::vector<double>& z,
                    double radius, double slab_thickness, const std::string& keep);

}  // namespace vibrochute
