#pragma once
// The force loop over the candidate pairs, written once and instantiated per law combination.
#include <algorithm>
#include <cmath>
#include <cstddef>

#include "contact/contact_laws.hpp"
#include "core/grains.hpp"
#include "neighbor/pair_list.hpp"

namespace vibrochute {

struct ContactStats {
  double max_overlap = 0;     // largest overlap, units of d
  std::size_t contacts = 0;   // pairs in contact
};

// Adds contact forces and torques of every touching pair to the grains. With update_history false
// (the set-up force evaluation before the first step, as LAMMPS does) springs are read, not advanced.
template <class Normal, class Tangential>
ContactStats add_pair_forces(Grains& g, PairList& pl, const ContactParams& c, double dt, bool update_history) {
  ContactStats stats;
  double* __restrict fx = g.fx.data();
  double* __restrict fy = g.fy.data();
  double* __restrict fz = g.fz.data();
  double* __restrict tx = g.tx.data();
  double* __restrict ty = g.ty.data();
  double* __restrict tz = g.tz.data();
  const double* x = g.x.data();
  const double* y = g.y.data();
  const double* z = g.z.data();
  const double* rad = g.radius.data();
  const double* pim = g.pair_inv_mass.data();
  const std::size_t n = pl.size();
  for (std::size_t p = 0; p < n; ++p) {
    const std::uint32_t i = pl.i[p], j = pl.j[p];
    const double dx = x[i] - x[j] + pl.sx[p];
    const double dy = y[i] - y[j] + pl.sy[p];
    const double dz = z[i] - z[j];
    const double rsq = dx * dx + dy * dy + dz * dz;
    const double radsum = rad[i] + rad[j];
    if (rsq >= radsum * radsum) {
      if constexpr (Tangential::has_force) pl.hx[p] = pl.hy[p] = pl.hz[p] = 0.0;
      continue;
    }
    const double r = std::sqrt(rsq);
    const double rinv = 1.0 / r;
    const double rsqinv = 1.0 / rsq;
    const double overlap = radsum - r;
    ++stats.contacts;
    stats.max_overlap = std::max(stats.max_overlap, overlap);

    const double vrx = g.vx[i] - g.vx[j], vry = g.vy[i] - g.vy[j], vrz = g.vz[i] - g.vz[j];
    const double vnnr = vrx * dx + vry * dy + vrz * dz;  // r (v_rel . n)
    const double meff = 1.0 / (pim[i] + pim[j]);
    const double poly = Normal::factor(overlap, rad[i], rad[j], radsum);
    // Normal force along del = x_i - x_j, divided by r: kn delta / r - m_eff gamma_n v_n / r.
    const double ccel = (c.kn * overlap * rinv - meff * c.gamma_n * vnnr * rsqinv) * poly;
    double fxi = dx * ccel, fyi = dy * ccel, fzi = dz * ccel;

    if constexpr (Tangential::has_force) {
      // Relative velocity of the contact points, tangential part: v_t - (R_i w_i + R_j w_j) x n.
      const double vnx = dx * vnnr * rsqinv, vny = dy * vnnr * rsqinv, vnz = dz * vnnr * rsqinv;
      const double vtx = vrx - vnx, vty = vry - vny, vtz = vrz - vnz;
      const double wrx = (rad[i] * g.wx[i] + rad[j] * g.wx[j]) * rinv;
      const double wry = (rad[i] * g.wy[i] + rad[j] * g.wy[j]) * rinv;
      const double wrz = (rad[i] * g.wz[i] + rad[j] * g.wz[j]) * rinv;
      const double vtrx = vtx - (dz * wry - dy * wrz);
      const double vtry = vty - (dx * wrz - dz * wrx);
      const double vtrz = vtz - (dy * wrx - dx * wry);
      double hx = pl.hx[p], hy = pl.hy[p], hz = pl.hz[p];
      if (update_history) {
        hx += vtrx * dt;
        hy += vtry * dt;
        hz += vtrz * dt;
      }
      const double hmag = std::sqrt(hx * hx + hy * hy + hz * hz);
      // Keep the spring in the current tangent plane (LAMMPS projects, without rescaling).
      const double hn = (hx * dx + hy * dy + hz * dz) * rsqinv;
      if (update_history) {
        hx -= hn * dx;
        hy -= hn * dy;
        hz -= hn * dz;
      }
      const double damp_t = meff * c.gamma_t;
      double fsx = -(c.kt * hx + damp_t * vtrx) * poly;
      double fsy = -(c.kt * hy + damp_t * vtry) * poly;
      double fsz = -(c.kt * hz + damp_t * vtrz) * poly;
      const double fs = std::sqrt(fsx * fsx + fsy * fsy + fsz * fsz);
      const double fn = c.mu * std::abs(ccel * r);
      if (fs > fn) {
        if (hmag != 0.0) {
          const double scale = fn / fs;
          const double dvx = damp_t * vtrx / c.kt, dvy = damp_t * vtry / c.kt, dvz = damp_t * vtrz / c.kt;
          hx = scale * (hx + dvx) - dvx;
          hy = scale * (hy + dvy) - dvy;
          hz = scale * (hz + dvz) - dvz;
          fsx *= scale;
          fsy *= scale;
          fsz *= scale;
        } else {
          fsx = fsy = fsz = 0.0;
        }
      }
      pl.hx[p] = hx;
      pl.hy[p] = hy;
      pl.hz[p] = hz;
      fxi += fsx;
      fyi += fsy;
      fzi += fsz;
      // Torque on each grain: -R (n x F_t).
      const double torx = rinv * (dy * fsz - dz * fsy);
      const double tory = rinv * (dz * fsx - dx * fsz);
      const double torz = rinv * (dx * fsy - dy * fsx);
      tx[i] -= rad[i] * torx;
      ty[i] -= rad[i] * tory;
      tz[i] -= rad[i] * torz;
      tx[j] -= rad[j] * torx;
      ty[j] -= rad[j] * tory;
      tz[j] -= rad[j] * torz;
    }
    fx[i] += fxi;
    fy[i] += fyi;
    fz[i] += fzi;
    fx[j] -= fxi;
    fy[j] -= fyi;
    fz[j] -= fzi;
  }
  return stats;
}

}  // namespace vibrochute
