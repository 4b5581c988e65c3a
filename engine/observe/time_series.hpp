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
};

// Mean velocity along x of the flowing grains: v̄_x(t) of the paper's Sec. III.
double mean_vx(const Grains& g);

}  // namespace vibrochute
