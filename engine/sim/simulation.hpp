#pragma once
// One DEM simulation: grains, neighbours, the composed contact laws, gravity, base kinematics, and
// the velocity-Verlet step. The laws are resolved once, at construction, into one instantiation of
// the templated step: a scene runs no code for an effect it does not call for.
#include <cstdint>
#include <memory>
#include <string>

#include "contact/contact_laws.hpp"
#include "contact/contact_selection.hpp"
#include "contact/pair_forces.hpp"
#include "core/box.hpp"
#include "core/grains.hpp"
#include "core/step_clock.hpp"
#include "core/team.hpp"
#include "integrate/velocity_verlet.hpp"
#include "neighbor/neighbor_list.hpp"
#include "scene/scene.hpp"
#include "sim/base_motion.hpp"
#include "sim/energy_ledger.hpp"

namespace vibrochute {

// What a Simulation integrates. The scene's values and defaults come from physics_from_scene (the
// defaults live only in Scene): start from physics_from_scene(Scene{}) for the paper's physics.
struct Physics {
  Box box;
  ContactParams contact;
  std::string normal;        // a NormalLaws name (contact/contact_laws.hpp)
  std::string tangential;    // a TangentialLaws name; "none": frictionless, no history, no rotation
  double gravity_angle = 0;  // degrees
  double gravity = 1;        // g
  BaseMotion motion;
  double dt = ContactParams::unset;
  double skin = ContactParams::unset;
  bool frozen_base = true;  // base m_eff rule: m_eff = m_flowing
  bool floor = false;       // a flat frictionless wall at z = 0 (used by the base pour)
  bool ledger = false;      // keep the energy ledger (sim/energy_ledger.hpp); runs turn it on
  bool reorder = false;     // renumber the grains in cell order at every rebuild (run.reorder = "cells")
};

// The physics a scene asks for.
Physics physics_from_scene(const Scene& scene);

class Simulation {
 public:
  Simulation(Grains grains, const Physics& physics);

  // Initial forces at the current state, springs not advanced (LAMMPS's set-up evaluation).
  void setup();
  // setup() on the neighbour list as it stands, springs read, not advanced: a warm start
  // (io/warm_start.hpp) that restored the list and its contacts' springs starts here.
  void setup_keeping_list();
  void step();
  void run(std::int64_t steps) {
    for (std::int64_t k = 0; k < steps; ++k) step();
  }

  double time() const { return clock_.time_at(steps_); }
  std::int64_t steps() const { return steps_; }
  // Steps <-> time (core/step_clock.hpp): one dt unless switch_time_step was called.
  const StepClock& clock() const { return clock_; }
  // From the next step on, step by dt (the coarse-dt approach's switch to run.dt): positions,
  // velocities, forces and springs carry over; time and the base phase stay continuous.
  void switch_time_step(double dt);
  // Restores a clock (restarts), the time step with it.
  void set_clock(const StepClock& clock);
  // The grains as the last step left them: its deferred second half kick (below) is done first, so
  // a reference taken here is of a finished step until the next step() (take it again after one).
  Grains& grains() {
    finish_step();
    return grains_;
  }
  const Grains& grains() const {
    finish_step();
    return grains_;
  }
  const Physics& physics() const { return physics_; }
  const ContactStats& stats() const { return stats_; }
  // The springs home in the pair list first (the one-thread force loop keeps the open contacts'
  // between steps, contact_selection.hpp), so whoever reads or rebuilds the list sees them all.
  NeighborList& neighbors() {
    springs_home();
    return neighbors_;
  }
  const NeighborList& neighbors() const {
    springs_home();
    return neighbors_;
  }
  const ContactWorkspace& workspace() const { return workspace_; }  // the force loop's scratch (benchmarks read it)
  // After grains' masses or radii change (restarts): recomputes the cached integration factors.
  void refresh_integration_factors();
  // Sets the step count (restarts): the base phase follows from it.
  void set_steps(std::int64_t steps);
  // Runs each step on `threads` cores (1: this thread alone). The trajectory is the same bit for
  // bit whatever the count (core/team.hpp): it is how the run is computed, not part of the scene.
  void set_threads(int threads);
  int threads() const { return members(team_.get()); }
  // Which instantiation the scene resolved to, e.g. "hooke+history+vibrated+ledger".
  const std::string& kernel_name() const { return kernel_name_; }
  double gx() const { return gx_; }
  double gz() const { return gz_; }

