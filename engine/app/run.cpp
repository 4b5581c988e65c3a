#include "app/run.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <sstream>

#include "app/flow_sampler.hpp"
#include "app/progress.hpp"
#include "build/bumpy_base.hpp"
#include "build/initial_packing.hpp"
#include "io/base_file.hpp"
#include "io/hdf5_file.hpp"
#include "io/provenance.hpp"
#include "observe/time_series.hpp"
#include "scene/time_step.hpp"
#include "sim/simulation.hpp"

namespace vibrochute {
namespace {

BumpyBase obtain_base(const Scene& scene) {
  if (!scene.base.file.empty()) return read_base_file(scene.base.file);
  ProgressLine line("base pour", scene.base.max_pour_time, scene.run.progress);
  auto base = build_bumpy_base(scene, [&](double t, double) { line.update(t, 0); });
  line.finish("done: " + std::to_string(base.size()) + " base grains");
  return base;
}

void write_xyz(H5File& f, const std::string& name, const Grains& g, const std::vector<double>& a,
               const std::vector<double>& b, const std::vector<double>& c, const std::string& unit) {
  const std::size_t n = g.n_flowing;
  std::vector<double> out(3 * n);
  for (std::size_t k = 0; k < n; ++k) {
    out[3 * k] = a[k];
    out[3 * k + 1] = b[k];
    out[3 * k + 2] = c[k];
  }
  f.write(name, out, {n, 3}, unit);
}

struct Snapshots {
  std::vector<double> t, position, velocity;
  void record(double time, const Grains& g) {
    t.push_back(time);
    for (std::size_t k = 0; k < g.n_flowing; ++k) {
      position.insert(position.end(), {g.x[k], g.y[k], g.z[k]});
      velocity.insert(velocity.end(), {g.vx[k], g.vy[k], g.vz[k]});
    }
  }
};

std::int64_t steps_for(double interval, double dt) {
  return std::max<std::int64_t>(1, std::llround(interval / dt));
}

}  // namespace

RunSummary run_scene(const Scene& scene, const RunOptions& options) {
  const auto advice = advise_time_step(scene);
  if (scene.run.dt > advice.accuracy_limit)
    std::fprintf(stderr, "warning: run.dt = %g is above t_c/50 = %g: collisions are resolved by fewer than 50 steps\n",
                 scene.run.dt, advice.accuracy_limit);
  const BumpyBase base = obtain_base(scene);
  Grains grains;
  {
    ProgressLine line("dense settle", scene.grains.dense_settle_time, scene.run.progress);
    grains = make_initial_grains(scene, base, [&](double t) { line.update(t, 0); });
  }
  Simulation sim(std::move(grains), physics_from_scene(scene));
  sim.setup();

  const std::int64_t total = std::llround(scene.run.duration / scene.run.dt);
  const std::int64_t ts_every = steps_for(scene.run.timeseries_interval, scene.run.dt);
  const std::int64_t snap_every = scene.run.snapshot_interval > 0 ? steps_for(scene.run.snapshot_interval, scene.run.dt) : 0;
  TimeSeries series;
  Snapshots snaps;
  FlowSampler sampler(scene);  // steady state, then the paper's snapshots of depth profiles
  const auto& motion = sim.physics().motion;
  auto observe = [&] {
    if (sim.steps() % ts_every == 0)
      series.record(sim.time(), sim.grains(), sim.stats(), motion.offset(sim.time()),
                    static_cast<std::int64_t>(sim.neighbors().builds()));
    if (snap_every && sim.steps() % snap_every == 0) snaps.record(sim.time(), sim.grains());
    sampler.after_step(sim, series);
  };
  observe();

  ProgressLine line(options.label, scene.run.duration, scene.run.progress);
  const auto start = std::chrono::steady_clock::now();
  std::int64_t done = 0;
  while (done < total && !sampler.finished()) {
    const std::int64_t chunk = std::min<std::int64_t>(total - done, std::min<std::int64_t>(ts_every, 2000));
    std::int64_t k = 0;
    for (; k < chunk && !sampler.finished(); ++k) {
      sim.step();
      observe();
    }
    done += k;
    const double el = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    line.update(sim.time(), el > 0 ? done / el : 0);
  }
  RunSummary sum;
  sum.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  sum.steps = done;
  sum.steps_per_second = sum.wall_seconds > 0 ? static_cast<double>(done) / sum.wall_seconds : 0;
  sum.steady = sampler.verdict();
  sum.snapshots = sampler.samples().size();
  sum.n_flowing = sim.grains().n_flowing;
  sum.n_base = sim.grains().n_base();
  sum.particle_steps_per_second = sum.steps_per_second * static_cast<double>(sim.grains().size());
  sum.kernel = sim.kernel_name();
  {
    std::ostringstream s;
    s << "done: " << done << " steps in " << format_duration(sum.wall_seconds) << ", "
      << static_cast<long>(sum.steps_per_second) << " steps/s";
    line.finish(s.str());
  }
  for (const auto& message : sampler.report()) std::fprintf(stderr, "%s\n", message.c_str());

  const std::string partial = options.out + ".partial";
  try {
    auto f = H5File::create(partial);
    write_provenance(f, scene, Provenance{options.command_line, "run"});
    f.attr("/", "kernel", sum.kernel);
    f.attr("/", "wall_seconds", sum.wall_seconds);
    f.attr("/", "steps_per_second", sum.steps_per_second);
    f.attr("/", "particle_steps_per_second", sum.particle_steps_per_second);
    f.attr("/", "collision_time", advice.collision_time);
    f.write("/timeseries/t", series.t, {series.size()}, "sqrt(d/g)");
    f.write("/timeseries/mean_vx", series.mean_vx, {series.size()}, "sqrt(g d)");
    f.write("/timeseries/kinetic_energy", series.kinetic_energy, {series.size()}, "m_d g d");
    f.write("/timeseries/rotational_energy", series.rotational_energy, {series.size()}, "m_d g d");
    f.write("/timeseries/max_overlap", series.max_overlap, {series.size()}, "d");
    f.write("/timeseries/base_offset", series.base_offset, {series.size()}, "d");
    f.write("/timeseries/contacts", series.contacts, {series.size()}, "1");
    f.write("/timeseries/neighbor_builds", series.neighbor_builds, {series.size()}, "1");
    sampler.write(f);
    write_base_group(f, base);
    const Grains& g = sim.grains();
    write_xyz(f, "/final/position", g, g.x, g.y, g.z, "d");
    write_xyz(f, "/final/velocity", g, g.vx, g.vy, g.vz, "sqrt(g d)");
    write_xyz(f, "/final/angular_velocity", g, g.wx, g.wy, g.wz, "sqrt(g/d)");
    f.write("/final/radius", std::vector<double>(g.radius.begin(), g.radius.begin() + g.n_flowing), {g.n_flowing}, "d");
    f.write("/final/id", std::vector<std::int64_t>(g.id.begin(), g.id.begin() + g.n_flowing), {g.n_flowing}, "1");
    f.attr("/final", "time", sim.time());
    f.attr("/final", "step", sim.steps());
    f.attr("/final", "base_offset", motion.offset(sim.time()));
    if (!snaps.t.empty()) {
      const std::size_t ns = snaps.t.size();
      f.write("/snapshots/t", snaps.t, {ns}, "sqrt(d/g)");
      f.write("/snapshots/position", snaps.position, {ns, g.n_flowing, 3}, "d");
      f.write("/snapshots/velocity", snaps.velocity, {ns, g.n_flowing, 3}, "sqrt(g d)");
    }
  } catch (...) {
    std::filesystem::remove(partial);
    throw;
  }
  std::filesystem::rename(partial, options.out);
  return sum;
}

void build_base_file(const Scene& scene, const std::string& out, const std::string& command_line) {
  ProgressLine line("base pour", scene.base.max_pour_time, scene.run.progress);
  auto base = build_bumpy_base(scene, [&](double t, double) { line.update(t, 0); });
  line.finish("done");
  write_base_file(out, base, scene, Provenance{command_line, "base"});
}

}  // namespace vibrochute
