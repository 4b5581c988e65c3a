#pragma once
// Largest squared displacement of any grain since reference positions were taken: the rebuild test
// of the neighbour list and of the force loop's near list. A max reduction without early exit,
// which the compiler vectorises (max is exact, so the order does not matter); NaN is skipped.
#include <cstddef>

namespace vibrochute {

inline double max_displacement_sq(const double* __restrict x, const double* __restrict y, const double* __restrict z,
                                  const double* __restrict x0, const double* __restrict y0, const double* __restrict z0,
                                  std::size_t n) {
  double m = 0.0;
  for (std::size_t k = 0; k < n; ++k) {
    const double dx = x[k] - x0[k], dy = y[k] - y0[k], dz = z[k] - z0[k];
    const double d2 = dx * dx + dy * dy + dz * dz;
    m = d2 > m ? d2 : m;
  }
  return m;
}

}  // namespace vibrochute
