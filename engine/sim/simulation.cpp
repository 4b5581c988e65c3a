#include "sim/simulation.hpp"

#include <atomic>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

#include "contact/contact_power.hpp"
#include "contact/pair_view.hpp"
#include "integrate/kick_from_rows.hpp"
#include "integrate/velocity_verlet.hpp"
#include "neighbor/displacement.hpp"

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
  // A tangential law whose force vanishes for these constants (history with mu = 0: the Coulomb cap
  // makes every tangential force zero) runs as none: no history, no torque.
  p.tangential = TangentialLaws::visit(s.contact.tangential, [&p]<class Tangential>(Tangential) {
    return Tangential::vanishes(p.contact) ? NoTangential::names.scene : Tangential::names.scene;
  });
  p.gravity_angle = s.gravity.angle;
  p.gravity = s.gravity.magnitude;
  if (s.vibrated()) p.motion = BaseMotion{s.vibration.amplitude, s.omega()};
  p.dt = s.run.dt;
  p.skin = s.run.skin;
  p.frozen_base = s.contact.base_mass == "frozen";
  p.reorder = s.run.reorder == "cells";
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

// sum of m q over the flowing grains (q: a coordinate).
double mass_moment(const Grains& g, const Column& q) {
  double s = 0;
  for (std::size_t i = 0; i < g.n_flowing; ++i) s += g.mass[i] * q[i];
  return s;
}

void add_floor(Grains& g, const ContactParams& c, std::size_t b, std::size_t e) {
  // Frictionless flat wall at z = 0, same spring-dashpot, m_eff = m (an immovable wall).
  for (std::size_t i = b; i < std::min(e, g.n_flowing); ++i) {
    const double overlap = g.radius[i] - g.z[i];
    if (overlap > 0) g.fz[i] += c.kn * overlap - g.mass[i] * c.gamma_n * g.vz[i];
  }
}

// Gravity (and the floor) on the flowing grains among slots [b, e).
void add_body_forces(Grains& g, double gx, double gz, bool floor, const ContactParams& c, std::size_t b,
                     std::size_t e) {
  e = std::min(e, g.n_flowing);
  if (b >= e) return;
  add_weight(g.fx.data() + b, g.mass.data() + b, gx, e - b);
  add_weight(g.fz.data() + b, g.mass.data() + b, gz, e - b);
  if (floor) add_floor(g, c, b, e);
}
// Physics has no defaults of its own (they are the scene's): a time step or skin never set is refused.
const Physics& checked(const Physics& p) {
  const ContactParams& c = p.contact;
  const bool contact_set = std::isfinite(c.kn) && std::isfinite(c.kt) && std::isfinite(c.gamma_n) &&
                           std::isfinite(c.gamma_t) && std::isfinite(c.mu);
  if (!(p.dt > 0) || !(p.skin >= 0) || !contact_set || p.normal.empty() || p.tangential.empty())
    throw std::invalid_argument(
        "Physics: dt, skin, the contact constants or the laws are unset or impossible (start from "
        "physics_from_scene)");
  return p;
}
}  // namespace

Simulation::Simulation(Grains grains, const Physics& physics)
    : grains_(std::move(grains)),
      physics_(checked(physics)),
      neighbors_(physics.box, largest_reach(grains_), physics.skin) {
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
  clock_ = StepClock(physics.dt);

  // Resolve the composition once: the laws the physics names (the lists in contact_laws.hpp), the
  // base motion and the ledger.
  if (physics.ledger && physics.floor) throw std::invalid_argument("the energy ledger does not book the floor wall");
  const bool moving = physics.motion.moving(), with_ledger = physics.ledger;
  NormalLaws::visit(physics.normal, [&]<class Normal>(Normal) {
    TangentialLaws::visit(physics.tangential, [&]<class Tangential>(Tangential) {
      kernel_ = moving ? (with_ledger ? &kernel<Normal, Tangential, true, true>()
                                      : &kernel<Normal, Tangential, true, false>())
                       : (with_ledger ? &kernel<Normal, Tangential, false, true>()
                                      : &kernel<Normal, Tangential, false, false>());
      kernel_name_ = std::string(Normal::names.kernel) + "+" + std::string(Tangential::names.kernel) +
                     (moving ? "+vibrated" : "+fixed") + (with_ledger ? "+ledger" : "");
    });
  });
  defers_kick_ = !with_ledger && !physics.floor;
}

