#pragma once
// The run's time series: one row per interval of the whole-system quantities.
#include <cstdint>
#include <vector>

#include "contact/pair_forces.hpp"
#include "core/grains.hpp"

namespace vibrochute {

struct TimeSeries {
  std::vector<double> t, mean_vx, kinetic_energy, rotational_energy, max_overlap, base_offset;
  std::vector<std::int64_t> contacts, neighbor_builds;

  void record(double time, const Grains& g, const ContactStats& stats, double base_z, std::int64_t builds);
  std::size_t size() const { return t.size(); }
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
  }
};

// Mean velocity along x of the flowing grains: v̄_x(t) of the paper's Sec. III.
double mean_vx(const Grains& g);

}  // namespace vibrochute
