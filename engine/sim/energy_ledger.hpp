#pragma once
// The energy ledger of a run: where the energy of the flowing grains came from and where it went,
// summed step by step the way velocity Verlet moves it, so that it closes to the integrator's own
// error (O(dt^2), bounded) and anything else (a force the grains feel but the books miss, a torque
// of the wrong sign, an elastic force that is not the gradient of its energy, a run going unstable)
// shows as a residual:
//
//   W_gravity + W_base - D_normal - D_friction - (E(t) - E(0)) = residual,
//   E = kinetic (translational + rotational, flowing grains) + elastic (normal and tangential springs).
//
// How each term is discretised (n: the step's force evaluation, v^n the full-step velocities after
// the second half kick, v^{n+1/2} the drift velocities):
// - W_gravity = sum_i m_i g . (x_i(t) - x_i(0)): the exact position changes, the periodic wraps of the
//   neighbour list added back (x^{n+1} - x^n = dt v^{n+1/2}, so this is the drifts' work to rounding).
// - Velocity Verlet changes the kinetic energy over a step by exactly
//   dt/2 (F^n . v^n + F^{n+1} . v^{n+1}) + dt^2/8m (|F^n|^2 - |F^{n+1}|^2): the trapezoid of the power at
//   the full-step velocities, plus a term that telescopes to a bounded dt^2 |F|^2 / 8m. So every
//   contact work is that trapezoid of its power at v^n, not at the half-step velocity the force read:
//   with v^{n-1/2} the normal damping alone would leave a systematic error gamma_n dt / 2 of D_normal
//   (O(dt), 1.3e-3 at the paper's dt).
// - W_base: power -sum_{base grains} F_k . v_base (the contact forces on the base times its velocity
//   z_b' = A omega cos(omega t), which the base grains carry), trapezoid in time.
// - D_normal = -trapezoid of sum_contacts F_damp . (v_i - v_j).
// - D_friction = -(trapezoid of the tangential forces' and torques' power) - (U_t(t) - U_t(0)): the work
//   the grains lose to the tangential force minus what the springs store. It holds Coulomb sliding,
//   the spring's projection onto the tangent plane (LAMMPS's, O(dt) per contact-step) and tangential
//   damping, as the contact law applies them.
// - U_n = 1/2 kn delta^2 (Hooke) or 2/5 kn sqrt(R_eff) delta^(5/2) (Hertz); U_t = 1/2 kt p(delta) |s|^2.
// What is left is the trapezoid error of the normal elastic work against U_n, of W_base against the
// exact base motion, and the telescoping kinetic term: all O(dt^2).
#include <cstdint>

namespace vibrochute {

struct MechanicalEnergy {
  double translational = 0, rotational = 0;           // kinetic energy of the flowing grains, m_d g d
  double normal_elastic = 0, tangential_elastic = 0;  // of the contacts' springs, m_d g d
  double total() const { return translational + rotational + normal_elastic + tangential_elastic; }
};

// The ledger's running state (a simulation's, saved in checkpoints).
struct EnergyLedger {
  // Gravity's work is m g . (x(t) - x(0)) summed over the flowing grains: the sums of m x and m z at
  // t = 0, the x one moved by every periodic wrap since, so that W_gravity = gx (sum m x - mass_x0)
  // + gz (sum m z - mass_z0) at any time (m_d d).
  double mass_x0 = 0, mass_z0 = 0;
  double work_base = 0;            // m_d g d, since t = 0
  double work_normal_damping = 0;  // <= 0
  double work_tangential = 0;      // of the tangential forces and their torques (<= 0 but for springs)
  // The powers at the last force evaluation, the left end of the next trapezoid.
  double power_base = 0, power_normal_damping = 0, power_tangential = 0;
  MechanicalEnergy initial;  // at t = 0
  double layer_weight = 0;   // sum of m g over the flowing grains: lifting them by d costs this (m_d g d)
};

// The books balanced at a time, from the ledger and the mechanical energy then.
struct LedgerBalance {
  double work_gravity = 0, work_base = 0, dissipated_normal = 0, dissipated_friction = 0;
  double energy_change = 0;  // E(t) - E(0)
  double residual = 0;       // W_gravity + W_base - D_normal - D_friction - (E(t) - E(0))
  // The scale the residual is judged against: energy dissipated so far plus energy held now,
  // D_normal + D_friction + E(t) (for a conservative system, E), plus the work of lifting the layer
  // by one diameter, sum m g d: a floor, so that the first impacts of a run starting at rest (whose
  // dt^2 error is of the energy they are about to exchange, not yet booked) are not judged against ~0.
  double scale = 0;
  double relative_residual() const { return scale > 0 ? residual / scale : 0.0; }
};

// `work_gravity` from the current positions (Simulation::ledger_balance).
inline LedgerBalance balance(const EnergyLedger& l, const MechanicalEnergy& now, double work_gravity) {
  LedgerBalance b;
  b.work_gravity = work_gravity;
  b.work_base = l.work_base;
  b.dissipated_normal = -l.work_normal_damping;
  b.dissipated_friction = -l.work_tangential - (now.tangential_elastic - l.initial.tangential_elastic);
  b.energy_change = now.total() - l.initial.total();
  b.residual = b.work_gravity + b.work_base - b.dissipated_normal - b.dissipated_friction - b.energy_change;
  b.scale = b.dissipated_normal + b.dissipated_friction + now.total() + l.layer_weight;
  return b;
}

}  // namespace vibrochute
