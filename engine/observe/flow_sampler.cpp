#include "observe/flow_sampler.hpp"

#include <algorithm>
#include <cmath>
#include <iterator>
#include <sstream>
#include <stdexcept>
#include <type_traits>

#include "observe/samples_file.hpp"

namespace vibrochute {
namespace {
std::int64_t steps_of(double time, double dt) { return std::llround(time / dt); }
// The detector reads v̄_x averaged over blocks of whole cycles about this long (sqrt(d/g)): short
// next to v̄_x's correlation time (10-20) and the windows (50), long enough to hold 8 phases a cycle.
constexpr double kBlockTime = 1.0;
}  // namespace

FlowSampler::FlowSampler(const Scene& s)
    : mode_(s.steady.mode),
      on_unsteady_(s.steady.on_unsteady),
      criteria_(steady_criteria(s)),
      dt_(s.run.dt),
      duration_(s.run.duration),
      vibrated_(s.vibrated()),
      snapshots_(static_cast<std::size_t>(s.sampling.snapshots)),
      phases_(s.vibrated() ? static_cast<std::size_t>(s.sampling.phases) : 1),
      interval_steps_(s.sampling.interval_steps),
      approach_(s.approach.on()),
      approach_waits_accelerating_(s.approach.on() && s.approach.accelerating == "wait"),
      approach_dt_(s.start_dt()),
      settle_(s.approach.on() ? s.approach.settle : 0.0),
      clock_(s.start_dt()),
      cycles_(s.vibrated() ? s.vibration.frequency : 0.0, kBlockTime, s.start_dt()) {
  if (vibrated_) {
    frequency_ = s.vibration.frequency;
    amplitude_ = s.vibration.amplitude;
    // Up to one period waiting for phase 0, then snapshots / phases cycles.
    sampling_time_ = (static_cast<double>(snapshots_) / static_cast<double>(phases_) + 1.0) / frequency_;
  } else {
    sampling_time_ = static_cast<double>(snapshots_) * static_cast<double>(interval_steps_) * dt_;
  }
  bound_time_ = std::max(0.0, duration_ - sampling_time_ - settle_);
  // A drift is judged over the averaging window at least: the sampled mean must not creep.
  criteria_.drift_horizon = std::max(criteria_.drift_horizon, sampling_time_);
  // The wait runs at the first time step (approach.dt with a coarse-dt approach).
  check_every_ = std::max<std::int64_t>(1, steps_of(criteria_.check_interval, approach_dt_));
  bound_step_ = steps_of(bound_time_, approach_dt_);
  start_step_ = steps_of(criteria_.start_time, approach_dt_);
  samples_.bins = DepthBins(0.0, s.sampling.bin_width, s.sampling.z_top);
  samples_.area = s.box.area();
  samples_.phases = phases_;
  if (mode_ == "off") {
    verdict_ = "off";
  } else if (mode_ == "fixed") {
    next_event_ = start_step_;
  } else {
    // The first check at or after start_time (on the check grid), or the bound if it comes first.
    const std::int64_t first_check = (start_step_ + check_every_ - 1) / check_every_ * check_every_;
    next_event_ = std::min(first_check, bound_step_);
  }
}

void FlowSampler::event(const Simulation& sim) {
  const std::int64_t now = sim.steps();
  if (stage_ == Stage::sampling) {
    take(sim);
    return;
  }
  if (stage_ == Stage::settling) {  // settled at run.dt
    start_sampling(sim);
    return;
  }
  if (stage_ != Stage::transient) return;
  if (mode_ == "fixed") {
    verdict_ = "fixed";
    verdict_time_ = sim.time();
    verdict_reached(sim);
    return;
  }
  // detect
  if (now >= start_step_) {
    last_ = classify_flow(cycles_.t(), cycles_.mean_vx(), criteria_);
    have_verdict_ = true;
    check_t_.push_back(sim.time());
    check_state_.push_back(static_cast<std::int64_t>(last_.state));
    check_record_start_.push_back(last_.record_start);
    check_mean_.push_back(last_.mean);
    check_drift_.push_back(last_.drift);
    check_drift_bound_.push_back(last_.drift_bound);
    check_tolerance_.push_back(last_.tolerance);
    check_slope_.push_back(last_.slope);
    // transient and relaxing: not yet. "wait": a stopping or accelerating verdict is not taken either;
    // keep checking until the flow is steady or the bound is reached. At the coarse dt of an approach an
    // accelerating verdict is not taken (approach.accelerating = wait): checking on at the coarse dt is
    // cheap, and one was seen false on a quasi-linear stretch of a slow approach (29 deg, S = 247).
    const bool pending = last_.state == FlowState::transient || last_.state == FlowState::relaxing;
    const bool waiting = (last_.state != FlowState::steady && on_unsteady_ == "wait") ||
                         (last_.state == FlowState::accelerating && approach_waits_accelerating_);
    if (!pending && !waiting) {
      verdict_ = flow_state_name(last_.state);
      verdict_time_ = sim.time();
      if (last_.state != FlowState::steady && on_unsteady_ == "stop") {
        stage_ = Stage::done;
        next_event_ = std::numeric_limits<std::int64_t>::max();
      } else {
        verdict_reached(sim);
      }
      return;
    }
  }
  if (now >= bound_step_) {
    verdict_ = "bound";
    verdict_time_ = sim.time();
    verdict_reached(sim);
    return;
  }
  // Here start_step_ <= now < bound_step_ (events fall on the check grid from start_time, or the bound).
  next_event_ = std::min((now / check_every_ + 1) * check_every_, bound_step_);
}

std::int64_t FlowSampler::sample_step(std::size_t k) const {
  if (!vibrated_) return first_step_ + static_cast<std::int64_t>(k) * interval_steps_;
  // Absolute targets, so phases never drift: t_k = (c0 + k / phases) / f.
  const double t =
      (static_cast<double>(first_cycle_) + static_cast<double>(k) / static_cast<double>(phases_)) / frequency_;
  return clock_.step_at(t);
}

void FlowSampler::verdict_reached(const Simulation& sim) {
  if (!approach_) {
    start_sampling(sim);
    return;
  }
  stage_ = Stage::settling;  // switch_due() until the run hands the switched clock over
  next_event_ = std::numeric_limits<std::int64_t>::max();
}

void FlowSampler::set_clock(const StepClock& clock) {
  clock_ = clock;
  cycles_.set_clock(clock);
  // Settling ends approach.settle after the switch (the same step whether or not the run resumed).
  if (stage_ == Stage::settling && clock.switched()) next_event_ = clock.step_at(clock.switch_time + settle_);
}

void FlowSampler::start_sampling(const Simulation& sim) {
  stage_ = Stage::sampling;
  samples_.reserve(snapshots_);
  first_step_ = sim.steps();
  if (vibrated_) {
    first_cycle_ = static_cast<std::int64_t>(std::ceil(sim.time() * frequency_ - 1e-9));
    while (sample_step(0) < sim.steps()) ++first_cycle_;
  }
  next_event_ = sample_step(0);
  if (next_event_ == sim.steps()) take(sim);
}

void FlowSampler::take(const Simulation& sim) {
  const std::size_t k = samples_.size();
  const double t = sim.time();
  const double phase = vibrated_ ? std::fmod(t * frequency_, 1.0) : 0.0;
  samples_.record(sim.grains(), t, sim.steps(), static_cast<std::int64_t>(k % phases_), phase,
                  sim.physics().motion.offset(t));
  if (samples_.size() >= snapshots_) {
    stage_ = Stage::done;
    next_event_ = std::numeric_limits<std::int64_t>::max();
  } else {
    next_event_ = sample_step(samples_.size());
  }
}

std::vector<std::string> FlowSampler::report() const {
  std::vector<std::string> out;
  if (mode_ == "off") return out;
  if (clock_.switched()) {
    std::ostringstream a;
    a << "approach: dt = " << clock_.dt0 << " until the verdict, run.dt = " << clock_.dt1
      << " from t = " << clock_.switch_time << "; sampling from t = " << clock_.switch_time + settle_
      << " (approach.settle)";
    out.push_back(a.str());
  }
  std::ostringstream s;
  if (verdict_ == "transient") {
    s << "warning: steady state: the run ended (run.duration = " << duration_ << ") before sampling began";
  } else if (verdict_ == "bound") {
    s << "warning: steady state not reached by the bound t = " << bound_time_ << " (run.duration " << duration_
      << " minus the sampling time " << sampling_time_ << (approach_ ? " and approach.settle" : "")
      << "); sampled from t = " << verdict_time_ << " anyway, flagged in /steady";
    if (have_verdict_) s << "; last check: " << last_.reason;
  } else if (verdict_ == "fixed") {
    s << "steady state: sampling from the fixed time t = " << verdict_time_;
  } else {
    s << (verdict_ == "steady" ? "" : "warning: ") << "steady state: " << verdict_ << " at t = " << verdict_time_
      << " (" << last_.reason << ")";
    if (verdict_ != "steady") s << (on_unsteady_ == "stop" ? "; run stopped" : "; sampled anyway");
  }
  out.push_back(s.str());
  if (stage_ != Stage::transient && !(verdict_ != "steady" && on_unsteady_ == "stop" && samples_.size() == 0)) {
    std::ostringstream m;
    const bool complete = samples_.size() >= snapshots_;
    m << (complete ? "" : "warning: ") << "sampling: " << samples_.size() << " of " << snapshots_ << " snapshots";
    if (vibrated_)
      m << " at " << phases_ << " phases per cycle";
    else
      m << " every " << interval_steps_ << " steps";
    if (!complete) m << " (cut short by run.duration)";
    out.push_back(m.str());
  }
  return out;
}

void FlowSampler::write(H5File& f) const {
  f.group("/steady");
  f.attr("/steady", "mode", mode_);
  f.attr("/steady", "verdict", verdict_);
  f.attr("/steady", "verdict_time", verdict_time_);
  f.attr("/steady", "bound_time", bound_time_);
  f.attr("/steady", "sampling_time", sampling_time_);
  f.attr("/steady", "on_unsteady", on_unsteady_);
  f.attr("/steady", "criterion",
         std::string("on v_x averaged over whole base cycles: stopping: |mean v_x| < stop_speed over a window; "
                     "accelerating: slope > accel_threshold (3 se) on each of 3 windows, last/first slope >= "
                     "exp(-2 window/accel_decay_time); steady: on the shortest trailing record of >= 2 windows, "
                     "|slope x drift_horizon| + 1.645 se <= drift_tolerance |mean| (batches of >= 3 tau_int); "
                     "relaxing: none of these"));
  f.attr("/steady", "start_time", criteria_.start_time);
  f.attr("/steady", "check_interval", criteria_.check_interval);
  f.attr("/steady", "window", criteria_.window);
  f.attr("/steady", "stop_speed", criteria_.stop_speed);
  f.attr("/steady", "accel_threshold", criteria_.accel_threshold);
  f.attr("/steady", "accel_decay_time", criteria_.accel_decay_time);
  f.attr("/steady", "drift_tolerance", criteria_.drift_tolerance);
  f.attr("/steady", "drift_horizon", criteria_.drift_horizon);
  if (approach_) {  // the coarse-dt approach's switch
    f.attr("/steady", "approach_dt", clock_.dt0);
    f.attr("/steady", "approach_settle", settle_);
    f.attr("/steady", "switch_time", clock_.switched() ? clock_.switch_time : std::numeric_limits<double>::quiet_NaN());
    f.attr("/steady", "switch_step", clock_.switched() ? clock_.switch_step : std::int64_t{-1});
  }
  f.attr("/steady", "block_period", cycles_.block_period());
  f.attr("/steady", "probes_per_block", static_cast<std::int64_t>(cycles_.probes_per_block()));
  if (have_verdict_) {
    f.attr("/steady", "reason", last_.reason);
    f.attr("/steady", "last_state", std::string(flow_state_name(last_.state)));
    f.attr("/steady", "record_start", last_.record_start);
    f.attr("/steady", "mean_vx", last_.mean);
    f.attr("/steady", "mean_vx_se", last_.se);
    f.attr("/steady", "tau_int", last_.tau);
    f.attr("/steady", "drift", last_.drift);
    f.attr("/steady", "drift_se", last_.drift_se);
    f.attr("/steady", "drift_bound", last_.drift_bound);
    f.attr("/steady", "tolerance", last_.tolerance);
    f.attr("/steady", "slope", last_.slope);
    f.attr("/steady", "slope_se", last_.slope_se);
  }
  for_each_field(
      *this, [](const char*, const auto&) {},
      [&](const char* name, const auto& v, const char* unit) {
        f.write(std::string("/steady/") + name, v, {v.size()}, unit);
      });
  const std::size_t nb = cycles_.t().size();
  f.write("/steady/blocks/t", cycles_.t(), {nb}, "sqrt(d/g)");
  f.write("/steady/blocks/mean_vx", cycles_.mean_vx(), {nb}, "sqrt(g d)");
  if (mode_ == "off") return;
  write_samples(f, samples_);
  f.attr("/samples", "requested", static_cast<std::int64_t>(snapshots_));
  f.attr("/samples", "complete", static_cast<std::int64_t>(samples_.size() >= snapshots_ ? 1 : 0));
  f.attr("/samples", "interval_steps", vibrated_ ? std::int64_t{0} : interval_steps_);
  f.attr("/samples", "frequency", frequency_);
  f.attr("/samples", "amplitude", amplitude_);
  f.attr("/samples", "verdict", verdict_);
}

namespace {
// The last verdict's numbers, in the order of a checkpoint's <group>/last.
constexpr double SteadyVerdict::*kVerdictNumbers[] = {
    &SteadyVerdict::time,      &SteadyVerdict::record_start, &SteadyVerdict::mean,     &SteadyVerdict::se,
    &SteadyVerdict::tau,       &SteadyVerdict::drift,        &SteadyVerdict::drift_se, &SteadyVerdict::drift_bound,
    &SteadyVerdict::tolerance, &SteadyVerdict::slope,        &SteadyVerdict::slope_se};
}  // namespace

void FlowSampler::save(H5File& f, const std::string& g) const {
  f.group(g);
  for_each_field(
      *this,
      [&](const char* name, const auto& v) {
        using T = std::decay_t<decltype(v)>;
        if constexpr (std::is_enum_v<T> || std::is_same_v<T, bool>)
          f.attr(g, name, static_cast<std::int64_t>(v));
        else
          f.attr(g, name, v);
      },
      [&](const char* name, const auto& v, const char*) { f.write(g + "/" + name, v, {v.size()}); });
  std::vector<double> last;
  for (auto field : kVerdictNumbers) last.push_back(last_.*field);
  f.write(g + "/last", last, {last.size()});
  cycles_.save(f, g + "/cycles");
  write_samples(f, samples_, g + "/samples");
}

void FlowSampler::load(const H5File& f, const std::string& g) {
  for_each_field(
      *this,
      [&](const char* name, auto& v) {
        using T = std::decay_t<decltype(v)>;
        if constexpr (std::is_same_v<T, std::string>)
          v = f.read_string_attr(g, name);
        else if constexpr (std::is_same_v<T, double>)
          v = f.read_double_attr(g, name);
        else
          v = static_cast<T>(f.read_int_attr(g, name));  // enums and bools are stored as integers
      },
      [&](const char* name, auto& v, const char*) {
        using T = typename std::decay_t<decltype(v)>::value_type;
        if constexpr (std::is_same_v<T, double>)
          v = f.read_doubles(g + "/" + name);
        else
          v = f.read_ints(g + "/" + name);
      });
  const auto last = f.read_doubles(g + "/last");
  if (last.size() != std::size(kVerdictNumbers))
    throw std::runtime_error("checkpoint: " + g + "/last has the wrong size");
  for (std::size_t i = 0; i < last.size(); ++i) last_.*kVerdictNumbers[i] = last[i];
  cycles_.load(f, g + "/cycles");
  const auto bins = samples_.bins;
  samples_ = read_samples(f, g + "/samples");
  samples_.bins = bins;
  samples_.reserve(snapshots_);
}

}  // namespace vibrochute
