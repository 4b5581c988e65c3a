#pragma once
// Velocity Verlet for the flowing grains, in the order of LAMMPS fix nve/sphere:
//   initial: v += dt/2 F/m, x += dt v, w += dt/2 T/I;   (forces)   final: v += dt/2 F/m, w += dt/2 T/I.
// I = 0.4 m r^2 (solid sphere). Base grains (slots >= n_flowing) are never integrated.
#include "core/grains.hpp"

#include <vector>

namespace vibrochute {

// dt/2 / m and dt/2 / I per flowing grain, computed once with the same operations nve/sphere
// performs every step (dtf / m; dtf / 0.4 / (r^2 m)), so caching them changes no bit.
struct IntegrationFactors {
  std::vector<double> half_dt_over_mass, half_dt_over_inertia;
  IntegrationFactors() = default;
  IntegrationFactors(const Grains& g, double dt) : half_dt_over_mass(g.n_flowing), half_dt_over_inertia(g.n_flowing) {
    const double dtf = 0.5 * dt, dtirot = dtf / 0.4;
    for (std::size_t i = 0; i < g.n_flowing; ++i) {
      half_dt_over_mass[i] = dtf / g.mass[i];
      half_dt_over_inertia[i] = dtirot / (g.radius[i] * g.radius[i] * g.mass[i]);
    }
  }
};

// Half kick: v += dt/2 F/m and, with rotation, w += dt/2 T/I.
template <bool Rotation>
void half_kick(Grains& g, const IntegrationFactors& k) {
  const double* __restrict hm = k.half_dt_over_mass.data();
  const std::size_t n = g.n_flowing;
  double* __restrict vx = g.vx.data();
  double* __restrict vy = g.vy.data();
  double* __restrict vz = g.vz.data();
  const double* __restrict fx = g.fx.data();
  const double* __restrict fy = g.fy.data();
  const double* __restrict fz = g.fz.data();
  for (std::size_t i = 0; i < n; ++i) {
    vx[i] += hm[i] * fx[i];
    vy[i] += hm[i] * fy[i];
    vz[i] += hm[i] * fz[i];
  }
  if constexpr (Rotation) {
    const double* __restrict hi = k.half_dt_over_inertia.data();
    double* __restrict wx = g.wx.data();
    double* __restrict wy = g.wy.data();
    double* __restrict wz = g.wz.data();
    const double* __restrict tx = g.tx.data();
    const double* __restrict ty = g.ty.data();
    const double* __restrict tz = g.tz.data();
    for (std::size_t i = 0; i < n; ++i) {
      wx[i] += hi[i] * tx[i];
      wy[i] += hi[i] * ty[i];
      wz[i] += hi[i] * tz[i];
    }
  }
}

// Each grain's updates are independent, so kicking all grains and then drifting them gives the
// same numbers as nve/sphere's per-grain order.
template <bool Rotation>
void initial_integrate(Grains& g, const IntegrationFactors& k, double dt) {
  half_kick<Rotation>(g, k);
  const std::size_t n = g.n_flowing;
  for (std::size_t i = 0; i < n; ++i) {
    g.x[i] += dt * g.vx[i];
    g.y[i] += dt * g.vy[i];
    g.z[i] += dt * g.vz[i];
  }
}

template <bool Rotation>
void final_integrate(Grains& g, const IntegrationFactors& k) {
  half_kick<Rotation>(g, k);
}

}  // namespace vibrochute
