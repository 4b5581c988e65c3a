#pragma once
// The contact laws a scene composes: one normal law and one tangential law, each an evaluator type
// (after HOOMD-blue's PotentialPair<Evaluator> and LAMMPS GRANULAR's sub-model slots) holding its
// force, its elastic energy (for the energy ledger), what it needs (history, rotation) and its names
// (scene, kernel, LAMMPS, LIGGGHTS). The force loops are instantiated with the pair, so a combination
// costs nothing at run time and a law a scene does not call for runs no code (DESIGN.md, "Composing
// physics"). A new law is one type here and one row in the lists at the bottom.
//
// The force between grains i and j follows LAMMPS pair gran/hooke/history (and gran/hertz/history),
// whose documented form is Silbert et al. (2001), eq. (1)-(4):
//   F = p(delta) [ (kn delta n - m_eff gamma_n v_n) - (kt s_t + m_eff gamma_t v_t) ],
// with p = 1 (Hooke, L3) or p = sqrt(delta R_i R_j / (R_i + R_j)) (Hertz, H3), s_t the tangential
// spring, kept per contact, and |F_t| <= mu |F_n|.
#include <cmath>
#include <limits>

#include "contact/law_list.hpp"

namespace vibrochute {

// The laws' constants. Their values, and the paper's defaults, come from the scene's [contact]
// (physics_from_scene, sim/simulation.hpp); unset they are NaN, so forces computed without a scene are
// NaN, not quietly some other contact's.
struct ContactParams {
  static constexpr double unset = std::numeric_limits<double>::quiet_NaN();
  double kn = unset, kt = unset, gamma_n = unset, gamma_t = unset, mu = unset;
};

// One touching pair as the laws read it, seen from i: del = x_i - x_j at the pair's periodic image.
struct Contact {
  double dx, dy, dz, rsq;          // del, |del|^2
  double r, rinv, rsqinv;          // |del|, 1 / |del|, 1 / |del|^2
  double ri, rj, radsum, overlap;  // radii, R_i + R_j, delta = R_i + R_j - r
  double vrx, vry, vrz;            // v_i - v_j
  double vnnr;                     // r (v_rel . n)
  double wsx, wsy, wsz;            // R_i w_i + R_j w_j
  double meff;                     // m_eff (a frozen base grain's inverse mass enters as 0)
};

// ---- Normal laws: force(contact, params) -> NormalForce; elastic_energy for the ledger. ----

// A normal law's force on i, F_n = ccel del; damp is its damping part (the ledger's: F_damp = damp del)
// and poly the factor p(delta) the tangential law scales by as well.
struct NormalForce {
  double ccel, damp, poly;
};

// LAMMPS's spring-dashpot times p(delta), along del divided by r: p (kn delta / r - m_eff gamma_n v_n / r).
[[gnu::always_inline]] inline NormalForce scaled_spring_dashpot(const Contact& q, const ContactParams& c, double poly) {
  const double ccel = (c.kn * q.overlap * q.rinv - q.meff * c.gamma_n * q.vnnr * q.rsqinv) * poly;
  const double damp = -(q.meff * c.gamma_n * q.vnnr * q.rsqinv) * poly;
  return NormalForce{ccel, damp, poly};
}

// Silbert's L3, LAMMPS gran/hooke/history: p = 1.
struct HookeNormal {
  static constexpr LawNames names{"hooke", "Silbert L3", "hooke", "hooke", "hooke/stiffness", " absolute_damping off"};
  static double factor(double /*overlap*/, double /*ri*/, double /*rj*/, double /*radsum*/) { return 1.0; }
  [[gnu::always_inline]] static NormalForce force(const Contact& q, const ContactParams& c) {
    return scaled_spring_dashpot(q, c, 1.0);
  }
  // F_n = kn delta: U_n = kn delta^2 / 2 (poly = 1).
  static double elastic_energy(const ContactParams& c, double overlap, double poly) {
    return 0.5 * c.kn * overlap * overlap * poly;
  }
};

// Silbert's H3, LAMMPS gran/hertz/history: p = sqrt(delta R_i R_j / (R_i + R_j)). LIGGGHTS's
// hertz/stiffness always takes the damping times m_eff (no absolute_damping keyword).
struct HertzNormal {
  static constexpr LawNames names{"hertz", "H3", "hertz", "hertz", "hertz/stiffness", ""};
  static double factor(double overlap, double ri, double rj, double radsum) {
    return std::sqrt(overlap * ri * rj / radsum);
  }
  [[gnu::always_inline]] static NormalForce force(const Contact& q, const ContactParams& c) {
    return scaled_spring_dashpot(q, c, factor(q.overlap, q.ri, q.rj, q.radsum));
  }
  // F_n = kn delta p(delta), p = sqrt(delta R_eff): U_n = 2/5 kn delta^2 p.
  static double elastic_energy(const ContactParams& c, double overlap, double poly) {
    return 0.4 * c.kn * overlap * overlap * poly;
  }
};

// ---- Tangential laws: what they need, force(...) -> TangentialForce, elastic_energy. ----

// A tangential law's force on i (j gets the opposite) and its torque lever n x F_t (grain k of the
// pair gets -R_k l).
struct TangentialForce {
  double fx, fy, fz, lx, ly, lz;
};

// Frictionless: no tangential force, no torque, so neither history nor rotation is needed. LAMMPS and
// LIGGGHTS run it as the history law with xmu = 0, which caps every tangential force at zero.
struct NoTangential {
  static constexpr LawNames names{"none", "", "frictionless", "history", "history", " tangential_damping off"};
  static constexpr bool has_force = false, needs_history = false, needs_rotation = false;
  static bool vanishes(const ContactParams& /*c*/) { return true; }
  static double exported_friction(const ContactParams& /*c*/) { return 0.0; }
};

// Linear tangential spring with history and Coulomb cap (Cundall & Strack 1979; LAMMPS "shear
// history"): s += v_t dt, s projected onto the tangent plane, F_t = -(kt s + m_eff gamma_t v_t),
// and when |F_t| > mu |F_n| the spring is shortened so that |F_t| = mu |F_n|.
struct HistoryTangential {
  static constexpr LawNames names{"history", "Coulomb-capped spring",  "history", "history",
                                  "history", " tangential_damping off"};
  static constexpr bool has_force = true, needs_history = true, needs_rotation = true;
  // With mu = 0 (or kt = 0) the Coulomb cap makes every tangential force zero: NoTangential runs.
  static bool vanishes(const ContactParams& c) { return !(c.mu > 0 && c.kt > 0); }
  static double exported_friction(const ContactParams& c) { return c.mu; }

