#pragma once
// The force loop over the candidate pairs, written once and instantiated per law combination.
//
// The contact law of one pair is a pure function (contact_law) from the pair's state to its force
// and torque lever; both loops below call it, so they agree bit for bit:
//  - add_pair_forces_reference: one pass over every candidate, law and accumulation together;
//  - add_pair_forces (production): select the touching pairs, evaluate the law for all of them into
//    per-contact buffers (independent iterations, no branches, no scattered stores), then add the
//    buffers to the grains in the same order as the reference.
// Both take a Ledger flag (the energy ledger, sim/energy_ledger.hpp): when set, each contact's normal
// damping force and tangential force are kept, so the ledger can take their power at the full-step
// velocities once the step is done (contact_power below). Off, the loops compile to what they were.
#include <algorithm>
#include <bit>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <vector>

#include "contact/contact_laws.hpp"
#include "core/grains.hpp"
#include "core/scalar_loops.hpp"
#include "core/team.hpp"
#include "neighbor/pair_list.hpp"

namespace vibrochute {

struct ContactStats {
  double max_overlap = 0;     // largest overlap, units of d
  std::size_t contacts = 0;   // pairs in contact
};

// Grows v to at least n elements, with headroom: sizes that creep up (contacts, pairs) then reach a
// capacity that lasts, and the step loop stops allocating.
template <class T>
void grow_to(std::vector<T>& v, std::size_t n) {
  if (v.size() < n) v.resize(n + n / 4 + 16);
}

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
  std::vector<double> damp;             // out, ledger only: normal damping force on i = damp (dx, dy, dz)
  std::vector<double> ftx, fty, ftz;    // out, ledger only: tangential force on i
  std::vector<double> power_damping, power_tangential;  // contact_power's scratch
  std::vector<std::uint32_t> gi, gj;    // ledger only: the contact's grains (contact_power reads them)
  void reserve_power(std::size_t n) {
    grow_to(power_damping, n), grow_to(power_tangential, n);
  }
  void reserve(std::size_t n) {
    if (dx.size() >= n) return;
    n += n / 4 + 16;  // headroom, as grow_to
    gi.resize(n), gj.resize(n);
    for (auto* v : {&dx, &dy, &dz, &rsq, &ri, &rj, &vrx, &vry, &vrz, &wsx, &wsy, &wsz, &pimi, &pimj, &hx, &hy, &hz,
                    &fx, &fy, &fz, &lx, &ly, &lz, &overlap, &damp, &ftx, &fty, &ftz})
      v->resize(n);
  }
};

// Scratch of the force loop, owned by the simulation so the step loop never allocates.
struct ContactWorkspace {
  std::vector<std::uint8_t> touch;          // per candidate pair: flags of the selection pass (detail::kTouchFlag)
  std::vector<std::uint32_t> touching;      // the pairs in contact, ascending
  // Each member of a team selects the contacts of its share of the tested pairs into `selected` at
  // its share's start (and, on a full pass, the near pairs into near_selected); member_* are their counts.
  std::vector<std::uint32_t> selected, near_selected;
  std::vector<std::size_t> member_contacts, member_near;
  std::vector<double> member_max_overlap;
  // The near list: the candidates closer than r_i + r_j + near_skin when it was made, ascending.
  // While no grain has moved near_skin / 2 since, every pair in contact is in it, so the selection
  // tests these instead of every candidate (a second-level Verlet list inside the first: the
  // neighbour list's skin keeps builds rare, this one keeps the per-step test short). Remade when
  // the pair list changes (generation) or a grain has moved too far; the result is the same bits.
  double near_skin = 0.02;                  // d; 0 turns the near list off
  std::vector<std::uint32_t> near;
  std::vector<double> near_x0, near_y0, near_z0;
  std::vector<std::uint8_t> near_touch;    // per near pair: 1 when in contact
  std::uint64_t near_generation = 0;
  std::size_t near_builds = 0;
  std::vector<std::uint32_t> was_touching;  // the pairs in contact at the previous call: [0, was_count)
  std::size_t was_count = 0;
  std::uint64_t generation = 0;             // the pair list's generation was_touching refers to
  std::size_t count = 0;                    // contacts in touching[0, count) and batch, last call
  ContactBatch batch;
};

