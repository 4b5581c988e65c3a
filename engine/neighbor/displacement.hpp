#pragma once
// Whether any grain has moved further than a limit since reference positions were taken: the
// rebuild test of the neighbour list and of the force loop's near list. A count of the grains
// beyond the limit, without early exit, so the compiler vectorises it (a max reduction over
// doubles it does not: measured scalar, ~1 us a call at 1104 grains). NaN compares false: skipped,
// the run guards stop a non-finite state.
#include <algorithm>
#include <cstddef>

namespace vibrochute {

inline bool any_displaced_beyond(const double* __restrict x, const double* __restrict y, const double* __restrict z,
                                 const double* __restrict x0, const double* __restrict y0, const double* __restrict z0,
                                 std::size_t n, double limit_sq) {
  std::size_t beyond = 0;
  for (std::size_t k = 0; k < n; ++k) {
    const double dx = x[k] - x0[k], dy = y[k] - y0[k], dz = z[k] - z0[k];
    beyond += dx * dx + dy * dy + dz * dz > limit_sq ? 1 : 0;
  }
  return beyond != 0;
}

// The largest squared distance between two sets of positions of the same grains (0 for none): a
// max reduction, for what runs once in many steps (NaN skipped, as above).
inline double largest_offset_sq(const double* __restrict x, const double* __restrict y, const double* __restrict z,
                                const double* __restrict x0, const double* __restrict y0, const double* __restrict z0,
                                std::size_t n) {
  double largest = 0.0;
  for (std::size_t k = 0; k < n; ++k) {
    const double dx = x[k] - x0[k], dy = y[k] - y0[k], dz = z[k] - z0[k];
    largest = std::max(largest, dx * dx + dy * dy + dz * dz);
  }
  return largest;
}

}  // namespace vibrochute
