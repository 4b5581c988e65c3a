#pragma once
// One touching pair: its inputs gathered from the grains, the composed law (normal + tangential,
// contact_laws.hpp) evaluated on them, and the result added to the two grains. Both force loops
// (pair_forces.hpp) go through these functions, so they agree bit for bit.
#include <cmath>
#include <cstdint>

#include "contact/contact_laws.hpp"
#include "contact/pair_view.hpp"
#include "core/grains.hpp"

namespace vibrochute::detail {

// What one contact's inputs read through its grains (the same operations in both loops).
struct GrainInputs {
  double ri, rj, vrx, vry, vrz, wsx, wsy, wsz, pimi, pimj;
};

[[gnu::always_inline]] inline GrainInputs grain_inputs(const Grains& g, std::uint32_t i, std::uint32_t j) {
  const double ri = g.radius[i], rj = g.radius[j];
  return GrainInputs{ri,
                     rj,
                     g.vx[i] - g.vx[j],
                     g.vy[i] - g.vy[j],
                     g.vz[i] - g.vz[j],
                     ri * g.wx[i] + rj * g.wx[j],
                     ri * g.wy[i] + rj * g.wy[j],
                     ri * g.wz[i] + rj * g.wz[j],
                     g.pair_inv_mass[i],
                     g.pair_inv_mass[j]};
}

// One contact's inputs, as the gather writes them: its separation, then what its grains give.
struct ContactInput {
  double dx, dy, dz, rsq, ri, rj, vrx, vry, vrz, wsx, wsy, wsz, pimi, pimj;
};

[[gnu::always_inline]] inline ContactInput gather_contact(const Grains& g, std::uint32_t i, std::uint32_t j,
                                                          const Separation& s) {
  const GrainInputs q = grain_inputs(g, i, j);
  return ContactInput{s.dx, s.dy, s.dz, s.rsq, q.ri, q.rj, q.vrx, q.vry, q.vrz, q.wsx, q.wsy, q.wsz, q.pimi, q.pimj};
}

// What the laws read, derived from the inputs.
[[gnu::always_inline]] inline Contact contact_of(const ContactInput& in) {
  const double r = std::sqrt(in.rsq);
  const double radsum = in.ri + in.rj;
  return Contact{in.dx,
                 in.dy,
                 in.dz,
                 in.rsq,
                 r,
                 1.0 / r,
                 1.0 / in.rsq,
                 in.ri,
                 in.rj,
                 radsum,
                 radsum - r,
                 in.vrx,
                 in.vry,
                 in.vrz,
                 in.vrx * in.dx + in.vry * in.dy + in.vrz * in.dz,
                 in.wsx,
                 in.wsy,
                 in.wsz,
                 1.0 / (in.pimi + in.pimj)};
}

struct ContactOutput {
  double fx, fy, fz, lx, ly, lz, overlap;
  double damp, ftx, fty, ftz;  // the ledger's parts of the force (dead code unless stored)
};

// The composed law of one touching pair, spring (hx, hy, hz) advanced in place when update_history.
// Straight-line code, so the production loop over contiguous contacts vectorises; lane by lane it
// computes exactly what the scalar call does.
template <class Normal, class Tangential>
[[gnu::always_inline]] inline ContactOutput evaluate_contact(const ContactInput& in, double& hx, double& hy, double& hz,
                                                             const ContactParams& c, double dt, bool update_history,
                                                             bool tangential_damping) {
  const Contact q = contact_of(in);
  const NormalForce n = Normal::force(q, c);
  ContactOutput out{q.dx * n.ccel, q.dy * n.ccel, q.dz * n.ccel, 0.0, 0.0, 0.0, q.overlap, n.damp, 0.0, 0.0, 0.0};
  if constexpr (Tangential::has_force) {
    const TangentialForce t = Tangential::force(q, n, hx, hy, hz, c, dt, update_history, tangential_damping);
    out.fx += t.fx;
    out.fy += t.fy;
    out.fz += t.fz;
    out.ftx = t.fx, out.fty = t.fy, out.ftz = t.fz;
    out.lx = t.lx, out.ly = t.ly, out.lz = t.lz;
  }
  return out;
}

// Adds one contact's result to one of its grains: the force on i (+F) or on j (-F); the torque on
// grain k of the pair is -R_k l for both.
template <class Tangential, bool OnI>
[[gnu::always_inline]] inline void accumulate_side(Grains& g, std::uint32_t k, double fx, double fy, double fz,
                                                   double lx, double ly, double lz) {
  if constexpr (OnI)
    g.fx[k] += fx, g.fy[k] += fy, g.fz[k] += fz;
  else
    g.fx[k] -= fx, g.fy[k] -= fy, g.fz[k] -= fz;
  if constexpr (Tangential::needs_rotation) {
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

}  // namespace vibrochute::detail
