#pragma once
// v̄_x(t) averaged over whole base cycles: the series the steady-state detector reads.
//
// The run's time series samples v̄_x every run.timeseries_interval (0.1), which is commensurate with
// the base period at f = 5 f_g (two samples a cycle, always at the same two phases) and so aliases the
// vibration into the mean. Here v̄_x is probed at `probes_per_cycle` equal phases of every cycle and
// averaged over blocks of whole cycles, about `block_time` long: a block mean holds no vibration
// harmonic below probes_per_cycle. On a fixed base a block is block_time with 10 probes.
// The probe steps are absolute (nearest step to t = k B / P), so a resumed run probes the same steps.
// dt is the run's first time step; a coarse-dt approach hands the switched clock over (set_clock).
#include <cstdint>
#include <string>
#include <vector>

#include "core/hdf5_file.hpp"
#include "core/step_clock.hpp"

namespace vibrochute {

class CycleAverage {
 public:
  // frequency 0: a fixed base. block_time and dt in sqrt(d/g).
  CycleAverage(double frequency, double block_time, double dt, std::size_t probes_per_cycle = 8);

  std::int64_t next_step() const { return next_step_; }
  // Call at next_step() with v̄_x there; closes a block after its last probe.
  void probe(double mean_vx);

  // The run's time step changed (core/step_clock.hpp): the probes keep their times, not their steps.
  void set_clock(const StepClock& clock);

  double block_period() const { return block_period_; }  // B, sqrt(d/g)
  std::size_t probes_per_block() const { return probes_per_block_; }
  // Completed blocks: centre time and mean.
  const std::vector<double>& t() const { return t_; }
  const std::vector<double>& mean_vx() const { return mean_; }

  void save(H5File& f, const std::string& group) const;
  void load(const H5File& f, const std::string& group);

 private:
  std::int64_t step_of_probe(std::int64_t k) const;
  StepClock clock_;
  double block_period_;
  std::size_t probes_per_block_;
  std::int64_t probe_ = 0;  // index of the next probe
  std::int64_t next_step_ = 0;
  double sum_ = 0;
  std::vector<double> t_, mean_;
};

}  // namespace vibrochute
