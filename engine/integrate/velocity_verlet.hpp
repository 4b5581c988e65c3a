#pragma once
// Velocity Verlet for the flowing grains, in the order of LAMMPS fix nve/sphere:
//   initial: v += dt/2 F/m, x += dt v, w += dt/2 T/I;   (forces)   final: v += dt/2 F/m, w += dt/2 T/I.
// I = 0.4 m r^2 (solid sphere). Base grains (slots >= n_flowing) are never integrated.
#include "core/grains.hpp"

namespace vibrochute {

template <bool Rotation>
void initial_integrate(Grains& g, double dt) {
  const double dtf = 0.5 * dt;
  const double dtirot = dtf / 0.4;
  for (std::size_t i = 0; i < g.n_flowing; ++i) {
    const double dtfm = dtf / g.mass[i];
    g.vx[i] += dtfm * g.fx[i];
    g.vy[i] += dtfm * g.fy[i];
    g.vz[i] += dtfm * g.fz[i];
    g.x[i] += dt * g.vx[i];
    g.y[i] += dt * g.vy[i];
    g.z[i] += dt * g.vz[i];
    if constexpr (Rotation) {
      const double dtir = dtirot / (g.radius[i] * g.radius[i] * g.mass[i]);
      g.wx[i] += dtir * g.tx[i];
      g.wy[i] += dtir * g.ty[i];
      g.wz[i] += dtir * g.tz[i];
    }
  }
}

template <bool Rotation>
void final_integrate(Grains& g, double dt) {
  const double dtf = 0.5 * dt;
  const double dtirot = dtf / 0.4;
  for (std::size_t i = 0; i < g.n_flowing; ++i) {
    const double dtfm = dtf / g.mass[i];
    g.vx[i] += dtfm * g.fx[i];
    g.vy[i] += dtfm * g.fy[i];
    g.vz[i] += dtfm * g.fz[i];
    if constexpr (Rotation) {
      const double dtir = dtirot / (g.radius[i] * g.radius[i] * g.mass[i]);
      g.wx[i] += dtir * g.tx[i];
      g.wy[i] += dtir * g.ty[i];
      g.wz[i] += dtir * g.tz[i];
    }
  }
}

}  // namespace vibrochute