// Power of the dissipative contact forces at the current velocities (sim/energy_ledger.hpp).
struct ContactPower {
  double normal_damping = 0;  // sum over contacts of F_damp . (v_i - v_j)  (<= 0)
  double tangential = 0;      // sum of F_t . (v_i - v_j) + torques . spins: the power of friction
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
  double damp, ftx, fty, ftz;  // the ledger's parts of the force (dead code unless stored)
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
  ContactOutput out{dx * ccel, dy * ccel, dz * ccel, 0.0, 0.0, 0.0, overlap, 0.0, 0.0, 0.0, 0.0};
  out.damp = -(meff * c.gamma_n * vnnr * rsqinv) * poly;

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
    out.ftx = fsx;
    out.fty = fsy;
    out.ftz = fsz;
    // Torque on each grain k of the pair: -R_k (n x F_t).
    out.lx = rinv * (dy * fsz - dz * fsy);
    out.ly = rinv * (dz * fsx - dx * fsz);
    out.lz = rinv * (dx * fsy - dy * fsx);
  }
  return out;
}

// Adds one contact's result to one of its grains: the force on i (+F) or on j (-F); the torque on
// grain k of the pair is -R_k l for both.
template <class Tangential, bool OnI>
[[gnu::always_inline]] inline void accumulate_side(Grains& g, std::uint32_t k, double fx, double fy, double fz,
                                                   double lx, double ly, double lz) {
  if constexpr (OnI) g.fx[k] += fx, g.fy[k] += fy, g.fz[k] += fz;
  else g.fx[k] -= fx, g.fy[k] -= fy, g.fz[k] -= fz;
  if constexpr (Tangential::has_force) {
    const double r = g.radius[k];
    g.tx[k] -= r * lx;
    g.ty[k] -= r * ly;
    g.tz[k] -= r * lz;
  }
}

// Adds one contact's result to its two grains (i's sums, then j's: each grain's order is the contacts').
template <class Tangential>
[[gnu::always_inline]] inline void accumulate(Grains& g, std::uint32_t i, std::uint32_t j, double fx, double fy,
                                              double fz, double lx, double ly, double lz) {
  accumulate_side<Tangential, true>(g, i, fx, fy, fz, lx, ly, lz);
  accumulate_side<Tangential, false>(g, j, fx, fy, fz, lx, ly, lz);
}

// The law over a batch of m contacts: unit-stride arrays in, arrays out, independent iterations.
template <class Normal, class Tangential, bool UpdateHistory, bool Ledger>
void batch_law(ContactBatch& b, std::size_t begin, std::size_t end, const ContactParams& c, double dt,
               bool tangential_damping) {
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
  double* __restrict damp = b.damp.data();
  double* __restrict ftx = b.ftx.data();
  double* __restrict fty = b.fty.data();
  double* __restrict ftz = b.ftz.data();
#pragma GCC ivdep
  for (std::size_t k = begin; k < end; ++k) {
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
    if constexpr (Ledger) {
      damp[k] = o.damp;
      if constexpr (Tangential::has_force) ftx[k] = o.ftx, fty[k] = o.fty, ftz[k] = o.ftz;
    }
  }
}

// The selection of the pairs in contact, in three parts so a team can share the middle one:
//  - prepare_selection (one thread): tests either every candidate (a new pair list, or the near
//    list stale) or only the near list; returns which (true: every candidate, flagged in ws.touch
//    & kTouchFlag), and sizes every buffer so the members allocate nothing;
//  - select_share (member t of `members`): its share of the tested pairs; returns where its
//    contacts lie, ascending, in ws.selected;
//  - finish_selection (one thread): on a full pass, joins the members' near pairs into the near list.
// select_contacts is the three for one thread, the contacts in ws.touching. Not templates: they
// depend on no law.
inline constexpr std::uint8_t kTouchFlag = 2;
bool prepare_selection(const Grains& g, const PairList& pl, ContactWorkspace& ws, int members);
Range select_share(const Grains& g, const PairList& pl, ContactWorkspace& ws, bool full, int t, int members);
void finish_selection(const Grains& g, const PairList& pl, ContactWorkspace& ws, bool full, int members);
std::size_t select_contacts(const Grains& g, const PairList& pl, ContactWorkspace& ws);

