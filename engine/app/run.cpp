#include "app/run.hpp"

#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <optional>
#include <sstream>

#include "app/flow_sampler.hpp"
#include "app/make_simulation.hpp"
#include "app/progress.hpp"
#include "io/base_file.hpp"
#include "io/checkpoint.hpp"
#include "io/frames.hpp"
#include "io/hdf5_file.hpp"
#include "io/provenance.hpp"
#include "io/warm_start.hpp"
#include "io/xdmf.hpp"
#include "observe/guards.hpp"
#include "observe/time_series.hpp"
#include "scene/time_step.hpp"
#include "setup/bumpy_base.hpp"
#include "setup/initial_packing.hpp"
#include "sim/simulation.hpp"

namespace vibrochute {
namespace {

struct Snapshots {
  std::vector<double> t, position, velocity;
  void save(H5File& f, const std::string& g) const {
    f.write(g + "/t", t, {t.size()});
    f.write(g + "/position", position, {position.size()});
    f.write(g + "/velocity", velocity, {velocity.size()});
  }
  void load(const H5File& f, const std::string& g) {
    t = f.read_doubles(g + "/t");
    position = f.read_doubles(g + "/position");
    velocity = f.read_doubles(g + "/velocity");
  }
  void record(double time, const Grains& g) {
    t.push_back(time);
    for (std::size_t k = 0; k < g.n_flowing; ++k) {
      position.insert(position.end(), {g.x[k], g.y[k], g.z[k]});
      velocity.insert(velocity.end(), {g.vx[k], g.vy[k], g.vz[k]});
    }
  }
};

volatile std::sig_atomic_t g_stop = 0;
extern "C" void on_stop_signal(int) { g_stop = 1; }

double process_cpu_seconds() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}
bool stop_requested() { return g_stop != 0; }

// SIGTERM (Slurm's time limit, `scancel`), SIGINT and SIGUSR1 ask the run to checkpoint and stop.
struct ScopedStopSignals {
  struct sigaction old_term {
  }, old_int{}, old_usr1{};
  ScopedStopSignals() {
    g_stop = 0;
    struct sigaction sa {};
    sa.sa_handler = on_stop_signal;
    sigemptyset(&sa.sa_mask);
    sigaction(SIGTERM, &sa, &old_term);
    sigaction(SIGINT, &sa, &old_int);
    sigaction(SIGUSR1, &sa, &old_usr1);
  }
  ~ScopedStopSignals() {
    sigaction(SIGTERM, &old_term, nullptr);
    sigaction(SIGINT, &old_int, nullptr);
    sigaction(SIGUSR1, &old_usr1, nullptr);
  }
};

void save_series(H5File& f, const std::string& g, const TimeSeries& series) {
  TimeSeries::for_each_column(
      series, [&](const char* name, const auto& v, const char* unit) { f.write(g + "/" + name, v, {v.size()}, unit); });
}

void load_series(const H5File& f, const std::string& g, TimeSeries& series) {
  TimeSeries::for_each_column(series, [&](const char* name, auto& v, const char*) {
    using T = typename std::decay_t<decltype(v)>::value_type;
    if constexpr (std::is_same_v<T, double>)
      v = f.read_doubles(g + "/" + name);
    else
      v = f.read_ints(g + "/" + name);
  });
}

void write_checkpoint(const std::string& path, const std::string& scene_text, double wall_seconds, double cpu_seconds,
                      const Simulation& sim, const TimeSeries& series, const FlowSampler& sampler,
                      const Snapshots& snaps, FrameRecorder& frames) {
  const std::string partial = path + ".partial";
  {
    auto f = H5File::create(partial);
    f.attr("/", "format", std::string("vibrochute-checkpoint-1"));
    f.attr("/", "scene", scene_text);
    f.attr("/", "wall_seconds", wall_seconds);
    f.attr("/", "cpu_seconds", cpu_seconds);
    write_simulation_state(f, "/state", sim);
    save_series(f, "/timeseries", series);
    sampler.save(f, "/sampler");
    snaps.save(f, "/snapshots");
    frames.save(f, "/frames");
  }
  std::filesystem::rename(partial, path);  // a checkpoint is replaced only by a complete one
}

void read_checkpoint(const H5File& f, Simulation& sim, TimeSeries& series, FlowSampler& sampler, Snapshots& snaps,
                     FrameRecorder& frames) {
  read_simulation_state(f, "/state", sim);
  load_series(f, "/timeseries", series);
  sampler.load(f, "/sampler");
  snaps.load(f, "/snapshots");
  frames.load(f, "/frames");
}

void write_breach(const std::string& path, const Scene& scene, const RunOptions& options, const Grains& good,
                  std::int64_t good_step, const Simulation& sim, const GuardBreach& breach) {
  auto f = H5File::create(path);
  write_provenance(f, scene, Provenance{options.command_line, "breach"});
  f.attr("/", "breach", breach.message());
  auto columns = [&](const std::string& g, const Grains& s, std::int64_t step) {
    const std::size_t n = s.size();
    std::vector<double> pos(3 * n), vel(3 * n);
    for (std::size_t k = 0; k < n; ++k) {
      pos[3 * k] = s.x[k], pos[3 * k + 1] = s.y[k], pos[3 * k + 2] = s.z[k];
      vel[3 * k] = s.vx[k], vel[3 * k + 1] = s.vy[k], vel[3 * k + 2] = s.vz[k];
    }
    f.write(g + "/position", pos, {n, 3}, "d");
    f.write(g + "/velocity", vel, {n, 3}, "sqrt(g d)");
    f.write(g + "/radius", s.radius, {n}, "d");
    f.write(g + "/id", s.id, {n}, "1");
    f.attr(g, "step", step);
    f.attr(g, "n_flowing", static_cast<std::int64_t>(s.n_flowing));
  };
  columns("/before", good, good_step);
  columns("/at", sim.grains(), sim.steps());
}

std::int64_t steps_for(double interval, double dt) { return std::max<std::int64_t>(1, std::llround(interval / dt)); }

}  // namespace

