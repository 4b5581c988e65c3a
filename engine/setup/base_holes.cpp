#include "setup/base_holes.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <vector>

namespace vibrochute {
namespace {

// The base's centres in x-y, binned into periodic cells at least a grain (and 1 d) across, for
// nearest-grain queries.
class ProjectedBase {
 public:
  ProjectedBase(const BumpyBase& base, const Box& box) : base_(base), box_(box) {
    for (double r : base.radius) reach_ = std::max(reach_, r);
    const double side = std::max(1.0, 2.0 * reach_);
    nx_ = std::max(1, static_cast<int>(box.length / side));
    ny_ = std::max(1, static_cast<int>(box.width / side));
    cells_.resize(static_cast<std::size_t>(nx_ * ny_));
    for (std::size_t k = 0; k < base.size(); ++k)
      cells_[cell(box.wrap_x(base.x[k]), box.wrap_y(base.y[k]))].push_back(k);
  }

  // The widest rod at (x, y): distance to the nearest grain's rim in projection. Cells out to
  // kRings are searched; a hole wider than they reach is reported as that wide.
  double gap(double x, double y) const {
    double best = kRings * std::min(box_.length / nx_, box_.width / ny_) - reach_;
    for_each_near(x, y, [&](double dx, double dy, std::size_t k) {
      best = std::min(best, std::sqrt(dx * dx + dy * dy) - base_.radius[k]);
    });
    return best;
  }

  // The `count` grains whose rims lie nearest (x, y): centre offsets from it (nearest image).
  struct Near {
    double dx, dy, rim;
  };
  std::vector<Near> nearest(double x, double y, std::size_t count) const {
    std::vector<Near> all;
    for_each_near(x, y, [&](double dx, double dy, std::size_t k) {
      all.push_back({dx, dy, std::sqrt(dx * dx + dy * dy) - base_.radius[k]});
    });
    std::sort(all.begin(), all.end(), [](const Near& a, const Near& b) { return a.rim < b.rim; });
    all.resize(std::min(all.size(), count));
    return all;
  }

 private:
  static constexpr int kRings = 3;

  // f(dx, dy, k) for each grain k in the cells around (x, y), (dx, dy) = its centre - (x, y).
  template <class F>
  void for_each_near(double x, double y, F&& f) const {
    const int ix = cell_x(box_.wrap_x(x)), iy = cell_y(box_.wrap_y(y));
    for (int oy = -kRings; oy <= kRings; ++oy)
      for (int ox = -kRings; ox <= kRings; ++ox) {
        const int bx = ((ix + ox) % nx_ + nx_) % nx_, by = ((iy + oy) % ny_ + ny_) % ny_;
        for (std::size_t k : cells_[static_cast<std::size_t>(bx + nx_ * by)]) {
          double dx = base_.x[k] - x, dy = base_.y[k] - y;
          dx -= box_.length * std::round(dx / box_.length);
          dy -= box_.width * std::round(dy / box_.width);
          f(dx, dy, k);
        }
      }
  }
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
    // A widest hole among equal grains is a vertex of their Voronoi diagram: the centre of the
    // circle through the three nearest centres. The search ends near it (it can stall on a ridge),
    // so that centre is taken where it is wider.
    if (const auto n = pb.nearest(x, y, 3); n.size() == 3) {
      const double ax = n[0].dx, ay = n[0].dy, bx = n[1].dx, by = n[1].dy, cx = n[2].dx, cy = n[2].dy;
      const double d = 2 * (ax * (by - cy) + bx * (cy - ay) + cx * (ay - by));
      if (std::abs(d) > 1e-12) {
        const double a2 = ax * ax + ay * ay, b2 = bx * bx + by * by, c2 = cx * cx + cy * cy;
        const double ux = (a2 * (by - cy) + b2 * (cy - ay) + c2 * (ay - by)) / d;
        const double uy = (a2 * (cx - bx) + b2 * (ax - cx) + c2 * (bx - ax)) / d;
        if (std::hypot(ux, uy) < h) {
          const double t = pb.gap(x + ux, y + uy);
          if (t > g) x += ux, y += uy, g = t;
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
