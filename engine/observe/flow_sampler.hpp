#pragma once
// The run's sampling of the paper's observables (paper Sec. II; issue 4). Before sampling it waits:
//   steady.mode = detect: until the steady-state detector (observe/steady_state.hpp) gives a
//                 verdict on v̄_x averaged over whole base cycles (observe/cycle_average.hpp),
//                 checked every steady.check_interval from steady.start_time, or until the bound:
//                 the latest time that still fits every snapshot into run.duration;
//   steady.mode = fixed:  until steady.start_time;
//   steady.mode = off:    forever (no profiles; the run lasts run.duration, as before).
// Then it takes sampling.snapshots snapshots of the flowing grains' bin sums: on a fixed base every
// sampling.interval_steps steps; on a vibrated base at sampling.phases equal phases of every cycle
// (the step nearest to omega t = 2 pi (c + k / phases), starting at the next cycle's phase 0), so the
// interval follows f. The run ends with the last snapshot (or at run.duration, whichever is first).
// Everything happens in after_step, which costs one comparison on the steps in between.
// The coarse-dt approach (scene [approach]): the wait above runs at approach.dt; at the verdict the
// sampler asks for the switch to run.dt (switch_due), the run makes it and hands the new clock over
// (set_clock), and sampling starts approach.settle later, so every snapshot comes from run.dt's
// dynamics. The bound leaves room for the settling too.
#include <algorithm>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "core/hdf5_file.hpp"
#include "observe/cycle_average.hpp"
#include "observe/depth_profile.hpp"
#include "observe/steady_state.hpp"
#include "observe/time_series.hpp"
#include "scene/scene.hpp"
#include "sim/simulation.hpp"

namespace vibrochute {

class FlowSampler {
 public:
  explicit FlowSampler(const Scene& scene);

  void after_step(const Simulation& sim) {
    if (sim.steps() >= cycles_.next_step()) cycles_.probe(mean_vx(sim.grains()));
    if (sim.steps() >= next_event_) event(sim);
  }
  // The next step at which after_step does anything (a probe or an event).
  std::int64_t next_due() const { return std::min(cycles_.next_step(), next_event_); }
  // At `step` only a probe of v̄_x is due, which a driver may hand over alone (app/lammps_run.cpp).
  bool only_probe_due(std::int64_t step) const { return step == cycles_.next_step() && step < next_event_; }
  void probe(double mean_vx) { cycles_.probe(mean_vx); }
  // Sampling complete, or the run was told to stop at an unsteady verdict.
  bool finished() const { return stage_ == Stage::done; }
  bool sampling() const { return stage_ == Stage::sampling; }
  // The coarse-dt approach's verdict is in: the run should switch to run.dt now.
  bool switch_due() const { return stage_ == Stage::settling && !clock_.switched(); }
  // The run's clock (core/step_clock.hpp), after a switch or a restart: schedules by time from it.
  void set_clock(const StepClock& clock);

  // "steady" | "stopping" | "accelerating" (detector verdicts), "bound" (no verdict by the bound),
  // "fixed" (steady.mode = fixed), "off", or "transient" while still waiting.
  const std::string& verdict() const { return verdict_; }
  const ProfileSamples& samples() const { return samples_; }
  // Lines for the log: the verdict and any warning (bound hit, sampling cut short).
  std::vector<std::string> report() const;
  // /steady and /samples (docs/hdf5-layout.md).
  void write(H5File& f) const;
  // The sampler's progress, for checkpoints (the scene-derived settings come from the constructor).
  void save(H5File& f, const std::string& group) const;
  void load(const H5File& f, const std::string& group);

 private:
  // Values are stored in checkpoints: append only.
  enum class Stage { transient, sampling, done, settling };
  void event(const Simulation& sim);
  void start_sampling(const Simulation& sim);
  // The verdict is in: sample now, or (coarse-dt approach) switch and settle first.
  void verdict_reached(const Simulation& sim);
  void take(const Simulation& sim);
  std::int64_t sample_step(std::size_t k) const;
  // The progress a checkpoint holds (save, load) but for the last verdict's numbers (<group>/last), the
  // cycle averages and the samples, which save themselves: attr(name, field) for <group>'s attributes,
  // column(name, vector, unit) for its datasets (the detector's checks, which the run file's
  // /steady/checks holds too). The names are the checkpoints' and the run files': keep them.
  template <class Self, class Attr, class Column>
  static void for_each_field(Self& s, Attr&& attr, Column&& column) {
    attr("stage", s.stage_);
    attr("next_event", s.next_event_);
    attr("verdict", s.verdict_);
    attr("have_verdict", s.have_verdict_);
    attr("verdict_time", s.verdict_time_);
    attr("first_step", s.first_step_);
    attr("first_cycle", s.first_cycle_);
    attr("last_state", s.last_.state);
    attr("last_reason", s.last_.reason);
    column("checks/t", s.check_t_, "sqrt(d/g)");
    column("checks/state", s.check_state_, "0 transient, 1 steady, 2 stopping, 3 accelerating, 4 relaxing");
    column("checks/record_start", s.check_record_start_, "sqrt(d/g)");
    column("checks/mean_vx", s.check_mean_, "sqrt(g d)");
    column("checks/drift", s.check_drift_, "sqrt(g d)");
    column("checks/drift_bound", s.check_drift_bound_, "sqrt(g d)");
    column("checks/tolerance", s.check_tolerance_, "sqrt(g d)");
    column("checks/slope", s.check_slope_, "g");
  }

  // Scene
  std::string mode_, on_unsteady_;
  SteadyCriteria criteria_;
  double dt_, duration_, frequency_ = 0, amplitude_ = 0;
  bool vibrated_;
  std::size_t snapshots_, phases_;
  std::int64_t interval_steps_;
  bool approach_;
  bool approach_waits_accelerating_;  // approach.accelerating = wait
  double approach_dt_, settle_;
  StepClock clock_;  // approach.dt, then run.dt once switched; run.dt throughout without an approach
  double sampling_time_, bound_time_;
  std::int64_t check_every_, bound_step_, start_step_;
  CycleAverage cycles_;  // the detector's input, probed from the first step to the last

  Stage stage_ = Stage::transient;
  std::int64_t next_event_ = std::numeric_limits<std::int64_t>::max();
  std::string verdict_ = "transient";
  SteadyVerdict last_;
  bool have_verdict_ = false;
  double verdict_time_ = std::numeric_limits<double>::quiet_NaN();
  // Sampling schedule: fixed base, first_step_ + k interval; vibrated, cycle first_cycle_ onwards.
  std::int64_t first_step_ = 0, first_cycle_ = 0;
  ProfileSamples samples_;
  // The detector's checks, for the run file.
  std::vector<double> check_t_, check_record_start_, check_mean_, check_drift_, check_drift_bound_, check_tolerance_,
      check_slope_;
  std::vector<std::int64_t> check_state_;
};

}  // namespace vibrochute
