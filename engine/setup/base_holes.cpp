#include "setup/base_holes.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <vector>

namespace vibrochute {
namespace {

// The base's centres in x-y, binned into periodic cells of about 1 d, for nearest-grain queries.
class ProjectedBase {
 public:
  ProjectedBase(const BumpyBase& base, const Box& box) : base_(base), box_(box) {
    nx_ = std::max(1, static_cast<int>(box.length));
    ny_ = std::max(1, static_cast<int>(box.width));
    cells_.resize(static_cast<std::size_t>(nx_ * ny_));
    for (std::size_t k = 0; k < base.size(); ++k)
      cells_[cell(box.wrap_x(base.x[k]), box.wrap_y(base.y[k]))].push_back(k);
    reach_ = 0;
    for (double r : base.radius) reach_ = std::max(reach_, r);
  }

  // The widest rod at (x, y): distance to the nearest grain's rim in projection. Cells out to
  // `rings` are searched; a hole wider than they reach is reported as that wide.
  double gap(double x, double y) const {
    const double cx = box_.length / nx_, cy = box_.width / ny_;
    const int rings = 3;
    double best = rings * std::min(cx, cy) - reach_;
    const int ix = cell_x(box_.wrap_x(x)), iy = cell_y(box_.wrap_y(y));
    for (int oy = -rings; oy <= rings; ++oy)
      for (int ox = -rings; ox <= rings; ++ox) {
        const int bx = ((ix + ox) % nx_ + nx_) % nx_, by = ((iy + oy) % ny_ + ny_) % ny_;
        for (std::size_t k : cells_[static_cast<std::size_t>(bx + nx_ * by)]) {
          double dx = x - base_.x[k], dy = y - base_.y[k];
          dx -= box_.length * std::round(dx / box_.length);
          dy -= box_.width * std::round(dy / box_.width);
          best = std::min(best, std::sqrt(dx * dx + dy * dy) - base_.radius[k]);
        }
      }
    return best;
  }

 private:
  int cell_x(double x) const { return std::min(nx_ - 1, static_cast<int>(x / box_.length * nx_)); }
  int cell_y(double y) const { return std::min(ny_ - 1, static_cast<int>(y / box_.width * ny_)); }
  std::size_t cell(double x, double y) const { return static_cast<std::size_t>(cell_x(x) + nx_ * cell_y(y)); }

  const BumpyBase& base_;
  Box box_;
  int nx_ = 1, ny_ = 1;
  double reach_ = 0;
  std::vector<std::vector<std::size_t>> cells_;
};

}  // namespace

BaseHole largest_vertical_hole(const BumpyBase& base, const Box& box) {
  if (base.size() == 0) return {std::max(box.length, box.width), 0.5 * box.length, 0.5 * box.width};
  const ProjectedBase pb(base, box);
  const double h = 0.1;
  struct Probe {
    double gap, x, y;
  };
  std::vector<Probe> probes;
  const int mx = static_cast<int>(std::ceil(box.length / h)), my = static_cast<int>(std::ceil(box.width / h));
  double widest = -std::numeric_limits<double>::infinity();
  for (int j = 0; j < my; ++j)
    for (int i = 0; i < mx; ++i) {
      const double x = (i + 0.5) * box.length / mx, y = (j + 0.5) * box.width / my;
      const double g = pb.gap(x, y);
      probes.push_back({g, x, y});
      widest = std::max(widest, g);
    }
  // The true widest rod stands within h/sqrt(2) of some probe, whose gap is at most that much less.
  BaseHole best{widest, 0, 0};
  for (const Probe& p : probes) {
    if (p.gap < widest - h) continue;
    double x = p.x, y = p.y, g = p.gap;
    for (double s = 0.5 * h; s > 1e-4; s *= 0.5) {
      bool moved = true;
      while (moved) {
        moved = false;
        for (const auto& [ux, uy] : {std::pair{1.0, 0.0},
                                     {-1.0, 0.0},
                                     {0.0, 1.0},
                                     {0.0, -1.0},
                                     {0.7071, 0.7071},
                                     {-0.7071, 0.7071},
                                     {0.7071, -0.7071},
                                     {-0.7071, -0.7071}}) {
          const double t = pb.gap(x + s * ux, y + s * uy);
          if (t > g) {
            x += s * ux, y += s * uy, g = t, moved = true;
            break;
          }
        }
      }
    }
    if (g >= best.radius) best = {g, box.wrap_x(x), box.wrap_y(y)};
  }
  return best;
}

void require_base_holds_grains(const Scene& scene, const BumpyBase& base) {
  const double smallest = 0.5 * scene.grains.diameter * (1.0 - scene.grains.polydispersity);
  const BaseHole hole = largest_vertical_hole(base, scene.box);
  if (hole.radius < smallest) return;
  char reason[512];
  std::snprintf(
      reason, sizeof reason,
      "the base (%zu grains) has a hole of radius %.3f d at x = %.2f, y = %.2f: a flowing grain of "
      "radius %.3f d (the smallest grains.diameter and grains.polydispersity make) falls straight through it; "
      "thicken the slab (base.slab_thickness), pour another base (base.seed), or repeat a base without holes "
      "(base.tiles)",
      base.size(), hole.radius, hole.x, hole.y, smallest);
  throw SceneError(scene.base.file.empty() ? "base" : scene.base.file, "base.slab_thickness", reason);
}

}  // namespace vibrochute