template <class Normal, class Tangential, bool Moving, bool Ledger>
const Simulation::Kernel& Simulation::kernel() {
  static constexpr Kernel k{&step_impl<Normal, Tangential, Moving, Ledger>, &forces_impl<Normal, Tangential, Ledger>,
                            Ledger ? &ledger_start<Tangential, Moving> : nullptr,
                            &add_elastic_energy<Normal, Tangential>, &finish_kick<Tangential::needs_rotation>};
  return k;
}

template <bool Rotation>
void Simulation::finish_kick(const Simulation& s) {
  ContactWorkspace& ws = s.workspace_;
  if (ws.forces_in_rows) {
    detail::unpack_forces(ws.forces.data(), s.grains_);  // the columns were zero: the sums are theirs
    ws.forces_in_rows = false, ws.forces_zero = true;
  }
  final_integrate<Rotation, true>(s.grains_, s.factors_, 0, s.grains_.size(), s.gx_, s.gz_);
  s.kick_deferred_ = false;
}

void Simulation::set_steps(std::int64_t steps) { steps_ = steps; }

void Simulation::switch_time_step(double dt) {
  if (!(dt > 0)) throw std::invalid_argument("switch_time_step: dt must be > 0");
  if (clock_.switched()) throw std::logic_error("switch_time_step: a run's time step changes once");
  set_clock(clock_.switched_at(steps_, dt));
}

void Simulation::set_clock(const StepClock& clock) {
  clock_ = clock;
  physics_.dt = clock_.dt_at(steps_);
  refresh_integration_factors();
}

void Simulation::set_threads(int threads) {
  if (threads < 1) throw std::invalid_argument("threads must be at least 1, got " + std::to_string(threads));
  if (threads == this->threads()) return;
  team_ = TeamHandle(threads);
}

void Simulation::refresh_integration_factors() {
  finish_step();  // by the factors the last step ran with
  factors_.assign(grains_, physics_.dt);
}

template <class Normal, class Tangential, bool Ledger>
void Simulation::forces_impl(Simulation& s, bool update_history) {
  Grains& g = s.grains_;
  g.zero_forces();
  // Contact forces; then, per member, once its grains' contact forces are summed: gravity (and the floor).
  const auto gravity = [&s, &g](int, std::size_t b, std::size_t e) {
    add_body_forces(g, s.gx_, s.gz_, s.physics_.floor, s.physics_.contact, b, e);
  };
  s.stats_ = add_pair_forces<Normal, Tangential, Ledger>(g, s.neighbors_.pairs(), s.physics_.contact, s.physics_.dt,
                                                         update_history, s.workspace_, s.team_.get(), gravity);
}

template <class Tangential, bool Moving>
void Simulation::ledger_powers(Simulation& s, double& base, double& damping, double& tangential) {
  const Grains& g = s.grains_;
  const ContactPower p = contact_power<Tangential>(g, s.workspace_);
  damping = p.normal_damping;
  tangential = p.tangential;
  base = 0.0;
  // The contact forces on the base grains (they feel nothing else) against the base's velocity:
  // minus their power is what the base does on the grains.
  if constexpr (Moving)
    for (std::size_t k = g.n_flowing; k < g.size(); ++k)
      base -= g.fx[k] * g.vx[k] + g.fy[k] * g.vy[k] + g.fz[k] * g.vz[k];
}

template <class Tangential, bool Moving>
void Simulation::ledger_start(Simulation& s) {
  EnergyLedger& l = s.ledger_;
  l = EnergyLedger{};
  ledger_powers<Tangential, Moving>(s, l.power_base, l.power_normal_damping, l.power_tangential);
  l.initial = s.mechanical_energy();
  l.mass_x0 = mass_moment(s.grains_, s.grains_.x);
  for (std::size_t k = 0; k < s.grains_.n_flowing; ++k) l.layer_weight += s.grains_.mass[k] * s.physics_.gravity;
  l.mass_z0 = mass_moment(s.grains_, s.grains_.z);
}

double Simulation::work_of_gravity() const {
  return gx_ * (mass_moment(grains_, grains_.x) - ledger_.mass_x0) +
         gz_ * (mass_moment(grains_, grains_.z) - ledger_.mass_z0);
}

