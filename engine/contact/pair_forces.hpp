#pragma once
// The force loop over the candidate pairs, written once and instantiated per law combination.
//
// The contact law of one pair is a pure function (contact_law) from the pair's state to its force
// and torque lever; both loops below call it, so they agree bit for bit:
//  - add_pair_forces_reference: one pass over every candidate, law and accumulation together;
//  - add_pair_forces (production): select the touching pairs, evaluate the law for all of them into
//    per-contact buffers (independent iterations, no branches, no scattered stores), then add the
//    buffers to the grains in the same order as the reference.
#include <algorithm>
#include <bit>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <vector>

#include "contact/contact_laws.hpp"
#include "core/grains.hpp"
#include "neighbor/pair_list.hpp"

namespace vibrochute {

struct ContactStats {
  double max_overlap = 0;     // largest overlap, units of d
  std::size_t contacts = 0;   // pairs in contact
};

// The state of the touching contacts, one array per quantity (the law's loop reads them with unit
// stride, so it vectorises): gathered from the grains, then the law writes the outputs.
struct ContactBatch {
  std::vector<double> dx, dy, dz, rsq;  // separation x_i - x_j (periodic image), |.|^2
  std::vector<double> ri, rj;           // radii
  std::vector<double> vrx, vry, vrz;    // v_i - v_j
  std::vector<double> wsx, wsy, wsz;    // R_i w_i + R_j w_j
  std::vector<double> pimi, pimj;       // the inverse masses entering m_eff
  std::vector<double> hx, hy, hz;       // the spring: read, advanced, written back
  std::vector<double> fx, fy, fz;       // out: force on i (j gets the opposite)
  std::vector<double> lx, ly, lz;       // out: torque lever n x F_t (grain k gets -R_k l)
  std::vector<double> overlap;          // out
  void reserve(std::size_t n) {
    if (dx.size() >= n) return;
    for (auto* v : {&dx, &dy, &dz, &rsq, &ri, &rj, &vrx, &vry, &vrz, &wsx, &wsy, &wsz, &pimi, &pimj, &hx, &hy, &hz,
                    &fx, &fy, &fz, &lx, &ly, &lz, &overlap})
      v->resize(n);
  }
};

// Scratch of the force loop, owned by the simulation so the step loop never allocates.
struct ContactWorkspace {
  std::vector<std::uint8_t> touch;          // per candidate pair: 1 when in contact (selection pass)
  std::vector<std::uint32_t> touching;      // the pairs in contact, ascending
  std::vector<std::uint32_t> was_touching;  // the pairs in contact at the previous call
  std::uint64_t generation = 0;             // the pair list's generation was_touching refers to
  ContactBatch batch;
};

namespace detail {

// One contact's inputs, as the gather writes them (the same operations in both loops).
struct ContactInput {
  double dx, dy, dz, rsq, ri, rj, vrx, vry, vrz, wsx, wsy, wsz, pimi, pimj;
};

[[gnu::always_inline]] inline ContactInput gather_contact(const Grains& g, std::uint32_t i, std::uint32_t j, double dx,
                                                          double dy, double dz, double rsq) {
  const double ri = g.radius[i], rj = g.radius[j];
  return ContactInput{dx, dy, dz, rsq, ri, rj,
                      g.vx[i] - g.vx[j], g.vy[i] - g.vy[j], g.vz[i] - g.vz[j],
                      ri * g.wx[i] + rj * g.wx[j], ri * g.wy[i] + rj * g.wy[j], ri * g.wz[i] + rj * g.wz[j],
                      g.pair_inv_mass[i], g.pair_inv_mass[j]};
}

struct ContactOutput {
  double fx, fy, fz, lx, ly, lz, overlap;
};

// The contact law of one touching pair, spring (hx, hy, hz) advanced in place when
// update_history. Straight-line code (the sliding test is a select), so the production loop over
// contiguous contacts vectorises; lane by lane it computes exactly what the scalar call does.
template <class Normal, class Tangential>
[[gnu::always_inline]] inline ContactOutput contact_law(const ContactInput& in, double& hx, double& hy, double& hz,
                                                        const ContactParams& c, double dt, bool update_history,
                                                        bool tangential_damping) {
  const double dx = in.dx, dy = in.dy, dz = in.dz, rsq = in.rsq;
  const double radsum = in.ri + in.rj;
  const double r = std::sqrt(rsq);
  const double rinv = 1.0 / r;
  const double rsqinv = 1.0 / rsq;
  const double overlap = radsum - r;
  const double vrx = in.vrx, vry = in.vry, vrz = in.vrz;
  const double vnnr = vrx * dx + vry * dy + vrz * dz;  // r (v_rel . n)
  const double meff = 1.0 / (in.pimi + in.pimj);
  const double poly = Normal::factor(overlap, in.ri, in.rj, radsum);
  // Normal force along del = x_i - x_j, divided by r: kn delta / r - m_eff gamma_n v_n / r.
  const double ccel = (c.kn * overlap * rinv - meff * c.gamma_n * vnnr * rsqinv) * poly;
  ContactOutput out{dx * ccel, dy * ccel, dz * ccel, 0.0, 0.0, 0.0, overlap};

  if constexpr (Tangential::has_force) {
    // Relative velocity of the contact points, tangential part: v_t - (R_i w_i + R_j w_j) x n.
    const double vnx = dx * vnnr * rsqinv, vny = dy * vnnr * rsqinv, vnz = dz * vnnr * rsqinv;
    const double vtx = vrx - vnx, vty = vry - vny, vtz = vrz - vnz;
    const double wrx = in.wsx * rinv, wry = in.wsy * rinv, wrz = in.wsz * rinv;
    const double vtrx = vtx - (dz * wry - dy * wrz);
    const double vtry = vty - (dx * wrz - dz * wrx);
    const double vtrz = vtz - (dy * wrx - dx * wry);
    double sx = hx, sy = hy, sz = hz;
    if (update_history) {
      sx += vtrx * dt;
      sy += vtry * dt;
      sz += vtrz * dt;
    }
    const bool has_spring = sx * sx + sy * sy + sz * sz != 0.0;
    // Keep the spring in the current tangent plane (LAMMPS projects, without rescaling).
    const double sn = (sx * dx + sy * dy + sz * dz) * rsqinv;
    if (update_history) {
      sx -= sn * dx;
      sy -= sn * dy;
      sz -= sn * dz;
    }
    const double damp_t = meff * c.gamma_t;
    double fsx = -(c.kt * sx + damp_t * vtrx) * poly;
    double fsy = -(c.kt * sy + damp_t * vtry) * poly;
    double fsz = -(c.kt * sz + damp_t * vtrz) * poly;
    const double fs2 = fsx * fsx + fsy * fsy + fsz * fsz;
    const double fn = c.mu * std::abs(ccel * r);
    // Sliding, |F_t| > mu |F_n| (compared squared): the spring is shortened so that |F_t| = mu |F_n|;
    // a sliding contact without a spring (pure damping) gets no tangential force.
    const bool slide = fs2 > fn * fn;
    const bool rescale = slide && has_spring;
    const double scale = fn / std::sqrt(fs2);  // used only when rescaling
    const double dvx = tangential_damping ? damp_t * vtrx / c.kt : 0.0;
    const double dvy = tangential_damping ? damp_t * vtry / c.kt : 0.0;
    const double dvz = tangential_damping ? damp_t * vtrz / c.kt : 0.0;
    hx = rescale ? scale * (sx + dvx) - dvx : sx;
    hy = rescale ? scale * (sy + dvy) - dvy : sy;
    hz = rescale ? scale * (sz + dvz) - dvz : sz;
    fsx = slide ? (has_spring ? fsx * scale : 0.0) : fsx;
    fsy = slide ? (has_spring ? fsy * scale : 0.0) : fsy;
    fsz = slide ? (has_spring ? fsz * scale : 0.0) : fsz;
    out.fx += fsx;
    out.fy += fsy;
    out.fz += fsz;
    // Torque on each grain k of the pair: -R_k (n x F_t).
    out.lx = rinv * (dy * fsz - dz * fsy);
    out.ly = rinv * (dz * fsx - dx * fsz);
    out.lz = rinv * (dx * fsy - dy * fsx);
  }
  return out;
}

// Adds one contact's result to its two grains.
template <class Tangential>
[[gnu::always_inline]] inline void accumulate(Grains& g, std::uint32_t i, std::uint32_t j, double fx, double fy,
                                              double fz, double lx, double ly, double lz) {
  g.fx[i] += fx;
  g.fy[i] += fy;
  g.fz[i] += fz;
  g.fx[j] -= fx;
  g.fy[j] -= fy;
  g.fz[j] -= fz;
  if constexpr (Tangential::has_force) {
    const double ri = g.radius[i], rj = g.radius[j];
    g.tx[i] -= ri * lx;
    g.ty[i] -= ri * ly;
    g.tz[i] -= ri * lz;
    g.tx[j] -= rj * lx;
    g.ty[j] -= rj * ly;
    g.tz[j] -= rj * lz;
  }
}

// The law over a batch of m contacts: unit-stride arrays in, arrays out, independent iterations.
template <class Normal, class Tangential, bool UpdateHistory>
void batch_law(ContactBatch& b, std::size_t m, const ContactParams& c, double dt, bool tangential_damping) {
  const double* __restrict dx = b.dx.data();
  const double* __restrict dy = b.dy.data();
  const double* __restrict dz = b.dz.data();
  const double* __restrict rsq = b.rsq.data();
  const double* __restrict ri = b.ri.data();
  const double* __restrict rj = b.rj.data();
  const double* __restrict vrx = b.vrx.data();
  const double* __restrict vry = b.vry.data();
  const double* __restrict vrz = b.vrz.data();
  const double* __restrict wsx = b.wsx.data();
  const double* __restrict wsy = b.wsy.data();
  const double* __restrict wsz = b.wsz.data();
  const double* __restrict pimi = b.pimi.data();
  const double* __restrict pimj = b.pimj.data();
  double* __restrict hx = b.hx.data();
  double* __restrict hy = b.hy.data();
  double* __restrict hz = b.hz.data();
  double* __restrict fx = b.fx.data();
  double* __restrict fy = b.fy.data();
  double* __restrict fz = b.fz.data();
  double* __restrict lx = b.lx.data();
  double* __restrict ly = b.ly.data();
  double* __restrict lz = b.lz.data();
  double* __restrict ov = b.overlap.data();
#pragma GCC ivdep
  for (std::size_t k = 0; k < m; ++k) {
    const ContactInput in{dx[k], dy[k], dz[k], rsq[k], ri[k], rj[k], vrx[k], vry[k], vrz[k],
                          wsx[k], wsy[k], wsz[k], pimi[k], pimj[k]};
    double sx = hx[k], sy = hy[k], sz = hz[k];
    const ContactOutput o = contact_law<Normal, Tangential>(in, sx, sy, sz, c, dt, UpdateHistory, tangential_damping);
    hx[k] = sx;
    hy[k] = sy;
    hz[k] = sz;
    fx[k] = o.fx;
    fy[k] = o.fy;
    fz[k] = o.fz;
    lx[k] = o.lx;
    ly[k] = o.ly;
    lz[k] = o.lz;
    ov[k] = o.overlap;
  }
}

// The selection pass: flags the candidates in contact (ws.touch) and lists them in order
// (ws.touching); returns how many. Not a template: it depends on no law.
std::size_t select_contacts(const Grains& g, const PairList& pl, ContactWorkspace& ws);

}  // namespace detail

// The reference force loop: every candidate pair in one pass, law and accumulation together. Kept
// as the unoptimised path that the production loop must equal bit for bit
// (tests/unit/pair_forces_test.cpp, make bench). With update_history false (the set-up force
// evaluation before the first step, as LAMMPS does) springs are read, not advanced.
template <class Normal, class Tangential>
ContactStats add_pair_forces_reference(Grains& g, PairList& pl, const ContactParams& c, double dt,
                                       bool update_history) {
  ContactStats stats;
  const bool tangential_damping = c.gamma_t != 0.0;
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
    double hx = 0, hy = 0, hz = 0;
    if constexpr (Tangential::has_force) hx = pl.hx[p], hy = pl.hy[p], hz = pl.hz[p];
    const auto f = detail::contact_law<Normal, Tangential>(detail::gather_contact(g, i, j, dx, dy, dz, rsq), hx, hy, hz,
                                                           c, dt, update_history, tangential_damping);
    if constexpr (Tangential::has_force) pl.hx[p] = hx, pl.hy[p] = hy, pl.hz[p] = hz;
    ++stats.contacts;
    stats.max_overlap = std::max(stats.max_overlap, f.overlap);
    detail::accumulate<Tangential>(g, i, j, f.fx, f.fy, f.fz, f.lx, f.ly, f.lz);
  }
  return stats;
}

