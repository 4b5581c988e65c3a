#pragma once
// The touching contacts of one force evaluation (or of one chunk of it, pair_forces.hpp) as a batch,
// one array per quantity: the gather fills
// the inputs from the grains, the law's loop (unit stride, independent iterations, so it vectorises)
// writes the outputs, the accumulation (pair_forces.hpp) and the contact power (contact_power.hpp)
// read them.
#include <cstddef>
#include <cstdint>
#include <vector>

#include "contact/evaluate_contact.hpp"
#include "contact/pair_view.hpp"
#include "core/grains.hpp"
#include "core/scalar_loops.hpp"
#include "neighbor/pair_list.hpp"

namespace vibrochute {

// Grows v to at least n elements, with headroom: sizes that creep up (contacts, pairs) then reach a
// capacity that lasts, and the step loop stops allocating.
template <class T, class A>
void grow_to(std::vector<T, A> &v, std::size_t n) {
  if (v.size() < n) v.resize(n + n / 4 + 16);
}

struct ContactBatch {
  Column dx, dy, dz, rsq;                  // separation x_i - x_j (periodic image), |.|^2
  Column ri, rj;                           // radii
  Column vrx, vry, vrz;                    // v_i - v_j
  Column wsx, wsy, wsz;                    // R_i w_i + R_j w_j
  Column pimi, pimj;                       // the inverse masses entering m_eff
  Column hx, hy, hz;                       // the spring: read, advanced, written back
  Column fx, fy, fz;                       // out: force on i (j gets the opposite)
  Column lx, ly, lz;                       // out: torque lever n x F_t (grain k gets -R_k l)
  Column overlap;                          // out
  Column damp;                             // out, ledger only: normal damping force on i = damp (dx, dy, dz)
  Column ftx, fty, ftz;                    // out, ledger only: tangential force on i
  Column power_damping, power_tangential;  // contact_power's scratch
  std::vector<std::uint32_t> gi, gj;       // the contact's grains (the accumulation and contact_power read them)
  void reserve_power(std::size_t n) { grow_to(power_damping, n), grow_to(power_tangential, n); }
  void reserve(std::size_t n) {
    if (dx.size() >= n) return;
    n += n / 4 + 16;  // headroom, as grow_to
    gi.resize(n), gj.resize(n);
    for (auto *v : {&dx, &dy, &dz, &rsq, &ri, &rj, &vrx, &vry, &vrz, &wsx,     &wsy,  &wsz, &pimi, &pimj,
                    &hx, &hy, &hz, &fx,  &fy, &fz, &lx,  &ly,  &lz,  &overlap, &damp, &ftx, &fty,  &ftz})
      v->resize(n);
  }
};

namespace detail {

// The batch's arrays as raw pointers (restrict: no two alias), with a contact's inputs and outputs
// read and written by index: the one place the batch's layout is spelled out.
struct BatchView {
  double *__restrict dx, *__restrict dy, *__restrict dz, *__restrict rsq, *__restrict ri, *__restrict rj;
  double *__restrict vrx, *__restrict vry, *__restrict vrz, *__restrict wsx, *__restrict wsy, *__restrict wsz;
  double *__restrict pimi, *__restrict pimj, *__restrict hx, *__restrict hy, *__restrict hz;
  double *__restrict fx, *__restrict fy, *__restrict fz, *__restrict lx, *__restrict ly, *__restrict lz;
  double *__restrict overlap, *__restrict damp, *__restrict ftx, *__restrict fty, *__restrict ftz;
  std::uint32_t *__restrict gi, *__restrict gj;
  explicit BatchView(ContactBatch &b)
      : dx(b.dx.data()),
        dy(b.dy.data()),
        dz(b.dz.data()),
        rsq(b.rsq.data()),
        ri(b.ri.data()),
        rj(b.rj.data()),
        vrx(b.vrx.data()),
        vry(b.vry.data()),
        vrz(b.vrz.data()),
        wsx(b.wsx.data()),
        wsy(b.wsy.data()),
        wsz(b.wsz.data()),
        pimi(b.pimi.data()),
        pimj(b.pimj.data()),
        hx(b.hx.data()),
        hy(b.hy.data()),
        hz(b.hz.data()),
        fx(b.fx.data()),
        fy(b.fy.data()),
        fz(b.fz.data()),
        lx(b.lx.data()),
        ly(b.ly.data()),
        lz(b.lz.data()),
        overlap(b.overlap.data()),
        damp(b.damp.data()),
        ftx(b.ftx.data()),
        fty(b.fty.data()),
        ftz(b.ftz.data()),
        gi(b.gi.data()),
        gj(b.gj.data()) {}

