#pragma once
// The power of the contacts' dissipative forces, for the energy ledger (sim/energy_ledger.hpp).
#include <cstddef>
#include <cstdint>

#include "contact/contact_batch.hpp"
#include "contact/contact_selection.hpp"
#include "core/grains.hpp"
#include "core/scalar_loops.hpp"

namespace vibrochute {

// Power of the dissipative contact forces at the current velocities.
struct ContactPower {
  double normal_damping = 0;  // sum over contacts of F_damp . (v_i - v_j)  (<= 0)
  double tangential = 0;      // sum of F_t . (v_i - v_j) + torques . spins: the power of friction
};

// The power of the contacts' normal damping and tangential forces, kept by the last Ledger call of
// either force loop (pair_forces.hpp), at the grains' current velocities and spins. The energy
// ledger calls it after the step's second half kick: velocity Verlet changes a grain's kinetic
// energy over a step by exactly the trapezoid of F^n . v^n at the full-step velocities (plus a
// telescoping dt^2 |F|^2 / 8m term), so these are the velocities at which a force's work is what
// the integrator does with it. A base grain moves at the base velocity (its vx, vy, vz), so the work
// the base does through the contact is not part of either power (sim/energy_ledger.hpp).
template <class Tangential>
VIBROCHUTE_SCALAR ContactPower contact_power(const Grains& g, ContactWorkspace& ws) {
  ContactBatch& b = ws.batch;
  const std::size_t m = ws.count;
  b.reserve_power(m);
  {
    // Per contact, into two arrays: independent iterations with gathered loads, which vectorise.
    const detail::BatchView c(b);
    const double* __restrict vx = g.vx.data();
    const double* __restrict vy = g.vy.data();
    const double* __restrict vz = g.vz.data();
    const double* __restrict wx = g.wx.data();
    const double* __restrict wy = g.wy.data();
    const double* __restrict wz = g.wz.data();
    const double* __restrict rad = g.radius.data();
    double* __restrict pd = b.power_damping.data();
    double* __restrict pt = b.power_tangential.data();
#pragma GCC ivdep
    for (std::size_t k = 0; k < m; ++k) {
      const std::uint32_t i = c.gi[k], j = c.gj[k];
      const double vrx = vx[i] - vx[j], vry = vy[i] - vy[j], vrz = vz[i] - vz[j];
      pd[k] = c.damp[k] * (c.dx[k] * vrx + c.dy[k] * vry + c.dz[k] * vrz);
      if constexpr (Tangential::has_force) {
        // Force f_t on i, -f_t on j; torques -R_i l and -R_j l (detail::accumulate_side).
        const double ri = rad[i], rj = rad[j];
        const double wsx = ri * wx[i] + rj * wx[j], wsy = ri * wy[i] + rj * wy[j], wsz = ri * wz[i] + rj * wz[j];
        pt[k] = c.ftx[k] * vrx + c.fty[k] * vry + c.ftz[k] * vrz - (c.lx[k] * wsx + c.ly[k] * wsy + c.lz[k] * wsz);
      }
    }
  }
  // Four partial sums, so the additions do not wait on each other (a fixed order: deterministic).
  double d[4] = {0, 0, 0, 0}, t[4] = {0, 0, 0, 0};
  const std::size_t m4 = m - m % 4;
  for (std::size_t k = 0; k < m4; k += 4)
    for (int u = 0; u < 4; ++u) {
      d[u] += b.power_damping[k + u];
      if constexpr (Tangential::has_force) t[u] += b.power_tangential[k + u];
    }
  for (std::size_t k = m4; k < m; ++k) {
    d[k - m4] += b.power_damping[k];
    if constexpr (Tangential::has_force) t[k - m4] += b.power_tangential[k];
  }
  return ContactPower{(d[0] + d[1]) + (d[2] + d[3]), (t[0] + t[1]) + (t[2] + t[3])};
}

}  // namespace vibrochute
