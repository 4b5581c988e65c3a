#pragma once
// The contact laws a scene composes: one normal law and one tangential law, each a small type the
// force loop is instantiated with, so a combination costs nothing at run time and a law a scene
// does not call for runs no code (DESIGN.md, "Composing physics").
//
// The force between grains i and j follows LAMMPS pair gran/hooke/history (and gran/hertz/history),
// whose documented form is Silbert et al. (2001), eq. (1)-(4):
//   F = p(delta) [ (kn delta n - m_eff gamma_n v_n) - (kt s_t + m_eff gamma_t v_t) ],
// with p = 1 (Hooke, L3) or p = sqrt(delta R_i R_j / (R_i + R_j)) (Hertz, H3), s_t the tangential
// spring, kept per contact, and |F_t| <= mu |F_n|.
#include <cmath>

namespace vibrochute {

struct HookeNormal {
  static constexpr const char* name = "hooke";
  static double factor(double /*overlap*/, double /*ri*/, double /*rj*/, double /*radsum*/) { return 1.0; }
};

struct HertzNormal {
  static constexpr const char* name = "hertz";
  static double factor(double overlap, double ri, double rj, double radsum) {
    return std::sqrt(overlap * ri * rj / radsum);
  }
};

// Frictionless: no tangential force, no torque, so neither history nor rotation is needed.
struct NoTangential {
  static constexpr const char* name = "none";
  static constexpr bool has_force = false;
};

// Linear tangential spring with history and Coulomb cap (Cundall & Strack 1979; LAMMPS "shear
// history"): s += v_t dt, s projected onto the tangent plane, F_t = -(kt s + m_eff gamma_t v_t),
// and when |F_t| > mu |F_n| the spring is shortened so that |F_t| = mu |F_n|.
struct HistoryTangential {
  static constexpr const char* name = "history";
  static constexpr bool has_force = true;
};

struct ContactParams {
  double kn = 2e5, kt = 2e5 * 2.0 / 7.0, gamma_n = 50, gamma_t = 0, mu = 0.5;
};

}  // namespace vibrochute