template <class Normal, class Tangential, bool Moving, bool Ledger>
void Simulation::step_impl(Simulation& s) {
  constexpr bool rotation = Tangential::needs_rotation;
  Grains& g = s.grains_;
  const double dt = s.physics_.dt;
  Team* team = s.team_.get();
  const int members = vibrochute::members(team);
  // The first half kick and drift, the forces zeroed for the force loop: each member its share of
  // the slots; the last step's deferred end first, in the same pass. While the near list is of the
  // current pair list, the drift tests it too (the grains it leaves beyond near skin / 2; the base
  // grains are tested after the base has moved).
  // The last step's sums still in the workspace's rows (one thread, kick deferred: below) are read
  // from there (integrate/kick_from_rows.hpp), on this thread also for a team (after a switch of threads).
  ContactWorkspace& ws = s.workspace_;
  const bool watch = detail::near_list_of(g, s.neighbors_.pairs(), ws);
  const double near_half = 0.5 * ws.near.skin;
  const DriftWatch w{ws.near.x0.data(), ws.near.y0.data(), ws.near.z0.data(), near_half * near_half};
  std::atomic<std::size_t> beyond{0};
  const bool finish_last = s.kick_deferred_;
  const DriftWatch* watched = watch ? &w : nullptr;
  if (ws.forces_in_rows) {
    if (!finish_last) throw std::logic_error("step: forces kept in rows without a deferred kick");
    beyond = initial_integrate_from_rows<rotation>(g, ws.forces.data(), s.factors_, dt, watched, s.gx_, s.gz_);
    ws.forces_in_rows = false, ws.forces_zero = true;
  } else {
    run_members(team, [&](int t) {
      const Range r = share(g.size(), t, members);
      const std::size_t b =
          finish_last ? initial_integrate<rotation, true>(g, s.factors_, dt, r.begin, r.end, watched, s.gx_, s.gz_)
                      : initial_integrate<rotation>(g, s.factors_, dt, r.begin, r.end, watched);
      if (b != 0) beyond += b;
    });
  }
  s.kick_deferred_ = false;
  ++s.steps_;
  if constexpr (Moving) s.physics_.motion.apply(g, s.time());
  // Without a near list of this pair list, detail::near_list_holds would say no without a pass.
  bool near_holds = false;
  if (watch) {
    const std::size_t f = g.n_flowing, n = g.size();
    near_holds = beyond == 0 && !any_displaced_beyond(g.x.data() + f, g.y.data() + f, g.z.data() + f, w.x0 + f,
                                                      w.y0 + f, w.z0 + f, n - f, w.limit_sq);
  }
  if (s.neighbour_list_outdated(near_holds)) {
    // The rebuild wraps positions into the box: gravity's reference moves with them.
    if constexpr (Ledger) s.ledger_.mass_x0 -= mass_moment(g, g.x);
    s.springs_home();
    if (s.neighbors_.build(g, s.physics_.reorder)) s.refresh_integration_factors();  // slots renumbered
    if constexpr (Ledger) s.ledger_.mass_x0 += mass_moment(g, g.x);
  }
  // The contact forces; then, unless deferred to the next step's first pass, per member as soon as
  // its grains' contact forces are summed (no barrier between): gravity and the second half kick of
  // those grains. So the step's second half runs inside the force call, here.
  const auto gravity_and_second_half_kick = [&](int, std::size_t b, std::size_t e) {
    if (s.defers_kick_) return;
    if (s.physics_.floor) {
      add_body_forces(g, s.gx_, s.gz_, true, s.physics_.contact, b, e);
      final_integrate<rotation>(g, s.factors_, b, e);
    } else {
      final_integrate<rotation, true>(g, s.factors_, b, e, s.gx_, s.gz_);  // the weight added in the kick's pass
    }
  };
  s.stats_ =
      add_pair_forces<Normal, Tangential, Ledger>(g, s.neighbors_.pairs(), s.physics_.contact, dt, true, s.workspace_,
                                                  team, gravity_and_second_half_kick, s.defers_kick_);
  s.kick_deferred_ = s.defers_kick_;
  if constexpr (Ledger) {
    // Trapezoid of each power between the last force evaluation and this one (energy_ledger.hpp).
    EnergyLedger& l = s.ledger_;
    double base, damping, tangential;
    ledger_powers<Tangential, Moving>(s, base, damping, tangential);
    const double h = 0.5 * dt;
    l.work_base += h * (l.power_base + base);
    l.work_normal_damping += h * (l.power_normal_damping + damping);
    l.work_tangential += h * (l.power_tangential + tangential);
    l.power_base = base, l.power_normal_damping = damping, l.power_tangential = tangential;
  }
}