// Gathers contacts' state into the batch at [out, out + count): contact k is pair selected[k].
template <class Tangential, bool Ledger>
VIBROCHUTE_SCALAR void gather_batch(const Grains& g, const PairList& pl, const std::uint32_t* selected,
                                    std::size_t count, std::uint32_t* touching, ContactBatch& b, std::size_t out) {
  for (std::size_t c = 0; c < count; ++c) {
    const std::size_t k = out + c;
    const std::uint32_t p = selected[c], i = pl.i[p], j = pl.j[p];
    touching[k] = p;
    const double dx = g.x[i] - g.x[j] + pl.sx[p];
    const double dy = g.y[i] - g.y[j] + pl.sy[p];
    const double dz = g.z[i] - g.z[j];
    const double rsq = dx * dx + dy * dy + dz * dz;
    const ContactInput in = gather_contact(g, i, j, dx, dy, dz, rsq);
    b.dx[k] = in.dx, b.dy[k] = in.dy, b.dz[k] = in.dz, b.rsq[k] = in.rsq, b.ri[k] = in.ri, b.rj[k] = in.rj;
    b.vrx[k] = in.vrx, b.vry[k] = in.vry, b.vrz[k] = in.vrz;
    b.wsx[k] = in.wsx, b.wsy[k] = in.wsy, b.wsz[k] = in.wsz, b.pimi[k] = in.pimi, b.pimj[k] = in.pimj;
    if constexpr (Tangential::has_force) b.hx[k] = pl.hx[p], b.hy[k] = pl.hy[p], b.hz[k] = pl.hz[p];
    if constexpr (Ledger) b.gi[k] = i, b.gj[k] = j;
  }
}

// Adds contacts [0, m) to the grains [g0, g1) only, in the contacts' order, so every grain sums its
// contacts as the reference does whoever owns it. The contacts ascend by i (the pair list is
// ordered by (i, j)), and j > i: before the first contact with i >= g0 only j sides can be ours,
// and from the first with i >= g1 none.
template <class Tangential>
VIBROCHUTE_SCALAR void accumulate_owned(Grains& g, const PairList& pl, const std::uint32_t* touching, std::size_t m,
                                        const ContactBatch& b, std::size_t g0, std::size_t g1) {
  const std::uint32_t* pi = pl.i.data();
  const auto first_with_i_from = [&](std::size_t grain) {
    return static_cast<std::size_t>(
        std::partition_point(touching, touching + m, [&](std::uint32_t p) { return pi[p] < grain; }) - touching);
  };
  const std::size_t k0 = g0 == 0 ? 0 : first_with_i_from(g0);
  const std::size_t k1 = g1 >= g.size() ? m : first_with_i_from(g1);
  for (std::size_t k = 0; k < k0; ++k) {
    const std::uint32_t j = pl.j[touching[k]];
    if (j >= g0 && j < g1)
      accumulate_side<Tangential, false>(g, j, b.fx[k], b.fy[k], b.fz[k], b.lx[k], b.ly[k], b.lz[k]);
  }
  for (std::size_t k = k0; k < k1; ++k) {
    const std::uint32_t p = touching[k], i = pi[p], j = pl.j[p];
    accumulate_side<Tangential, true>(g, i, b.fx[k], b.fy[k], b.fz[k], b.lx[k], b.ly[k], b.lz[k]);
    if (j < g1) accumulate_side<Tangential, false>(g, j, b.fx[k], b.fy[k], b.fz[k], b.lx[k], b.ly[k], b.lz[k]);
  }
}

// Zeroes the springs of the pairs that stopped touching, member t's share: after a new pair list
// (generation) every candidate not flagged in contact, else the previous call's contacts that are
// not in this call's (both lists ascend). Disjoint from the pairs whose springs the law advances.
void reset_springs_share(PairList& pl, const ContactWorkspace& ws, std::size_t m, int t, int members);

}  // namespace detail

// Does nothing with a member's grains (add_pair_forces' default hook).
struct NoGrainHook {
  void operator()(int, std::size_t, std::size_t) const {}
};

