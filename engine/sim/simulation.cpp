#include "sim/simulation.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>

#include "integrate/velocity_verlet.hpp"

namespace vibrochute {

Physics physics_from_scene(const Scene& s) {
  Physics p;
  p.box = s.box;
  p.contact.kn = s.contact.kn;
  p.contact.kt = s.contact.kn * s.contact.kt_over_kn;
  p.contact.gamma_n = s.contact.gamma_n;
  p.contact.gamma_t = s.contact.gamma_t;
  p.contact.mu = s.contact.friction;
  p.normal = s.contact.normal;
  // With mu = 0 the Coulomb cap makes every tangential force zero: no history, no torque.
  p.friction = s.contact.tangential == "history" && s.contact.friction > 0 && p.contact.kt > 0;
  p.gravity_angle = s.gravity.angle;
  p.gravity = s.gravity.magnitude;
  if (s.vibrated()) p.motion = BaseMotion{s.vibration.amplitude, s.omega()};
  p.dt = s.run.dt;
  p.skin = s.run.skin;
  p.frozen_base = s.contact.base_mass == "frozen";
  return p;
}

namespace {
double largest_reach(const Grains& g) {
  double rmax = 0;
  for (double r : g.radius) rmax = std::max(rmax, r);
  return 2 * rmax;
}

// f += m g along one axis (fix gravity), restrict-qualified so it vectorises.
void add_weight(double* __restrict f, const double* __restrict m, double g, std::size_t n) {
  for (std::size_t i = 0; i < n; ++i) f[i] += m[i] * g;
}

void add_floor(Grains& g, const ContactParams& c) {
  // Frictionless flat wall at z = 0, same spring-dashpot, m_eff = m (an immovable wall).
  for (std::size_t i = 0; i < g.n_flowing; ++i) {
    const double overlap = g.radius[i] - g.z[i];
    if (overlap > 0) g.fz[i] += c.kn * overlap - g.mass[i] * c.gamma_n * g.vz[i];
  }
}
}  // namespace

Simulation::Simulation(Grains grains, const Physics& physics)
    : grains_(std::move(grains)), physics_(physics), neighbors_(physics.box, largest_reach(grains_), physics.skin) {
  const double theta = physics.gravity_angle * std::numbers::pi / 180.0;
  gx_ = physics.gravity * std::sin(theta);
  gz_ = -physics.gravity * std::cos(theta);
  for (std::size_t k = grains_.n_flowing; k < grains_.size(); ++k) {
    grains_.inv_mass[k] = 0.0;
    grains_.inv_inertia[k] = 0.0;
    grains_.pair_inv_mass[k] = physics.frozen_base ? 0.0 : 1.0 / grains_.mass[k];
    grains_.vx[k] = grains_.vy[k] = grains_.wx[k] = grains_.wy[k] = grains_.wz[k] = 0.0;
  }
  if (grains_.size() > 0xffffffffu) throw std::invalid_argument("too many grains");
  factors_ = IntegrationFactors(grains_, physics.dt);

  // Resolve the composition once.
  const bool hertz = physics.normal == "hertz";
  if (!hertz && physics.normal != "hooke") throw std::invalid_argument("unknown normal law " + physics.normal);
  const bool fric = physics.friction, moving = physics.motion.moving();
  kernel_name_ = std::string(hertz ? "hertz" : "hooke") + (fric ? "+history" : "+frictionless") +
                 (moving ? "+vibrated" : "+fixed");
  if (hertz) {
    forces_fn_ = fric ? &forces_impl<HertzNormal, HistoryTangential> : &forces_impl<HertzNormal, NoTangential>;
    if (fric) step_fn_ = moving ? &step_impl<HertzNormal, HistoryTangential, true> : &step_impl<HertzNormal, HistoryTangential, false>;
    else step_fn_ = moving ? &step_impl<HertzNormal, NoTangential, true> : &step_impl<HertzNormal, NoTangential, false>;
  } else {
    forces_fn_ = fric ? &forces_impl<HookeNormal, HistoryTangential> : &forces_impl<HookeNormal, NoTangential>;
    if (fric) step_fn_ = moving ? &step_impl<HookeNormal, HistoryTangential, true> : &step_impl<HookeNormal, HistoryTangential, false>;
    else step_fn_ = moving ? &step_impl<HookeNormal, NoTangential, true> : &step_impl<HookeNormal, NoTangential, false>;
  }
}

void Simulation::set_steps(std::int64_t steps) { steps_ = steps; }

void Simulation::refresh_integration_factors() { factors_ = IntegrationFactors(grains_, physics_.dt); }

template <class Normal, class Tangential>
void Simulation::forces_impl(Simulation& s, bool update_history) {
  Grains& g = s.grains_;
  g.zero_forces();
  s.stats_ = add_pair_forces<Normal, Tangential>(g, s.neighbors_.pairs(), s.physics_.contact, s.physics_.dt,
                                                 update_history, s.workspace_);
  add_weight(g.fx.data(), g.mass.data(), s.gx_, g.n_flowing);
  add_weight(g.fz.data(), g.mass.data(), s.gz_, g.n_flowing);
  if (s.physics_.floor) add_floor(g, s.physics_.contact);
}

template <class Normal, class Tangential, bool Moving>
void Simulation::step_impl(Simulation& s) {
  constexpr bool rotation = Tangential::has_force;
  Grains& g = s.grains_;
  initial_integrate<rotation>(g, s.factors_, s.physics_.dt);
  ++s.steps_;
  if constexpr (Moving) s.physics_.motion.apply(g, s.time());
  if (s.neighbors_.needs_rebuild(g)) s.neighbors_.build(g);
  forces_impl<Normal, Tangential>(s, true);
  final_integrate<rotation>(g, s.factors_);
}

void Simulation::setup() {
  if (physics_.motion.moving()) physics_.motion.apply(grains_, time());
  neighbors_.build(grains_);
  forces_fn_(*this, false);
}

void Simulation::step() { step_fn_(*this); }

void Simulation::compute_forces(bool update_history) { forces_fn_(*this, update_history); }

}  // namespace vibrochute
