#include "setup/random_packing.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <unordered_map>

namespace vibrochute {

double column_height(const std::vector<double>& diameters, const Box& box, double phi) {
  double volume = 0;
  for (double d : diameters) volume += std::numbers::pi / 6.0 * d * d * d;
  return volume / (phi * box.area());
}

bool place_randomly(const std::vector<double>& diameters, const Box& box, double z_lo, double z_hi, Rng& rng,
                    Placement& out, int max_tries) {
  double dmax = 0;
  for (double d : diameters) dmax = std::max(dmax, d);
  // Spatial hash of placed spheres; cell size = largest diameter, so overlaps lie in the 27 cells.
  const int nx = std::max(1, static_cast<int>(box.length / dmax));
  const int ny = std::max(1, static_cast<int>(box.width / dmax));
  const double cx = box.length / nx, cy = box.width / ny;
  auto key = [&](int ix, int iy, long iz) { return (iz * ny + iy) * static_cast<long>(nx) + ix; };
  std::unordered_map<long, std::vector<std::size_t>> cells;
  out.x.clear();
  out.y.clear();
  out.z.clear();
  for (std::size_t k = 0; k < diameters.size(); ++k) {
    const double r = 0.5 * diameters[k];
    if (z_hi - z_lo < 2 * r) return false;
    bool placed = false;
    for (int t = 0; t < max_tries && !placed; ++t) {
      const double px = rng.uniform(0, box.length), py = rng.uniform(0, box.width);
      const double pz = rng.uniform(z_lo + r, z_hi - r);
      const int ix = std::min(nx - 1, static_cast<int>(px / cx)), iy = std::min(ny - 1, static_cast<int>(py / cy));
      const long iz = static_cast<long>(std::floor((pz - z_lo) / dmax));
      bool clear = true;
      for (int oz = -1; oz <= 1 && clear; ++oz)
        for (int oy = -1; oy <= 1 && clear; ++oy)
          for (int ox = -1; ox <= 1 && clear; ++ox) {
            const int jx = (ix + ox + nx) % nx, jy = (iy + oy + ny) % ny;
            auto it = cells.find(key(jx, jy, iz + oz));
            if (it == cells.end()) continue;
            for (std::size_t q : it->second) {
              double dx = px - out.x[q], dy = py - out.y[q];
              dx -= box.length * std::round(dx / box.length);
              dy -= box.width * std::round(dy / box.width);
              const double dz = pz - out.z[q];
              const double rs = r + 0.5 * diameters[q];
              if (dx * dx + dy * dy + dz * dz < rs * rs) {
                clear = false;
                break;
              }
            }
          }
      if (!clear) continue;
      cells[key(ix, iy, iz)].push_back(k);
      out.x.push_back(px);
      out.y.push_back(py);
      out.z.push_back(pz);
      placed = true;
    }
    if (!placed) return false;
  }
  return true;
}

}  // namespace vibrochute