// The reference force loop: every candidate pair in one pass, law and accumulation together. Kept
// as the unoptimised path that the production loop must equal bit for bit
// (tests/unit/pair_forces_test.cpp, make bench). With update_history false (the set-up force
// evaluation before the first step, as LAMMPS does) springs are read, not advanced. With Ledger,
// `record` receives what the production loop keeps in its workspace (the contacts in order, their
// separation, damping and tangential forces, torque levers), so contact_power reads either alike.
template <class Normal, class Tangential, bool Ledger = false>
ContactStats add_pair_forces_reference(Grains& g, PairList& pl, const ContactParams& c, double dt,
                                       bool update_history, ContactWorkspace* record = nullptr) {
  ContactStats stats;
  const bool tangential_damping = c.gamma_t != 0.0;
  const std::size_t n = pl.size();
  if constexpr (Ledger) {
    grow_to(record->touching, n);
    record->batch.reserve(n);
  }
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
    if constexpr (Ledger) {
      const std::size_t k = stats.contacts;
      ContactBatch& b = record->batch;
      record->touching[k] = static_cast<std::uint32_t>(p);
      b.gi[k] = i, b.gj[k] = j;
      b.dx[k] = dx, b.dy[k] = dy, b.dz[k] = dz, b.damp[k] = f.damp;
      b.ftx[k] = f.ftx, b.fty[k] = f.fty, b.ftz[k] = f.ftz, b.lx[k] = f.lx, b.ly[k] = f.ly, b.lz[k] = f.lz;
    }
    ++stats.contacts;
    stats.max_overlap = std::max(stats.max_overlap, f.overlap);
    detail::accumulate<Tangential>(g, i, j, f.fx, f.fy, f.fz, f.lx, f.ly, f.lz);
  }
  if constexpr (Ledger) record->count = stats.contacts;
  return stats;
}

// The production loop (see the top of the file), shared by a team when one is given (members' work
// by fixed ranges, every grain's sum in the reference's order: the same bits for any team size).
// The grains' forces and torques must be zero on entry (the caller zeroes them where it is
// cheapest). Once member t has accumulated the contacts of its grains [begin, end) (a share of all
// slots, base grains included), it calls hook(t, begin, end): per-grain work that needs the
// finished contact forces (gravity, the second half kick) runs there without another barrier.
// Springs of pairs that stopped touching are zeroed from the previous call's contact list instead
// of a sweep over every candidate; after a rebuild (a new list generation) the sweep is done once.
template <class Normal, class Tangential, bool Ledger = false, class GrainHook = NoGrainHook>
ContactStats add_pair_forces(Grains& g, PairList& pl, const ContactParams& c, double dt, bool update_history,
                             ContactWorkspace& ws, Team* team = nullptr, const GrainHook& hook = {}) {
  const int members = vibrochute::members(team);
  const bool full = detail::prepare_selection(g, pl, ws, members);
  const bool tangential_damping = c.gamma_t != 0.0;
  const bool same_list = ws.generation == pl.generation;
  ContactBatch& b = ws.batch;
  run_members(team, [&](int t) {
    const auto member = static_cast<std::size_t>(t);
    const Range sel = detail::select_share(g, pl, ws, full, t, members);
    const std::size_t mine = sel.end - sel.begin;
    sync_members(team);
    // This member's contacts follow those of the members before it in one ascending list.
    std::size_t out = 0;
    for (std::size_t u = 0; u < member; ++u) out += ws.member_contacts[u];
    detail::gather_batch<Tangential, Ledger>(g, pl, ws.selected.data() + sel.begin, mine, ws.touching.data(), b, out);
    if (update_history) detail::batch_law<Normal, Tangential, true, Ledger>(b, out, out + mine, c, dt, tangential_damping);
    else detail::batch_law<Normal, Tangential, false, Ledger>(b, out, out + mine, c, dt, tangential_damping);
    double max_overlap = 0.0;
    for (std::size_t k = out; k < out + mine; ++k) {
      const std::uint32_t p = ws.touching[k];
      if constexpr (Tangential::has_force) pl.hx[p] = b.hx[k], pl.hy[p] = b.hy[k], pl.hz[p] = b.hz[k];
      max_overlap = std::max(max_overlap, b.overlap[k]);
    }
    ws.member_max_overlap[member] = max_overlap;
    sync_members(team);
    std::size_t m = 0;
    for (std::size_t u = 0; u < static_cast<std::size_t>(members); ++u) m += ws.member_contacts[u];
    if constexpr (Tangential::has_force) {
      if (same_list) detail::reset_springs_share(pl, ws, m, t, members);
      else {
        const Range r = share(pl.size(), t, members);
        const std::uint8_t* touch = ws.touch.data();
        for (std::size_t p = r.begin; p < r.end; ++p)
          if (!(touch[p] & detail::kTouchFlag)) pl.hx[p] = pl.hy[p] = pl.hz[p] = 0.0;
      }
    }
    const Range own = share(g.size(), t, members);
    detail::accumulate_owned<Tangential>(g, pl, ws.touching.data(), m, b, own.begin, own.end);
    hook(t, own.begin, own.end);
  });
  detail::finish_selection(g, pl, ws, full, members);
  std::size_t m = 0;
  double max_overlap = 0.0;
  for (std::size_t u = 0; u < static_cast<std::size_t>(members); ++u)
    m += ws.member_contacts[u], max_overlap = std::max(max_overlap, ws.member_max_overlap[u]);
  ws.count = m;
  if constexpr (Tangential::has_force) {
    grow_to(ws.was_touching, m);
    std::copy_n(ws.touching.begin(), m, ws.was_touching.begin());
    ws.was_count = m;
    ws.generation = pl.generation;
  }
  return ContactStats{max_overlap, m};
}