RunSummary run_scene(const Scene& scene, const RunOptions& options) {
  const auto advice = advise_time_step(scene);
  if (scene.approach.on())
    std::fprintf(stderr, "approach: the transient at dt = %g (t_c/%.0f), run.dt = %g from the verdict + %g on\n",
                 scene.approach.dt, advice.collision_time / scene.approach.dt, scene.run.dt, scene.approach.settle);
  if (scene.run.dt > advice.accuracy_limit)
    std::fprintf(stderr, "warning: run.dt = %g is above t_c/50 = %g: collisions are resolved by fewer than 50 steps\n",
                 scene.run.dt, advice.accuracy_limit);
  const BumpyBase base = scene_base(scene, /*progress=*/true);
  // A warm start (io/warm_start.hpp) takes the flowing grains from a finished run instead.
  std::optional<WarmStart> warm;
  if (!scene.run.from.empty()) warm = load_warm_start(scene, base);
  // The energy ledger: columns of /timeseries. The coarse-dt approach: the transient at approach.dt,
  // run.dt from the sampler's verdict on.
  const SimulationOptions how{
      .ledger = options.ledger, .dt = scene.start_dt(), .threads = options.threads, .progress = true};
  Simulation sim = warm ? make_simulation(scene, std::move(warm->grains), how)  // start_warm needs the rest of it
                        : make_simulation(scene, base, how);

  // Counted in the current time step's segment (core/step_clock.hpp); one segment without an approach.
  std::int64_t total = 0, ts_every = 0, snap_every = 0;
  auto schedule = [&] {
    const double dt = sim.physics().dt;
    total = sim.clock().step_at(scene.run.duration);
    ts_every = steps_for(scene.run.timeseries_interval, dt);
    snap_every = scene.run.snapshot_interval > 0 ? steps_for(scene.run.snapshot_interval, dt) : 0;
  };
  schedule();
  TimeSeries series;
  series.ledger = sim.ledger_enabled();
  Snapshots snaps;
  FlowSampler sampler(scene);                // steady state, then the paper's snapshots of depth profiles
  FrameRecorder frames(scene, options.out);  // io/frames.hpp: off unless frames.interval > 0
  const auto& motion = sim.physics().motion;
  // The switch keeps every grain's state and spring; the sampler and the frames retime by it.
  auto retime = [&] {
    sampler.set_clock(sim.clock());
    frames.set_clock(sim.clock());
    schedule();
  };
  auto observe = [&] {
    const std::int64_t in_segment = sim.steps() - sim.clock().segment_start(sim.steps());
    if (in_segment % ts_every == 0) {
      const auto builds = static_cast<std::int64_t>(sim.neighbors().builds());
      if (series.ledger) {
        const MechanicalEnergy e = sim.mechanical_energy();
        const LedgerBalance b = balance(sim.ledger(), e, sim.work_of_gravity());
        series.record(sim.time(), sim.grains(), sim.stats(), motion.offset(sim.time()), builds, &b,
                      e.normal_elastic + e.tangential_elastic);
      } else {
        series.record(sim.time(), sim.grains(), sim.stats(), motion.offset(sim.time()), builds);
      }
    }
    if (snap_every && in_segment % snap_every == 0) snaps.record(sim.time(), sim.grains());
    sampler.after_step(sim);
    frames.after_step(sim);
    if (sampler.switch_due()) {
      sim.switch_time_step(scene.run.dt);
      retime();
    }
  };

  // Resume from this run's checkpoint if it holds the same scene; otherwise start at t = 0.
  const std::string checkpoint = options.out + ".checkpoint";
  const std::string scene_text = to_toml(scene);
  double wall_before = 0, cpu_before = 0;
  bool resumed = false;
  if (options.checkpoint_seconds > 0 && std::filesystem::exists(checkpoint)) {
    try {
      auto f = H5File::open(checkpoint);
      if (f.read_string_attr("/", "scene") == scene_text) {
        read_checkpoint(f, sim, series, sampler, snaps, frames);
        retime();
        wall_before = f.read_double_attr("/", "wall_seconds");
        cpu_before = f.has_attr("/", "cpu_seconds") ? f.read_double_attr("/", "cpu_seconds") : 0.0;
        resumed = true;
        std::fprintf(stderr, "resuming %s from its checkpoint at t = %g (step %lld)\n", options.out.c_str(), sim.time(),
                     static_cast<long long>(sim.steps()));
      } else {
        std::fprintf(stderr, "warning: %s belongs to another scene: starting over\n", checkpoint.c_str());
      }
    } catch (const std::exception& e) {
      std::fprintf(stderr, "warning: unreadable checkpoint %s (%s): starting over\n", checkpoint.c_str(), e.what());
    }
  }
  if (!resumed) {
    frames.start();
    if (warm)
      start_warm(sim, *warm);
    else
      sim.setup();
    observe();
  }

  Guards guards(guard_limits(scene));
  Grains last_good = sim.grains();
  std::int64_t last_good_step = sim.steps();
  ScopedStopSignals signals;
  ProgressLine line(options.label, scene.run.duration, scene.run.progress);
  const auto start = std::chrono::steady_clock::now();
  auto elapsed = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(); };
  // CPU time of the process (every thread), the cost measure that other jobs on the machine do not inflate.
  const double cpu_start = process_cpu_seconds();
  auto cpu_elapsed = [&] { return process_cpu_seconds() - cpu_start; };
  double last_checkpoint = 0;
  const std::int64_t first = sim.steps();
  auto stop_on = [&](const GuardBreach& breach) {
    const std::string path = options.out + ".breach.h5";
    write_breach(path, scene, options, last_good, last_good_step, sim, breach);
    throw GuardError(breach.message() + "; the states before and at the breach are in " + path);
  };
  // The starting state is checked too: an overlapping initial pair stops the run at its step 0.
  if (auto breach = guards.check(sim)) stop_on(*breach);
  while (sim.steps() < total && !sampler.finished()) {
    try {
      sim.step();
    } catch (const std::exception& e) {
      stop_on(step_failure(sim, e));
    }
    observe();
    if (sim.steps() % scene.guard.check_interval == 0) {
      if (auto breach = guards.check(sim)) stop_on(*breach);
      last_good = sim.grains();
      last_good_step = sim.steps();
    }
    // Checkpoints (io/checkpoint.hpp; any step resumes bit for bit): on schedule, or at once when a
    // stop signal (SIGTERM from Slurm, SIGINT, SIGUSR1) asks for one.
    const bool stop = stop_requested();
    if (options.checkpoint_seconds > 0 && (stop || elapsed() - last_checkpoint >= options.checkpoint_seconds)) {
      write_checkpoint(checkpoint, scene_text, wall_before + elapsed(), cpu_before + cpu_elapsed(), sim, series,
                       sampler, snaps, frames);
      last_checkpoint = elapsed();
      if (stop)
        throw RunInterrupted("stopped by a signal at t = " + std::to_string(sim.time()) + "; the checkpoint " +
                             checkpoint + " resumes it");
    }
    if (stop && options.checkpoint_seconds <= 0) throw RunInterrupted("stopped by a signal (no checkpoint)");
    if (sim.steps() % 2000 == 0) {
      const double el = elapsed();
      line.update(sim.time(), el > 0 ? static_cast<double>(sim.steps() - first) / el : 0);
    }
  }
  const std::int64_t done = sim.steps() - first;
  RunSummary sum;
  sum.wall_seconds = elapsed();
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
    f.attr("/", "identity",
           options.identity.empty() ? run_identity(scene, warm ? warm->identity : "") : options.identity);
    if (warm) write_warm_provenance(f, *warm);
    f.attr("/", "kernel", sum.kernel);
    f.attr("/", "wall_seconds", wall_before + sum.wall_seconds);
    f.attr("/", "cpu_seconds", cpu_before + cpu_elapsed());
    f.attr("/", "threads", static_cast<std::int64_t>(sim.threads()));
    f.attr("/", "steps_per_second", sum.steps_per_second);
    f.attr("/", "particle_steps_per_second", sum.particle_steps_per_second);
    f.attr("/", "collision_time", advice.collision_time);
    save_series(f, "/timeseries", series);
    sampler.write(f);
    write_base_group(f, base);
    const Grains& g = sim.grains();
    write_final_state(f, sim);  // what a warm start from this run continues from
    if (!snaps.t.empty()) {
      const std::size_t ns = snaps.t.size();
      f.write("/snapshots/t", snaps.t, {ns}, "sqrt(d/g)");
      f.write("/snapshots/position", snaps.position, {ns, g.n_flowing, 3}, "d");
      f.write("/snapshots/velocity", snaps.velocity, {ns, g.n_flowing, 3}, "sqrt(g d)");
    }
    frames.write(f, g);
  } catch (...) {
    std::filesystem::remove(partial);
    throw;
  }
  // The XDMF sidecar (ParaView) names OUT; written before OUT appears, so a present OUT has it.
  if (frames.count() > 0)
    write_xdmf(FrameReader(partial), std::filesystem::path(options.out).filename().string(), xdmf_path(options.out));
  else if (frames.on())
    std::fprintf(stderr, "warning: frames.interval is set but no frame fell before the end of the run\n");
  std::filesystem::rename(partial, options.out);
  std::filesystem::remove(checkpoint);  // the run file now holds everything
  frames.remove_segments();
  return sum;
}

void build_base_file(const Scene& scene, const std::string& out, const std::string& command_line) {
  ProgressLine line("base pour", scene.base.max_pour_time, scene.run.progress);
  auto base = build_bumpy_base(scene, [&](double t, double) { line.update(t, 0); });
  line.finish("done");
  write_base_file(out, base, scene, Provenance{command_line, "base"});
}

}  // namespace vibrochute