// The production loop (see the top of the file). Springs of pairs that stopped touching are zeroed
// from the previous call's contact list instead of a sweep over every candidate; after a rebuild (a
// new list generation) the sweep is done once.
template <class Normal, class Tangential>
ContactStats add_pair_forces(Grains& g, PairList& pl, const ContactParams& c, double dt, bool update_history,
                             ContactWorkspace& ws) {
  const std::size_t n = pl.size();
  const std::size_t m = detail::select_contacts(g, pl, ws);
  const std::uint32_t* touching = ws.touching.data();
  if constexpr (Tangential::has_force) {
    const std::uint8_t* touch = ws.touch.data();
    if (ws.generation == pl.generation) {
      for (std::uint32_t p : ws.was_touching)
        if (!touch[p]) pl.hx[p] = pl.hy[p] = pl.hz[p] = 0.0;
    } else {
      for (std::size_t p = 0; p < n; ++p)
        if (!touch[p]) pl.hx[p] = pl.hy[p] = pl.hz[p] = 0.0;
    }
    ws.was_touching.assign(touching, touching + m);
    ws.generation = pl.generation;
  }
  ContactBatch& b = ws.batch;
  b.reserve(m);
  // Gather the contacts' state into the batch (the same operations as the reference's gather).
  for (std::size_t k = 0; k < m; ++k) {
    const std::uint32_t p = touching[k], i = pl.i[p], j = pl.j[p];
    const double dx = g.x[i] - g.x[j] + pl.sx[p];
    const double dy = g.y[i] - g.y[j] + pl.sy[p];
    const double dz = g.z[i] - g.z[j];
    const double rsq = dx * dx + dy * dy + dz * dz;
    const detail::ContactInput in = detail::gather_contact(g, i, j, dx, dy, dz, rsq);
    b.dx[k] = in.dx, b.dy[k] = in.dy, b.dz[k] = in.dz, b.rsq[k] = in.rsq, b.ri[k] = in.ri, b.rj[k] = in.rj;
    b.vrx[k] = in.vrx, b.vry[k] = in.vry, b.vrz[k] = in.vrz;
    b.wsx[k] = in.wsx, b.wsy[k] = in.wsy, b.wsz[k] = in.wsz, b.pimi[k] = in.pimi, b.pimj[k] = in.pimj;
    if constexpr (Tangential::has_force) b.hx[k] = pl.hx[p], b.hy[k] = pl.hy[p], b.hz[k] = pl.hz[p];
  }
  const bool tangential_damping = c.gamma_t != 0.0;
  if (update_history) detail::batch_law<Normal, Tangential, true>(b, m, c, dt, tangential_damping);
  else detail::batch_law<Normal, Tangential, false>(b, m, c, dt, tangential_damping);
  // Springs back, and accumulation in the reference's order, so every grain sums its contacts identically.
  double max_overlap = 0.0;
  for (std::size_t k = 0; k < m; ++k) {
    const std::uint32_t p = touching[k];
    if constexpr (Tangential::has_force) pl.hx[p] = b.hx[k], pl.hy[p] = b.hy[k], pl.hz[p] = b.hz[k];
    max_overlap = std::max(max_overlap, b.overlap[k]);
    detail::accumulate<Tangential>(g, pl.i[p], pl.j[p], b.fx[k], b.fy[k], b.fz[k], b.lx[k], b.ly[k], b.lz[k]);
  }
  return ContactStats{max_overlap, m};
}

}  // namespace vibrochute
