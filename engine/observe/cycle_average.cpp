#include "observe/cycle_average.hpp"

#include <algorithm>
#include <cmath>

namespace vibrochute {

CycleAverage::CycleAverage(double frequency, double block_time, double dt, std::size_t probes_per_cycle) : clock_(dt) {
  if (frequency > 0) {
    const double cycles = std::max(1.0, std::round(block_time * frequency));
    block_period_ = cycles / frequency;
    probes_per_block_ = static_cast<std::size_t>(cycles) * std::max<std::size_t>(1, probes_per_cycle);
  } else {
    block_period_ = block_time;
    probes_per_block_ = 10;
  }
  // A probe closer than a step to the next would probe one step twice: fewer probes then.
  const auto max_probes = static_cast<std::size_t>(std::max(1.0, std::floor(block_period_ / dt)));
  probes_per_block_ = std::min(probes_per_block_, max_probes);
  next_step_ = step_of_probe(0);
}

std::int64_t CycleAverage::step_of_probe(std::int64_t k) const {
  // Probes at the middle of P equal sub-intervals of each block: t = (k + 1/2) B / P.
  const double t = (static_cast<double>(k) + 0.5) * block_period_ / static_cast<double>(probes_per_block_);
  return clock_.step_at(t);
}

void CycleAverage::set_clock(const StepClock& clock) {
  clock_ = clock;
  next_step_ = step_of_probe(probe_);
}

void CycleAverage::probe(double mean_vx) {
  sum_ += mean_vx;
  ++probe_;
  const auto p = static_cast<std::int64_t>(probes_per_block_);
  if (probe_ % p == 0) {
    const double block = static_cast<double>(probe_ / p);
    t_.push_back((block - 0.5) * block_period_);
    mean_.push_back(sum_ / static_cast<double>(p));
    sum_ = 0;
  }
  next_step_ = step_of_probe(probe_);
}

void CycleAverage::save(H5File& f, const std::string& g) const {
  f.group(g);
  f.attr(g, "probe", probe_);
  f.attr(g, "sum", sum_);
  f.write(g + "/t", t_, {t_.size()});
  f.write(g + "/mean_vx", mean_, {mean_.size()});
}

void CycleAverage::load(const H5File& f, const std::string& g) {
  probe_ = f.read_int_attr(g, "probe");
  sum_ = f.read_double_attr(g, "sum");
  t_ = f.read_doubles(g + "/t");
  mean_ = f.read_doubles(g + "/mean_vx");
  next_step_ = step_of_probe(probe_);
}

}  // namespace vibrochute
