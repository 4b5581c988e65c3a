#include "app/run_observers.hpp"

#include <algorithm>
#include <cmath>

namespace vibrochute {
namespace {
std::int64_t steps_for(double interval, double dt) { return std::max<std::int64_t>(1, std::llround(interval / dt)); }
}  // namespace

void RawSnapshots::record(double time, const Grains& g) {
  t.push_back(time);
  const auto by_id = slots_by_id(g);  // grain by grain in id order, whatever the slots (run.reorder)
  for (std::size_t q = 0; q < g.n_flowing; ++q) {
    const std::size_t k = slot_at(by_id, q);
    position.insert(position.end(), {g.x[k], g.y[k], g.z[k]});
    velocity.insert(velocity.end(), {g.vx[k], g.vy[k], g.vz[k]});
  }
}

void RawSnapshots::save(H5File& f, const std::string& g) const {
  f.write(g + "/t", t, {t.size()});
  f.write(g + "/position", position, {position.size()});
  f.write(g + "/velocity", velocity, {velocity.size()});
}

void RawSnapshots::load(const H5File& f, const std::string& g) {
  t = f.read_doubles(g + "/t");
  position = f.read_doubles(g + "/position");
  velocity = f.read_doubles(g + "/velocity");
}

RunObservers::RunObservers(const Scene& scene, const Simulation& sim, const std::string& run_file)
    : scene_(scene), sampler_(scene), frames_(scene, run_file) {
  series_.ledger = sim.ledger_enabled();
  retime(sim);
}

void RunObservers::retime(const Simulation& sim) {
  sampler_.set_clock(sim.clock());
  frames_.set_clock(sim.clock());
  const double dt = sim.physics().dt;
  series_every_ = steps_for(scene_.run.timeseries_interval, dt);
  snapshot_every_ = scene_.run.snapshot_interval > 0 ? steps_for(scene_.run.snapshot_interval, dt) : 0;
}

std::int64_t RunObservers::next_due(const Simulation& sim) const {
  const std::int64_t now = sim.steps();
  const std::int64_t in_segment = now - sim.clock().segment_start(now);
  auto next_multiple = [&](std::int64_t every) { return now + (every - in_segment % every); };
  std::int64_t due = std::min({next_multiple(series_every_), sampler_.next_due(), frames_.next_step()});
  if (snapshot_every_) due = std::min(due, next_multiple(snapshot_every_));
  return std::max(due, now + 1);
}

bool RunObservers::only_probe_due(const Simulation& sim, std::int64_t step) const {
  const std::int64_t in_segment = step - sim.clock().segment_start(step);
  if (in_segment % series_every_ == 0 || (snapshot_every_ && in_segment % snapshot_every_ == 0)) return false;
  return step < frames_.next_step() && sampler_.only_probe_due(step);
}

void RunObservers::after_step(Simulation& sim) {
  const std::int64_t in_segment = sim.steps() - sim.clock().segment_start(sim.steps());
  if (in_segment % series_every_ == 0) {
    const auto builds = static_cast<std::int64_t>(sim.neighbors().builds());
    const double base_z = sim.physics().motion.offset(sim.time());
    if (series_.ledger) {
      const MechanicalEnergy e = sim.mechanical_energy();
      const LedgerBalance b = balance(sim.ledger(), e, sim.work_of_gravity());
      series_.record(sim.time(), sim.grains(), sim.stats(), base_z, builds, &b,
                     e.normal_elastic + e.tangential_elastic);
    } else {
      series_.record(sim.time(), sim.grains(), sim.stats(), base_z, builds);
    }
  }
  if (snapshot_every_ && in_segment % snapshot_every_ == 0) snapshots_.record(sim.time(), sim.grains());
  sampler_.after_step(sim);
  frames_.after_step(sim);
  if (sampler_.switch_due()) {
    sim.switch_time_step(scene_.run.dt);
    retime(sim);
  }
}

void RunObservers::save(H5File& f) {
  series_.write(f, "/timeseries");
  sampler_.save(f, "/sampler");
  snapshots_.save(f, "/snapshots");
  frames_.save(f, "/frames");
}

void RunObservers::load(const H5File& f) {
  series_.read(f, "/timeseries");
  sampler_.load(f, "/sampler");
  snapshots_.load(f, "/snapshots");
  frames_.load(f, "/frames");
}

void RunObservers::write(H5File& f, const Grains& g) {
  series_.write(f, "/timeseries");
  sampler_.write(f);
  if (!snapshots_.t.empty()) {
    const std::size_t ns = snapshots_.t.size();
    f.write("/snapshots/t", snapshots_.t, {ns}, "sqrt(d/g)");
    f.write("/snapshots/position", snapshots_.position, {ns, g.n_flowing, 3}, "d");
    f.write("/snapshots/velocity", snapshots_.velocity, {ns, g.n_flowing, 3}, "sqrt(g d)");
  }
  frames_.write(f, g);
}

}  // namespace vibrochute
