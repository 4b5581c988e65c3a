#pragma once
// What a run records as it steps (app/run.cpp): the time series (/timeseries), the raw snapshots
// (run.snapshot_interval), the sampler's steady state and depth profiles (observe/flow_sampler.hpp)
// and the frames (io/frames.hpp). Each costs about one comparison on a step where nothing is due;
// each goes into a checkpoint and comes back from it bit for bit.
#include <cstdint>
#include <string>
#include <vector>

#include "core/hdf5_file.hpp"
#include "io/frames.hpp"
#include "observe/flow_sampler.hpp"
#include "observe/time_series.hpp"
#include "scene/scene.hpp"
#include "sim/simulation.hpp"

namespace vibrochute {

// The flowing grains' positions and velocities every run.snapshot_interval (/snapshots).
struct RawSnapshots {
  std::vector<double> t, position, velocity;
  void record(double time, const Grains& g);
  void save(H5File& f, const std::string& group) const;
  void load(const H5File& f, const std::string& group);
};

class RunObservers {
 public:
  // `run_file`: where the frames' segments go beside it (io/frames.hpp).
  RunObservers(const Scene& scene, const Simulation& sim, const std::string& run_file);

  // At the start and after every step: records what is due, and makes the coarse-dt approach's switch
  // to run.dt when the sampler's verdict asks for it (the switch keeps every grain's state and spring).
  void after_step(Simulation& sim);
  // The next step at which anything above is due, after the current one: a driver that steps the grains
  // elsewhere (app/lammps_run.cpp) gathers them there; after a switch, in the new clock's steps.
  std::int64_t next_due(const Simulation& sim) const;
  // At `step` nothing is due but the sampler's probe of v̄_x (observe/cycle_average.hpp): a driver
  // hands over that number alone (probe) instead of the whole state.
  bool only_probe_due(const Simulation& sim, std::int64_t step) const;
  void probe(double mean_vx) { sampler_.probe(mean_vx); }
  // The run's clock changed (a switch, or a restart from a checkpoint): every schedule follows it.
  void retime(const Simulation& sim);
  // The first frame, at a run's start (not on a resume).
  void start() { frames_.start(); }
  bool finished() const { return sampler_.finished(); }
  const FlowSampler& sampler() const { return sampler_; }
  const FrameRecorder& frames() const { return frames_; }

  // A checkpoint's /timeseries, /sampler, /snapshots and /frames.
  void save(H5File& checkpoint);
  void load(const H5File& checkpoint);
  // The run file's /timeseries, /steady, /samples, /snapshots and /frames (docs/hdf5-layout.md).
  void write(H5File& run, const Grains& g);
  // The frames' segment files, once the run file holds them.
  void remove_segments() const { frames_.remove_segments(); }

 private:
  const Scene& scene_;
  std::int64_t series_every_ = 0, snapshot_every_ = 0;  // steps, in the clock's current segment
  TimeSeries series_;
  RawSnapshots snapshots_;
  FlowSampler sampler_;
  FrameRecorder frames_;
};

}  // namespace vibrochute