  // Recomputes the forces of the current state without advancing springs or time (tests, export).
  void compute_forces(bool update_history);

  // The energy ledger (physics.ledger): its running sums, and the kinetic and elastic energy of the
  // current state. set_ledger restores the sums (restarts).
  bool ledger_enabled() const { return physics_.ledger; }
  const EnergyLedger& ledger() const { return ledger_; }
  void set_ledger(const EnergyLedger& l) { ledger_ = l; }
  MechanicalEnergy mechanical_energy() const;
  double work_of_gravity() const;  // since t = 0 (the ledger's)
  LedgerBalance ledger_balance() const { return balance(ledger_, mechanical_energy(), work_of_gravity()); }

 private:
  // The instantiation of the templated step a scene resolved to: its law pair (contact_laws.hpp),
  // base motion and ledger, chosen once at construction.
  struct Kernel {
    void (*step)(Simulation&);
    void (*forces)(Simulation&, bool update_history);
    void (*ledger_start)(Simulation&);  // null without the ledger
    void (*add_elastic_energy)(const Simulation&, MechanicalEnergy&);
    void (*finish_kick)(const Simulation&);  // the deferred weight and second half kick
  };
  template <class Normal, class Tangential, bool Moving, bool Ledger>
  static const Kernel& kernel();
  template <class Normal, class Tangential, bool Moving, bool Ledger>
  static void step_impl(Simulation& s);
  template <class Normal, class Tangential, bool Ledger>
  static void forces_impl(Simulation& s, bool update_history);
  template <class Tangential, bool Moving>
  static void ledger_powers(Simulation& s, double& base, double& damping, double& tangential);
  template <class Tangential, bool Moving>
  static void ledger_start(Simulation& s);
  template <class Normal, class Tangential>
  static void add_elastic_energy(const Simulation& s, MechanicalEnergy& e);
  template <bool Rotation>
  static void finish_kick(const Simulation& s);

  // A step without the ledger or the floor ends with its forces summed and leaves the weight and
  // the second half kick to the next step's first pass (kick_deferred_), which does them with its
  // own kick and drift: one pass over the grains fewer a step. Whoever looks at the state first
  // (grains(), the energy, new integration factors or time step, set-up, compute_forces) has them
  // done here instead: the same bits.
  // mutable: finishing the step changes when its last part is computed, not what the state is.
  void finish_step() const {
    if (kick_deferred_) kernel_->finish_kick(*this);
  }
  mutable Grains grains_;
  mutable bool kick_deferred_ = false;
  bool defers_kick_ = false;  // no ledger (it reads the full-step velocities at once), no floor
  Physics physics_;
  // mutable: springs_home() moves springs from the workspace back to the pair list, which changes
  // where they are kept, not what they are.
  void springs_home() const;
  // The neighbour list's rebuild test, answered by the near list's where it can (simulation.cpp);
  // near_holds: detail::near_list_holds at the current positions (the step's drift has it).
  bool neighbour_list_outdated(bool near_holds);
  mutable NeighborList neighbors_;
  ContactStats stats_;
  mutable ContactWorkspace workspace_;
  TeamHandle team_;  // no team: one thread
  EnergyLedger ledger_;
  IntegrationFactors factors_;
  std::int64_t steps_ = 0;
  StepClock clock_;
  double gx_ = 0, gz_ = 0;
  // The largest squared distance between the positions the near list was made at and the neighbour
  // list's reference, for the near list of that pair-list generation and build count.
  struct NearOffset {
    double sq = 0;
    std::uint64_t generation = 0;
    std::size_t builds = 0;
  } near_offset_;
  const Kernel* kernel_ = nullptr;
  std::string kernel_name_;
};

}  // namespace vibrochute
