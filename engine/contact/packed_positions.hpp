#pragma once
// The grains' positions and radii packed per grain (x, y, z, r: 32 bytes, one aligned vector load),
// for the near-pair test (near_test.cpp): a pair then reads two records, where the columns cost six
// scattered loads and, in a big scene, up to four cache lines a grain. Packed from the columns at
// the start of a force evaluation; the columns stay the grains' state.
#include <vector>

#include "core/cache_aligned.hpp"
#include "core/grains.hpp"

namespace vibrochute {

struct alignas(32) PackedPosition {
  double x, y, z, r;
};
using PackedPositions = std::vector<PackedPosition, CacheAligned<PackedPosition>>;

// Slots [b, e) into out (which holds them).
inline void pack_positions(const Grains& g, PackedPosition* __restrict out, std::size_t b, std::size_t e) {
  const double *x = g.x.data(), *y = g.y.data(), *z = g.z.data(), *r = g.radius.data();
  for (std::size_t i = b; i < e; ++i) out[i] = PackedPosition{x[i], y[i], z[i], r[i]};
}

inline void pack_positions(const Grains& g, PackedPositions& out) {
  out.resize(g.size());
  pack_positions(g, out.data(), 0, g.size());
}

}  // namespace vibrochute
