#pragma once
// The run's time series: one row per interval of the whole-system quantities.
#include <cstdint>
#include <string>
#include <vector>

#include "contact/pair_forces.hpp"
#include "core/grains.hpp"
#include "core/hdf5_file.hpp"
#include "sim/energy_ledger.hpp"

namespace vibrochute {

struct TimeSeries {
  std::vector<double> t, mean_vx, kinetic_energy, rotational_energy, max_overlap, base_offset;
  std::vector<std::int64_t> contacts, neighbor_builds;
  // The energy ledger's balance (sim/energy_ledger.hpp), when the run keeps one.
  bool ledger = false;
  std::vector<double> elastic_energy, work_gravity, work_base, dissipated_normal, dissipated_friction, energy_change,
      ledger_residual, ledger_relative_residual;

  // `balance` is the ledger's at this time (required when `ledger`).
  void record(double time, const Grains& g, const ContactStats& stats, double base_z, std::int64_t builds,
              const LedgerBalance* balance = nullptr, double elastic = 0.0);
  std::size_t size() const { return t.size(); }
  // Every column as a dataset of `group` (the run file's /timeseries, a checkpoint's); read needs
  // `ledger` set as it was written.
  void write(H5File& f, const std::string& group) const;
  void read(const H5File& f, const std::string& group);
  // Every column by name and unit, for the run file and checkpoints (const or not).
  template <class Self, class F>
  static void for_each_column(Self& s, F&& f) {
    f("t", s.t, "sqrt(d/g)");
    f("mean_vx", s.mean_vx, "sqrt(g d)");
    f("kinetic_energy", s.kinetic_energy, "m_d g d");
    f("rotational_energy", s.rotational_energy, "m_d g d");
    f("max_overlap", s.max_overlap, "d");
    f("base_offset", s.base_offset, "d");
    f("contacts", s.contacts, "1");
    f("neighbor_builds", s.neighbor_builds, "1");
    if (!s.ledger) return;
    f("elastic_energy", s.elastic_energy, "m_d g d");
    f("work_gravity", s.work_gravity, "m_d g d");
    f("work_base", s.work_base, "m_d g d");
    f("dissipated_normal", s.dissipated_normal, "m_d g d");
    f("dissipated_friction", s.dissipated_friction, "m_d g d");
    f("energy_change", s.energy_change, "m_d g d");
    f("ledger_residual", s.ledger_residual, "m_d g d");
    f("ledger_relative_residual", s.ledger_relative_residual, "1");
  }
};

// Mean velocity along x of the flowing grains: v̄_x(t) of the paper's Sec. III.
double mean_vx(const Grains& g);

}  // namespace vibrochute