// The power of the contacts' normal damping and tangential forces, kept by the last Ledger call of
// either loop, at the grains' current velocities and spins. The energy ledger calls it after the
// step's second half kick: velocity Verlet changes a grain's kinetic energy over a step by exactly
// the trapezoid of F^n . v^n at the full-step velocities (plus a telescoping dt^2 |F|^2 / 8m term),
// so these are the velocities at which a force's work is what the integrator does with it.
// A base grain moves at the base velocity (its vx, vy, vz), so the work the base does through the
// contact is not part of either power (sim/energy_ledger.hpp).
template <class Tangential>
VIBROCHUTE_SCALAR ContactPower contact_power(const Grains& g, ContactWorkspace& ws) {
  ContactBatch& b = ws.batch;
  const std::size_t m = ws.count;
  b.reserve_power(m);
  {
    // Per contact, into two arrays: independent iterations with gathered loads, which vectorise.
    const std::uint32_t* __restrict gi = b.gi.data();
    const std::uint32_t* __restrict gj = b.gj.data();
    const double* __restrict vx = g.vx.data();
    const double* __restrict vy = g.vy.data();
    const double* __restrict vz = g.vz.data();
    const double* __restrict wx = g.wx.data();
    const double* __restrict wy = g.wy.data();
    const double* __restrict wz = g.wz.data();
    const double* __restrict rad = g.radius.data();
    const double* __restrict dx = b.dx.data();
    const double* __restrict dy = b.dy.data();
    const double* __restrict dz = b.dz.data();
    const double* __restrict damp = b.damp.data();
    const double* __restrict ftx = b.ftx.data();
    const double* __restrict fty = b.fty.data();
    const double* __restrict ftz = b.ftz.data();
    const double* __restrict lx = b.lx.data();
    const double* __restrict ly = b.ly.data();
    const double* __restrict lz = b.lz.data();
    double* __restrict pd = b.power_damping.data();
    double* __restrict pt = b.power_tangential.data();
#pragma GCC ivdep
    for (std::size_t k = 0; k < m; ++k) {
      const std::uint32_t i = gi[k], j = gj[k];
      const double vrx = vx[i] - vx[j], vry = vy[i] - vy[j], vrz = vz[i] - vz[j];
      pd[k] = damp[k] * (dx[k] * vrx + dy[k] * vry + dz[k] * vrz);
      if constexpr (Tangential::has_force) {
        // Force f_t on i, -f_t on j; torques -R_i l and -R_j l (accumulate above).
        const double ri = rad[i], rj = rad[j];
        const double wsx = ri * wx[i] + rj * wx[j], wsy = ri * wy[i] + rj * wy[j], wsz = ri * wz[i] + rj * wz[j];
        pt[k] = ftx[k] * vrx + fty[k] * vry + ftz[k] * vrz - (lx[k] * wsx + ly[k] * wsy + lz[k] * wsz);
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