  [[gnu::always_inline]] ContactInput input(std::size_t k) const {
    return ContactInput{dx[k],  dy[k],  dz[k],  rsq[k], ri[k],  rj[k],   vrx[k],
                        vry[k], vrz[k], wsx[k], wsy[k], wsz[k], pimi[k], pimj[k]};
  }
  // What accumulation reads (forces, levers) and the overlap; with Ledger the ledger's parts too.
  template <class Tangential, bool Ledger>
  [[gnu::always_inline]] void set_output(std::size_t k, const ContactOutput &o) const {
    fx[k] = o.fx, fy[k] = o.fy, fz[k] = o.fz, lx[k] = o.lx, ly[k] = o.ly, lz[k] = o.lz, overlap[k] = o.overlap;
    if constexpr (Ledger) {
      damp[k] = o.damp;
      if constexpr (Tangential::has_force) ftx[k] = o.ftx, fty[k] = o.fty, ftz[k] = o.ftz;
    }
  }
};

// The second pass of a gather: what contacts [begin, end) read through their grains (gi, gj set).
VIBROCHUTE_SCALAR inline void gather_grain_inputs(const Grains &g, ContactBatch &b, std::size_t begin,
                                                  std::size_t end) {
  const BatchView v(b);
  for (std::size_t k = begin; k < end; ++k) {
    const GrainInputs q = grain_inputs(g, v.gi[k], v.gj[k]);
    v.ri[k] = q.ri, v.rj[k] = q.rj, v.vrx[k] = q.vrx, v.vry[k] = q.vry, v.vrz[k] = q.vrz;
    v.wsx[k] = q.wsx, v.wsy[k] = q.wsy, v.wsz[k] = q.wsz, v.pimi[k] = q.pimi, v.pimj[k] = q.pimj;
  }
}

// Gathers contacts' state into the batch at [out, out + count): contact k is pair selected[k]. Two
// passes: what is read through the pair (its grains, image shift, spring), then what is read
// through the grains. Each loop is short, so the core keeps many of its independent loads in
// flight (one pass was latency-bound: ~30 cycles a contact). The values are gather_contact's
// (grain_inputs is its second part).
template <class Tangential, bool Ledger>
VIBROCHUTE_SCALAR void gather_batch(const Grains &g, const PairList &pl, const std::uint32_t *selected,
                                    std::size_t count, std::uint32_t *touching, ContactBatch &b, std::size_t out) {
  const PairView pairs(g, pl);
  const BatchView v(b);
  for (std::size_t c = 0; c < count; ++c) {
    const std::size_t k = out + c;
    const std::uint32_t p = selected[c];
    touching[k] = p;
    v.gi[k] = pl.i[p], v.gj[k] = pl.j[p];
    const Separation s = pairs.separation(p);
    v.dx[k] = s.dx, v.dy[k] = s.dy, v.dz[k] = s.dz, v.rsq[k] = s.rsq;
    if constexpr (Tangential::needs_history) v.hx[k] = pl.hx[p], v.hy[k] = pl.hy[p], v.hz[k] = pl.hz[p];
  }
  gather_grain_inputs(g, b, out, out + count);
}

// The law over the batch's contacts [begin, end): unit-stride arrays in, arrays out, independent
// iterations.
template <class Normal, class Tangential, bool UpdateHistory, bool Ledger>
void batch_law(ContactBatch &b, std::size_t begin, std::size_t end, const ContactParams &c, double dt,
               bool tangential_damping) {
  const BatchView v(b);
#pragma GCC ivdep
  for (std::size_t k = begin; k < end; ++k) {
    double sx = v.hx[k], sy = v.hy[k], sz = v.hz[k];
    const ContactOutput o =
        evaluate_contact<Normal, Tangential>(v.input(k), sx, sy, sz, c, dt, UpdateHistory, tangential_damping);
    v.hx[k] = sx, v.hy[k] = sy, v.hz[k] = sz;
    v.set_output<Tangential, Ledger>(k, o);
  }
}

}  // namespace detail
}  // namespace vibrochute
