#pragma once
// Velocity Verlet for the flowing grains, in the order of LAMMPS fix nve/sphere:
//   initial: v += dt/2 F/m, x += dt v, w += dt/2 T/I;   (forces)   final: v += dt/2 F/m, w += dt/2 T/I.
// I = 0.4 m r^2 (solid sphere). Base grains (slots >= n_flowing) are never integrated.
#include <algorithm>
#include <cstdint>
#include <type_traits>
#include <vector>

#include "core/grains.hpp"

namespace vibrochute {

// dt/2 / m and dt/2 / I per flowing grain, computed once with the same operations nve/sphere
// performs every step (dtf / m; dtf / 0.4 / (r^2 m)), so caching them changes no bit.
struct IntegrationFactors {
  Column half_dt_over_mass, half_dt_over_inertia;
  IntegrationFactors() = default;
  IntegrationFactors(const Grains& g, double dt) { assign(g, dt); }
  // In place: a refresh after a renumbering rebuild (run.reorder) allocates nothing.
  void assign(const Grains& g, double dt) {
    half_dt_over_mass.resize(g.n_flowing);
    half_dt_over_inertia.resize(g.n_flowing);
    const double dtf = 0.5 * dt, dtirot = dtf / 0.4;
    for (std::size_t i = 0; i < g.n_flowing; ++i) {
      half_dt_over_mass[i] = dtf / g.mass[i];
      half_dt_over_inertia[i] = dtirot / (g.radius[i] * g.radius[i] * g.mass[i]);
    }
  }
};

namespace detail {
// The loops as functions of restrict-qualified arguments, so the compiler vectorises them without
// aliasing checks (restrict on locals is lost when the caller is inlined). Each is one pass over the
// grains' arrays: at the paper's scene they do not fit in L1, so every separate pass (a kick of v,
// one of w, a drift per axis, zeroing the forces) streamed them from L2 again.
// v += h f, w += h_I T, x += dt v, then f = T = 0, for n grains; with Watch, returns how many end
// further than sqrt(limit_sq) from (x0, y0, z0) (the count any_displaced_beyond would make). With
// FinishLast, the last step's end runs first in the same pass: f += m g, v += h f, w += h_I T (what
// weigh_kick does), so two kicks by the same f, rounded each, as two passes would make them.
template <bool Rotation, bool Watch = false, bool FinishLast = false>
std::size_t kick_drift_zero(double* __restrict x, double* __restrict y, double* __restrict z, double* __restrict vx,
                            double* __restrict vy, double* __restrict vz, double* __restrict wx, double* __restrict wy,
                            double* __restrict wz, double* __restrict fx, double* __restrict fy, double* __restrict fz,
                            double* __restrict tx, double* __restrict ty, double* __restrict tz,
                            const double* __restrict hm, const double* __restrict hi, double dt, std::size_t n,
                            const double* __restrict x0 = nullptr, const double* __restrict y0 = nullptr,
                            const double* __restrict z0 = nullptr, double limit_sq = 0.0,
                            const double* __restrict m = nullptr, double gx = 0.0, double gz = 0.0) {
  std::size_t beyond = 0;
  for (std::size_t i = 0; i < n; ++i) {
    double ax = fx[i], ay = fy[i], az = fz[i];
    double qx = vx[i], qy = vy[i], qz = vz[i];
    if constexpr (FinishLast) {
      ax += m[i] * gx, az += m[i] * gz;
      qx += hm[i] * ax, qy += hm[i] * ay, qz += hm[i] * az;
    }
    const double ux = qx + hm[i] * ax, uy = qy + hm[i] * ay, uz = qz + hm[i] * az;
    vx[i] = ux, vy[i] = uy, vz[i] = uz;
    const double px = x[i] + dt * ux, py = y[i] + dt * uy, pz = z[i] + dt * uz;
    x[i] = px, y[i] = py, z[i] = pz;
    if constexpr (Rotation) {
      double ox = wx[i], oy = wy[i], oz = wz[i];
      if constexpr (FinishLast) ox += hi[i] * tx[i], oy += hi[i] * ty[i], oz += hi[i] * tz[i];
      wx[i] = ox + hi[i] * tx[i], wy[i] = oy + hi[i] * ty[i], wz[i] = oz + hi[i] * tz[i];
    }
    fx[i] = fy[i] = fz[i] = tx[i] = ty[i] = tz[i] = 0.0;
    if constexpr (Watch) {
      const double dx = px - x0[i], dy = py - y0[i], dz = pz - z0[i];
      beyond += dx * dx + dy * dy + dz * dz > limit_sq ? 1 : 0;
    }
  }
  return beyond;
}
// f += m g (g along x and z, when Weight), then v += h f, w += h_I T, for n grains.
template <bool Rotation, bool Weight>
void weigh_kick(double* __restrict vx, double* __restrict vy, double* __restrict vz, double* __restrict wx,
                double* __restrict wy, double* __restrict wz, double* __restrict fx, const double* __restrict fy,
                double* __restrict fz, const double* __restrict tx, const double* __restrict ty,
                const double* __restrict tz, const double* __restrict hm, const double* __restrict hi,
                const double* __restrict m, double gx, double gz, std::size_t n) {
  for (std::size_t i = 0; i < n; ++i) {
    double ax = fx[i], az = fz[i];
    if constexpr (Weight) ax += m[i] * gx, az += m[i] * gz, fx[i] = ax, fz[i] = az;
    vx[i] += hm[i] * ax, vy[i] += hm[i] * fy[i], vz[i] += hm[i] * az;
    if constexpr (Rotation) wx[i] += hi[i] * tx[i], wy[i] += hi[i] * ty[i], wz[i] += hi[i] * tz[i];
  }
}
}  // namespace detail

// The loops below take a range of slots [b, e) (clipped to the flowing grains for the updates), so
// a team can share them: each grain's update is independent of every other's, so updating grain by
// grain gives the same numbers as nve/sphere's loop by loop.

// Reference positions (slot-indexed, every slot) the drift measures the grains it moves against,
// so that a rebuild test needs no pass of its own over the positions.
struct DriftWatch {
  const double *x0, *y0, *z0;
  double limit_sq;
};

// The first half of a step: v += dt/2 F/m, x += dt v and, with rotation, w += dt/2 T/I; then the
// forces and torques of slots [b, e) (base grains too) are zeroed for the force loop: they are not
// needed again this step. With a watch, returns how many flowing grains of [b, e) end further than
// sqrt(watch->limit_sq) from its positions (base grains are not moved here: not counted). With
// FinishLast, the last step's weight m (gx, 0, gz) and second half kick (final_integrate<Rotation,
// true>), deferred to here, run first in the same pass (sim/simulation.cpp: one pass fewer a step).
template <bool Rotation, bool FinishLast = false>
std::size_t initial_integrate(Grains& g, const IntegrationFactors& k, double dt, std::size_t b = 0,
                              std::size_t e = SIZE_MAX, const DriftWatch* watch = nullptr, double gx = 0.0,
                              double gz = 0.0) {
  e = std::min(e, g.size());
  const std::size_t f = std::min(e, g.n_flowing);
  std::size_t beyond = 0;
  if (b < f) {
    const auto drift = [&]<bool Watch>(std::bool_constant<Watch>) {
      const DriftWatch w = Watch ? *watch : DriftWatch{};
      return detail::kick_drift_zero<Rotation, Watch, FinishLast>(
          g.x.data() + b, g.y.data() + b, g.z.data() + b, g.vx.data() + b, g.vy.data() + b, g.vz.data() + b,
          g.wx.data() + b, g.wy.data() + b, g.wz.data() + b, g.fx.data() + b, g.fy.data() + b, g.fz.data() + b,
          g.tx.data() + b, g.ty.data() + b, g.tz.data() + b, k.half_dt_over_mass.data() + b,
          k.half_dt_over_inertia.data() + b, dt, f - b, Watch ? w.x0 + b : nullptr, Watch ? w.y0 + b : nullptr,
          Watch ? w.z0 + b : nullptr, w.limit_sq, g.mass.data() + b, gx, gz);
    };
    beyond = watch ? drift(std::true_type{}) : drift(std::false_type{});
  }
  g.zero_forces(std::max(b, f), e);
  return beyond;
}

// The second half kick: v += dt/2 F/m and, with rotation, w += dt/2 T/I; with Weight, the weight
// m (gx, 0, gz) is first added to F (fix gravity) in the same pass.
template <bool Rotation, bool Weight = false>
void final_integrate(Grains& g, const IntegrationFactors& k, std::size_t b = 0, std::size_t e = SIZE_MAX,
                     double gx = 0.0, double gz = 0.0) {
  e = std::min(e, g.n_flowing);
  if (b >= e) return;
  detail::weigh_kick<Rotation, Weight>(
      g.vx.data() + b, g.vy.data() + b, g.vz.data() + b, g.wx.data() + b, g.wy.data() + b, g.wz.data() + b,
      g.fx.data() + b, g.fy.data() + b, g.fz.data() + b, g.tx.data() + b, g.ty.data() + b, g.tz.data() + b,
      k.half_dt_over_mass.data() + b, k.half_dt_over_inertia.data() + b, g.mass.data() + b, gx, gz, e - b);
}

}  // namespace vibrochute
