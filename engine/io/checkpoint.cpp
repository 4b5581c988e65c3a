#include "io/checkpoint.hpp"

#include <stdexcept>
#include <unordered_map>

namespace vibrochute {
namespace {
using ColumnOf = Column Grains::*;
const std::pair<const char*, ColumnOf> kColumns[] = {
    {"x", &Grains::x},       {"y", &Grains::y},          {"z", &Grains::z},   {"vx", &Grains::vx},
    {"vy", &Grains::vy},     {"vz", &Grains::vz},        {"wx", &Grains::wx}, {"wy", &Grains::wy},
    {"wz", &Grains::wz},     {"fx", &Grains::fx},        {"fy", &Grains::fy}, {"fz", &Grains::fz},
    {"tx", &Grains::tx},     {"ty", &Grains::ty},        {"tz", &Grains::tz}, {"radius", &Grains::radius},
    {"mass", &Grains::mass}, {"z_rest", &Grains::z_rest}};
// The energy ledger's running sums (sim/energy_ledger.hpp), as attributes of <group>/ledger.
const std::pair<const char*, double EnergyLedger::*> kLedgerFields[] = {
    {"mass_x0", &EnergyLedger::mass_x0},
    {"mass_z0", &EnergyLedger::mass_z0},
    {"work_base", &EnergyLedger::work_base},
    {"work_normal_damping", &EnergyLedger::work_normal_damping},
    {"work_tangential", &EnergyLedger::work_tangential},
    {"power_base", &EnergyLedger::power_base},
    {"power_normal_damping", &EnergyLedger::power_normal_damping},
    {"power_tangential", &EnergyLedger::power_tangential},
    {"layer_weight", &EnergyLedger::layer_weight}};
const std::pair<const char*, double MechanicalEnergy::*> kEnergyFields[] = {
    {"translational", &MechanicalEnergy::translational},
    {"rotational", &MechanicalEnergy::rotational},
    {"normal_elastic", &MechanicalEnergy::normal_elastic},
    {"tangential_elastic", &MechanicalEnergy::tangential_elastic}};
}  // namespace

void write_simulation_state(H5File& f, const std::string& group, const Simulation& sim) {
  const Grains& g = sim.grains();
  for (const auto& [name, col] : kColumns) f.write(group + "/grains/" + name, g.*col, {g.size()});
  f.write(group + "/grains/id", g.id, {g.size()});
  f.attr(group, "n_flowing", static_cast<std::int64_t>(g.n_flowing));
  f.attr(group, "step", sim.steps());
  f.attr(group, "time", sim.time());
  if (sim.clock().switched()) {  // the coarse-dt approach's switch (core/step_clock.hpp)
    f.attr(group, "dt0", sim.clock().dt0);
    f.attr(group, "switch_step", sim.clock().switch_step);
    f.attr(group, "switch_time", sim.clock().switch_time);
    f.attr(group, "dt1", sim.clock().dt1);
  }
  f.attr(group, "neighbor_builds", static_cast<std::int64_t>(sim.neighbors().builds()));
  const auto open = sim.neighbors().open_contacts(g);
  std::vector<std::int64_t> ids;
  std::vector<double> springs;
  for (const auto& c : open) {
    ids.insert(ids.end(), {c.a, c.b});
    springs.insert(springs.end(), {c.hx, c.hy, c.hz});
  }
  const NeighborList& nl = sim.neighbors();
  f.write(group + "/neighbor/x0", nl.reference_x(), {g.size()}, "d");
  f.write(group + "/neighbor/y0", nl.reference_y(), {g.size()}, "d");
  f.write(group + "/neighbor/z0", nl.reference_z(), {g.size()}, "d");
  f.write(group + "/contacts/ids", ids, {open.size(), 2});
  f.write(group + "/contacts/spring", springs, {open.size(), 3}, "d");
  if (sim.ledger_enabled()) {
    const std::string lg = group + "/ledger";
    f.group(lg);
    for (const auto& [name, field] : kLedgerFields) f.attr(lg, name, sim.ledger().*field);
    for (const auto& [name, field] : kEnergyFields)
      f.attr(lg, std::string("initial_") + name, sim.ledger().initial.*field);
  }
}

void read_simulation_state(const H5File& f, const std::string& group, Simulation& sim, bool ledger) {
  Grains& g = sim.grains();
  const auto ids = f.read_ints(group + "/grains/id");
  if (ids.size() != g.size()) throw std::runtime_error(f.path() + ": checkpoint grains do not match the scene's");
  if (ids != g.id) {
    // A run that renumbers its slots (run.reorder) saved them in its order: the scene's grains are
    // put in it, flowing grains staying flowing, before the saved columns are read over them.
    std::unordered_map<std::int64_t, std::uint32_t> slot_of;
    for (std::size_t k = 0; k < g.size(); ++k) slot_of.emplace(g.id[k], static_cast<std::uint32_t>(k));
    std::vector<std::uint32_t> from(g.size());
    for (std::size_t q = 0; q < g.size(); ++q) {
      const auto it = slot_of.find(ids[q]);
      if (it == slot_of.end() || (q < g.n_flowing) != (it->second < g.n_flowing))
        throw std::runtime_error(f.path() + ": checkpoint grains do not match the scene's");
      from[q] = it->second;
      slot_of.erase(it);  // each id once
    }
    g.permute(from);
  }
  for (const auto& [name, col] : kColumns) {
    auto v = f.read_doubles(group + "/grains/" + name);
    if (v.size() != g.size())
      throw std::runtime_error(f.path() + ": checkpoint column " + name + " has the wrong size");
    (g.*col).assign(v.begin(), v.end());
  }
  sim.set_steps(f.read_int_attr(group, "step"));
  if (f.has_attr(group, "switch_step")) {
    StepClock clock(f.read_double_attr(group, "dt0"));
    clock = clock.switched_at(f.read_int_attr(group, "switch_step"), f.read_double_attr(group, "dt1"));
    if (clock.switch_time != f.read_double_attr(group, "switch_time"))
      throw std::runtime_error(f.path() + ": " + group + " has a switch time that does not follow from its steps");
    if (clock.dt0 != sim.clock().dt0)
      throw std::runtime_error(f.path() + ": " + group + " began at another time step than the scene's");
    sim.set_clock(clock);
  }
  const auto cid = f.read_ints(group + "/contacts/ids");
  const auto spring = f.read_doubles(group + "/contacts/spring");
  std::vector<NeighborList::OpenContact> open(cid.size() / 2);
  for (std::size_t k = 0; k < open.size(); ++k)
    open[k] = {cid[2 * k], cid[2 * k + 1], spring[3 * k], spring[3 * k + 1], spring[3 * k + 2]};
  // The list as the last build made it (checkpoints of any step); older checkpoints were taken
  // right after a build, so building from the positions themselves gives the same list.
  if (f.exists(group + "/neighbor/x0"))
    sim.neighbors().rebuild_from_reference(g, f.read_doubles(group + "/neighbor/x0"),
                                           f.read_doubles(group + "/neighbor/y0"),
                                           f.read_doubles(group + "/neighbor/z0"));
  else
    sim.neighbors().build(g);
  sim.neighbors().restore_contacts(g, open);
  sim.neighbors().set_builds(static_cast<std::size_t>(f.read_int_attr(group, "neighbor_builds")));
  if (sim.ledger_enabled() && ledger) {
    const std::string lg = group + "/ledger";
    if (!f.exists(lg)) throw std::runtime_error(f.path() + ": the checkpoint holds no energy ledger");
    EnergyLedger l;
    for (const auto& [name, field] : kLedgerFields) l.*field = f.read_double_attr(lg, name);
    for (const auto& [name, field] : kEnergyFields)
      l.initial.*field = f.read_double_attr(lg, std::string("initial_") + name);
    sim.set_ledger(l);
  }
  sim.refresh_integration_factors();
}

}  // namespace vibrochute
