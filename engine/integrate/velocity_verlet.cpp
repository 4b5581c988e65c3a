#include "integrate/velocity_verlet.hpp"

namespace vibrochute::detail {

void kick3(double* __restrict vx, double* __restrict vy, double* __restrict vz, const double* __restrict fx,
           const double* __restrict fy, const double* __restrict fz, const double* __restrict h, std::size_t n) {
  for (std::size_t i = 0; i < n; ++i) {
    vx[i] += h[i] * fx[i];
    vy[i] += h[i] * fy[i];
    vz[i] += h[i] * fz[i];
  }
}

void drift(double* __restrict x, const double* __restrict v, double dt, std::size_t n) {
  for (std::size_t i = 0; i < n; ++i) x[i] += dt * v[i];
}

}  // namespace vibrochute::detail
