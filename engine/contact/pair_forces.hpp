#pragma once
// The force loop over the candidate pairs, written once and instantiated per law combination.
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "contact/contact_laws.hpp"
#include "core/grains.hpp"
#include "neighbor/pair_list.hpp"

namespace vibrochute {

struct ContactStats {
  double max_overlap = 0;     // largest overlap, units of d
  std::size_t contacts = 0;   // pairs in contact
};

// Scratch of the force loop, owned by the simulation so the step loop never allocates.
struct ContactWorkspace {
  std::vector<std::uint32_t> touching;  // indices into the pair list of pairs in contact
  std::vector<double> dx, dy, dz, rsq;   // their separation, from the selection pass
};

namespace detail {

// The contact law of one touching pair p with separation (dx, dy, dz), |.|^2 = rsq: the single
// definition both force loops share, so they agree bit for bit.
template <class Normal, class Tangential>
inline void pair_force(Grains& g, PairList& pl, std::size_t p, double dx, double dy, double dz, double rsq,
                       const ContactParams& c, double dt, bool update_history, ContactStats& stats) {
  double* __restrict fx = g.fx.data();
  double* __restrict fy = g.fy.data();
  double* __restrict fz = g.fz.data();
  double* __restrict tx = g.tx.data();
  double* __restrict ty = g.ty.data();
  double* __restrict tz = g.tz.data();
  const double* rad = g.radius.data();
  const double* pim = g.pair_inv_mass.data();
  const std::uint32_t i = pl.i[p], j = pl.j[p];
  const double radsum = rad[i] + rad[j];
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

}  // namespace detail

// The reference force loop: every candidate pair in one pass. Kept as the unoptimised path that the
// production loop must equal bit for bit (tests/unit/pair_forces_test.cpp, make bench).
// With update_history false (the set-up force evaluation before the first step, as LAMMPS does)
// springs are read, not advanced.
template <class Normal, class Tangential>
ContactStats add_pair_forces_reference(Grains& g, PairList& pl, const ContactParams& c, double dt,
                                       bool update_history) {
  ContactStats stats;
  const std::size_t n = pl.size();
  for (std::size_t p = 0; p < n; ++p) {
    const std::uint32_t i = pl.i[p], j = pl.j[p];
    const double dx = g.x[i] - g.x[j] + pl.sx[p];
    const double dy = g.y[i] - g.y[j] + pl.sy[p];
    const double dz = g.z[i] - g.z[j];
    const double rsq = dx * dx + dy * dy + dz * dz;
    const double radsum = g.radius[i] + g.radius[j];
    if (rsq >= radsum * radsum) {
      if constexpr (Tangential::has_force) pl.hx[p] = pl.hy[p] = pl.hz[p] = 0.0;
      continue;
    }
    detail::pair_force<Normal, Tangential>(g, pl, p, dx, dy, dz, rsq, c, dt, update_history, stats);
  }
  return stats;
}

// The production loop, in two passes: a branch-light selection of the pairs in contact (most
// candidates within the skin are not touching), then the contact law on those alone, in the same
// order, so the forces are the reference's to the last bit.
template <class Normal, class Tangential>
ContactStats add_pair_forces(Grains& g, PairList& pl, const ContactParams& c, double dt, bool update_history,
                             ContactWorkspace& ws) {
  const std::size_t n = pl.size();
  if (ws.touching.size() < n) {
    ws.touching.resize(n);
    ws.dx.resize(n);
    ws.dy.resize(n);
    ws.dz.resize(n);
    ws.rsq.resize(n);
  }
  const double* __restrict x = g.x.data();
  const double* __restrict y = g.y.data();
  const double* __restrict z = g.z.data();
  const double* __restrict rad = g.radius.data();
  const std::uint32_t* __restrict pi = pl.i.data();
  const std::uint32_t* __restrict pj = pl.j.data();
  const double* __restrict sx = pl.sx.data();
  const double* __restrict sy = pl.sy.data();
  std::uint32_t* __restrict touching = ws.touching.data();
  double* __restrict wdx = ws.dx.data();
  double* __restrict wdy = ws.dy.data();
  double* __restrict wdz = ws.dz.data();
  double* __restrict wrsq = ws.rsq.data();
  std::size_t m = 0;
  for (std::size_t p = 0; p < n; ++p) {
    const std::uint32_t i = pi[p], j = pj[p];
    const double dx = x[i] - x[j] + sx[p];
    const double dy = y[i] - y[j] + sy[p];
    const double dz = z[i] - z[j];
    const double rsq = dx * dx + dy * dy + dz * dz;
    const double radsum = rad[i] + rad[j];
    const bool touch = rsq < radsum * radsum;
    // Branch-free compaction: always write, advance only when touching.
    touching[m] = static_cast<std::uint32_t>(p);
    wdx[m] = dx;
    wdy[m] = dy;
    wdz[m] = dz;
    wrsq[m] = rsq;
    m += touch ? 1 : 0;
    if constexpr (Tangential::has_force) {
      if (!touch) pl.hx[p] = pl.hy[p] = pl.hz[p] = 0.0;
    }
  }
  ContactStats stats;
  for (std::size_t k = 0; k < m; ++k)
    detail::pair_force<Normal, Tangential>(g, pl, touching[k], wdx[k], wdy[k], wdz[k], wrsq[k], c, dt, update_history,
                                           stats);
  return stats;
}

}  // namespace vibrochute