// While the near list holds (no grain has moved near skin / 2 since it was made: the drift counted
// them) and the positions it was made at lie within `offset`
// of the neighbour list's reference, no grain has moved offset + near skin / 2 from that reference
// (the triangle inequality): below skin / 2, the neighbour list's own pass would say no rebuild, and
// is skipped. The answer is the same, so the bits are; the force loop is told the near list's.
bool Simulation::neighbour_list_outdated(bool near_holds) {
  const PairList& pl = neighbors_.pairs();
  ContactWorkspace& ws = workspace_;
  const Grains& g = grains_;
  if (neighbors_.builds() == 0 || neighbors_.reference_x().size() != g.size()) return neighbors_.needs_rebuild(g);
  ws.near_holds = near_holds ? 1 : 0;
  if (!near_holds) return neighbors_.needs_rebuild(g);
  NearOffset& o = near_offset_;
  if (o.generation != pl.generation || o.builds != ws.near.builds) {
    o.sq = largest_offset_sq(ws.near.x0.data(), ws.near.y0.data(), ws.near.z0.data(), neighbors_.reference_x().data(),
                             neighbors_.reference_y().data(), neighbors_.reference_z().data(), g.size());
    o.generation = pl.generation, o.builds = ws.near.builds;
  }
  // A relative margin far above the round-off of either test's squared distances.
  const double reach = std::sqrt(o.sq) + 0.5 * ws.near.skin;
  if (reach < 0.5 * neighbors_.skin() * (1 - 1e-9)) return false;
  return neighbors_.needs_rebuild(g);
}

void Simulation::springs_home() const { detail::return_springs(neighbors_.pairs(), workspace_); }

MechanicalEnergy Simulation::mechanical_energy() const {
  finish_step();
  springs_home();
  MechanicalEnergy e;
  const Grains& g = grains_;
  for (std::size_t k = 0; k < g.n_flowing; ++k) {
    e.translational += 0.5 * g.mass[k] * (g.vx[k] * g.vx[k] + g.vy[k] * g.vy[k] + g.vz[k] * g.vz[k]);
    const double inertia = 0.4 * g.mass[k] * g.radius[k] * g.radius[k];
    e.rotational += 0.5 * inertia * (g.wx[k] * g.wx[k] + g.wy[k] * g.wy[k] + g.wz[k] * g.wz[k]);
  }
  kernel_->add_elastic_energy(*this, e);
  return e;
}

// The contacts' elastic energy, each law's own (contact_laws.hpp).
template <class Normal, class Tangential>
void Simulation::add_elastic_energy(const Simulation& s, MechanicalEnergy& e) {
  const Grains& g = s.grains_;
  const PairList& pl = s.neighbors_.pairs();
  const ContactParams& c = s.physics_.contact;
  const PairView pairs(g, pl);
  for (std::size_t p = 0; p < pl.size(); ++p) {
    const double rsq = pairs.separation(p).rsq, radsum = pairs.radsum(p);
    if (rsq >= radsum * radsum) continue;
    const double overlap = radsum - std::sqrt(rsq);
    const double poly = Normal::factor(overlap, g.radius[pl.i[p]], g.radius[pl.j[p]], radsum);
    e.normal_elastic += Normal::elastic_energy(c, overlap, poly);
    if constexpr (Tangential::needs_history)
      e.tangential_elastic += Tangential::elastic_energy(c, poly, pl.hx[p], pl.hy[p], pl.hz[p]);
  }
}

void Simulation::setup() {
  finish_step();
  if (physics_.motion.moving()) physics_.motion.apply(grains_, time());
  springs_home();
  if (neighbors_.build(grains_, physics_.reorder)) refresh_integration_factors();
  setup_keeping_list();
}

void Simulation::setup_keeping_list() {
  finish_step();
  if (physics_.motion.moving()) physics_.motion.apply(grains_, time());
  kernel_->forces(*this, false);
  if (physics_.ledger) kernel_->ledger_start(*this);
}

void Simulation::step() { kernel_->step(*this); }

void Simulation::compute_forces(bool update_history) {
  finish_step();
  kernel_->forces(*this, update_history);
}

}  // namespace vibrochute