  // Spring (hx, hy, hz) advanced in place when update_history. Straight-line code (the sliding test
  // is a select), so the production loop over contiguous contacts vectorises.
  [[gnu::always_inline]] static TangentialForce force(const Contact& q, const NormalForce& n, double& hx, double& hy,
                                                      double& hz, const ContactParams& c, double dt,
                                                      bool update_history, bool tangential_damping) {
    const double dx = q.dx, dy = q.dy, dz = q.dz, rsqinv = q.rsqinv, rinv = q.rinv, vnnr = q.vnnr;
    const double poly = n.poly;
    // Relative velocity of the contact points, tangential part: v_t - (R_i w_i + R_j w_j) x n.
    const double vnx = dx * vnnr * rsqinv, vny = dy * vnnr * rsqinv, vnz = dz * vnnr * rsqinv;
    const double vtx = q.vrx - vnx, vty = q.vry - vny, vtz = q.vrz - vnz;
    const double wrx = q.wsx * rinv, wry = q.wsy * rinv, wrz = q.wsz * rinv;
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
    const double damp_t = q.meff * c.gamma_t;
    double fsx = -(c.kt * sx + damp_t * vtrx) * poly;
    double fsy = -(c.kt * sy + damp_t * vtry) * poly;
    double fsz = -(c.kt * sz + damp_t * vtrz) * poly;
    const double fs2 = fsx * fsx + fsy * fsy + fsz * fsz;
    const double fn = c.mu * std::abs(n.ccel * q.r);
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
    // Torque on each grain k of the pair: -R_k (n x F_t).
    return TangentialForce{
        fsx, fsy, fsz, rinv * (dy * fsz - dz * fsy), rinv * (dz * fsx - dx * fsz), rinv * (dx * fsy - dy * fsx)};
  }
  // U_t = kt p(delta) |s|^2 / 2.
  static double elastic_energy(const ContactParams& c, double poly, double hx, double hy, double hz) {
    return 0.5 * c.kt * poly * (hx * hx + hy * hy + hz * hz);
  }
};

// The laws a scene may name, one row each, in the order `vibrochute keys` lists them.
using NormalLaws = LawList<HookeNormal, HertzNormal>;
using TangentialLaws = LawList<HistoryTangential, NoTangential>;

}  // namespace vibrochute
