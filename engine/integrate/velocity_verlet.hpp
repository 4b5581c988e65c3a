#pragma once
// Velocity Verlet for the flowing grains, in the order of LAMMPS fix nve/sphere:
//   initial: v += dt/2 F/m, x += dt v, w += dt/2 T/I;   (forces)   final: v += dt/2 F/m, w += dt/2 T/I.
// I = 0.4 m r^2 (solid sphere). Base grains (slots >= n_flowing) are never integrated.
#include <algorithm>
#include <cstdint>
#include <vector>

#include "core/grains.hpp"

namespace vibrochute {

// dt/2 / m and dt/2 / I per flowing grain, computed once with the same operations nve/sphere
// performs every step (dtf / m; dtf / 0.4 / (r^2 m)), so caching them changes no bit.
struct IntegrationFactors {
  std::vector<double> half_dt_over_mass, half_dt_over_inertia;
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
// aliasing checks (restrict on locals is lost when the caller is inlined).
// v += h f for the three components in one pass (one read of h instead of three).
void kick3(double* __restrict vx, double* __restrict vy, double* __restrict vz, const double* __restrict fx,
           const double* __restrict fy, const double* __restrict fz, const double* __restrict h, std::size_t n);
void drift(double* __restrict x, const double* __restrict v, double dt, std::size_t n);
}  // namespace detail

// The loops below take a range of slots [b, e) (clipped to the flowing grains), so a team can share
// them: each grain's update is independent of every other's.
// Half kick: v += dt/2 F/m and, with rotation, w += dt/2 T/I.
template <bool Rotation>
void half_kick(Grains& g, const IntegrationFactors& k, std::size_t b = 0, std::size_t e = SIZE_MAX) {
  e = std::min(e, g.n_flowing);
  if (b >= e) return;
  const std::size_t n = e - b;
  const double* hm = k.half_dt_over_mass.data() + b;
  detail::kick3(g.vx.data() + b, g.vy.data() + b, g.vz.data() + b, g.fx.data() + b, g.fy.data() + b, g.fz.data() + b,
                hm, n);
  if constexpr (Rotation) {
    const double* hi = k.half_dt_over_inertia.data() + b;
    detail::kick3(g.wx.data() + b, g.wy.data() + b, g.wz.data() + b, g.tx.data() + b, g.ty.data() + b, g.tz.data() + b,
                  hi, n);
  }
}

// Each grain's updates are independent, so kicking all grains and then drifting them gives the
// same numbers as nve/sphere's per-grain order.
template <bool Rotation>
void initial_integrate(Grains& g, const IntegrationFactors& k, double dt, std::size_t b = 0, std::size_t e = SIZE_MAX) {
  half_kick<Rotation>(g, k, b, e);
  e = std::min(e, g.n_flowing);
  if (b >= e) return;
  const std::size_t n = e - b;
  detail::drift(g.x.data() + b, g.vx.data() + b, dt, n);
  detail::drift(g.y.data() + b, g.vy.data() + b, dt, n);
  detail::drift(g.z.data() + b, g.vz.data() + b, dt, n);
}

template <bool Rotation>
void final_integrate(Grains& g, const IntegrationFactors& k, std::size_t b = 0, std::size_t e = SIZE_MAX) {
  half_kick<Rotation>(g, k, b, e);
}

}  // namespace vibrochute
