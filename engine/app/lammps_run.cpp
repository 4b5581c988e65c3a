#include "app/lammps_run.hpp"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>
#include <thread>

#include "app/executable_on_path.hpp"
#include "app/lammps_process.hpp"
#include "app/make_simulation.hpp"
#include "app/progress.hpp"
#include "app/run_checkpoint.hpp"
#include "app/run_file.hpp"
#include "app/run_loop.hpp"
#include "app/run_observers.hpp"
#include "app/stop_signals.hpp"
#include "contact/contact_laws.hpp"
#include "io/lammps_export.hpp"
#include "io/warm_start.hpp"
#include "observe/guards.hpp"
#include "scene/time_step.hpp"
#include "setup/base_holes.hpp"

namespace vibrochute {
namespace {

const char* kWhere = "run.engine = lammps";

std::string find_program(const char* env, const std::string& name, const std::string& key, const std::string& what) {
  if (const char* e = std::getenv(env); e && *e) {
    if (access(e, X_OK) != 0)
      throw SceneError(kWhere, key, std::string("$") + env + " = " + e + " is not an executable file");
    return e;
  }
  const std::string p = executable_on_path(name);
  if (p.empty())
    throw SceneError(kWhere, key,
                     "no `" + name + "` on PATH (" + what + "; Debian: apt-get install " +
                         (name == "lmp" ? "lammps" : "openmpi-bin") + ", or set $" + env + ")");
  return p;
}

// The flowing grains of a `write_dump flowing custom ... id x y z vx vy vz omegax omegay omegaz
// modify sort id` file into the mirror, by id (LAMMPS ID = engine id + 1). Returns the dump's step.
std::int64_t read_flowing_dump(const std::string& path, Grains& g, const std::vector<std::size_t>& slot_of_id) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(path + ": cannot read LAMMPS's dump");
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const char* p = text.c_str();
  auto skip_line = [&] {
    while (*p && *p != '\n') ++p;
    if (*p) ++p;
  };
  auto fail = [&](const std::string& why) { throw std::runtime_error(path + ": " + why); };
  skip_line();  // ITEM: TIMESTEP
  char* end = nullptr;
  const std::int64_t step = std::strtoll(p, &end, 10);
  p = end;
  skip_line();
  skip_line();  // ITEM: NUMBER OF ATOMS
  const long n = std::strtol(p, &end, 10);
  p = end;
  skip_line();
  if (n != static_cast<long>(g.n_flowing))
    fail("holds " + std::to_string(n) + " flowing grains, the scene " + std::to_string(g.n_flowing));
  for (int i = 0; i < 4; ++i) skip_line();  // the box bounds
  if (std::strncmp(p, "ITEM: ATOMS id x y z vx vy vz omegax omegay omegaz", 50) != 0) fail("unexpected columns");
  skip_line();
  double v[9];
  for (long r = 0; r < n; ++r) {
    const long id = std::strtol(p, &end, 10);
    if (end == p) fail("row " + std::to_string(r) + " is short");
    p = end;
    for (double& x : v) {
      x = std::strtod(p, &end);
      if (end == p) fail("row " + std::to_string(r) + " is short");
      p = end;
    }
    if (id < 1 || static_cast<std::size_t>(id) > slot_of_id.size() || slot_of_id[id - 1] >= g.n_flowing)
      fail("LAMMPS ID " + std::to_string(id) + " is no flowing grain of the scene");
    const std::size_t k = slot_of_id[id - 1];
    g.x[k] = v[0], g.y[k] = v[1], g.z[k] = v[2];
    g.vx[k] = v[3], g.vy[k] = v[4], g.vz[k] = v[5];
    g.wx[k] = v[6], g.wy[k] = v[7], g.wz[k] = v[8];
  }
  return step;
}

}  // namespace

std::string find_lmp_program() { return find_program("VIBROCHUTE_LMP", "lmp", "run.engine", "LAMMPS runs the grains"); }
std::string find_mpirun_program() {
  return find_program("VIBROCHUTE_MPIRUN", "mpirun", "run.ranks", "more than one rank needs MPI");
}

RunSummary run_scene_on_lammps(const Scene& scene, const RunOptions& options) {
  // ---- What LAMMPS needs, refused before anything is built.
  const std::string lmp = find_lmp_program();
  const int ranks = static_cast<int>(scene.run.ranks);
  const std::string mpirun = ranks > 1 ? find_mpirun_program() : "";
  // One rank runs lmp alone, line-buffered by coreutils' stdbuf (app/lammps_process.cpp says why).
  const std::string stdbuf = ranks > 1 ? "" : executable_on_path("stdbuf");
  if (ranks == 1 && stdbuf.empty())
    throw SceneError(kWhere, "run.ranks",
                     "one rank runs lmp under `stdbuf -oL` and there is no stdbuf on PATH "
                     "(Debian: coreutils); set run.ranks >= 2 to run it under mpirun");
  const unsigned cores = std::thread::hardware_concurrency();
  if (cores > 0 && static_cast<unsigned>(ranks) > cores && !options.oversubscribe)
    throw SceneError(kWhere, "run.ranks",
                     std::to_string(ranks) + " ranks on a machine of " + std::to_string(cores) +
                         " cores: each would wait for the others; pass --oversubscribe to run so anyway");
  if (options.threads != 1)
    throw SceneError(kWhere, "--threads", "LAMMPS's parallelism is its ranks (run.ranks), not --threads");

  // ---- Set-up, as the engine's own run: the base, the flowing grains, a mirror to observe.
  RunSetUp setup = set_up_run(scene);
  const TimeStepAdvice& advice = setup.advice;
  const BumpyBase& base = setup.base;
  std::optional<WarmStart>& warm = setup.warm;
  // The coarse-dt approach starts at approach.dt; the observers make the switch in the mirror, the driver tells LAMMPS.
  const SimulationOptions how{.ledger = false, .dt = scene.start_dt(), .threads = 1, .progress = true};
  Simulation mirror = warm ? make_simulation(scene, std::move(warm->grains), how) : make_simulation(scene, base, how);
  RunObservers observers(scene, mirror, options.out);
  std::vector<std::size_t> slot_of_id;
  {
    const Grains& g = mirror.grains();
    std::int64_t max_id = 0;
    for (std::size_t k = 0; k < g.size(); ++k) max_id = std::max<std::int64_t>(max_id, g.id[k]);
    slot_of_id.assign(static_cast<std::size_t>(max_id) + 1, g.size());
    for (std::size_t k = 0; k < g.size(); ++k) slot_of_id[static_cast<std::size_t>(g.id[k])] = k;
  }

  // ---- Resume from this run's checkpoint and its LAMMPS restart, or start at t = 0.
  const std::string dir = options.out + ".lammps";
  std::filesystem::create_directories(dir);
  const std::string checkpoint = options.out + ".checkpoint";
  const std::string scene_text = to_toml(scene);
  auto restart_name = [](std::int64_t step) { return "restart." + std::to_string(step); };
  std::optional<RunCosts> before;
  if (options.checkpoint_seconds > 0) before = resume_run(checkpoint, scene_text, mirror, observers);
  const bool resumed = before.has_value();
  if (resumed) {
    if (!std::filesystem::exists(std::filesystem::path(dir) / restart_name(mirror.steps())))
      throw std::runtime_error(checkpoint + " is at step " + std::to_string(mirror.steps()) + " but " + dir + "/" +
                               restart_name(mirror.steps()) +
                               " (LAMMPS's state there) is missing: remove the checkpoint to start again");
    mirror.setup();
    std::fprintf(stderr, "resuming %s from its checkpoint at t = %g (step %lld)\n", options.out.c_str(), mirror.time(),
                 static_cast<long long>(mirror.steps()));
  } else {
    before = RunCosts{};
    observers.start();
    if (warm) {
      start_warm(mirror, *warm);
      std::fprintf(stderr, "warm start on LAMMPS: the predecessor's contact springs start at zero there\n");
    } else {
      mirror.setup();
    }
    observers.after_step(mirror);
  }
  LammpsExportOptions export_options;
  export_options.driven = true;
  export_options.liggghts = false;
  export_options.source = options.out;
  const LammpsFiles files = write_lammps_export(mirror.grains(), mirror.physics(), 0, dir, export_options);

  // ---- LAMMPS, started from the data file or the restart.
  LammpsProcess lammps(lammps_command(lmp, mpirun, stdbuf, ranks, options.oversubscribe, "log.lammps"), dir);
  if (resumed)
    lammps.execute("variable restart string " + restart_name(mirror.steps()) + "\ninclude " +
                   std::filesystem::path(files.restart_input).filename().string());
  else
    lammps.execute("include " + std::filesystem::path(files.input).filename().string());
  // v̄_x of the flowing grains, current at the end of every run (thermo evaluates it there): what a
  // probe-only step hands over instead of the whole state.
  // The log keeps the set-up (kept as OUT.lammps.log); the runs' own lines, thousands a time unit, go to the
  // screen only, whose last lines an error carries.
  lammps.execute("compute vx_mean flowing reduce ave vx\nthermo_style custom step c_vx_mean\nthermo 0\nlog none");
  // The coarse-dt approach's switch (a resumed run's too): LAMMPS's time step becomes run.dt, and the base motion,
  // stated in LAMMPS's steps, becomes z_b = A sin(omega (t_s + (step - s) dt)) from the switch (s, t_s) on: the
  // engine's clock (core/step_clock.hpp). The next run sets up afresh (pre yes), so the integrator takes the new dt.
  bool told_switch = false;
  bool first_run = true;
  auto tell_switch = [&] {
    const StepClock& c = mirror.clock();
    if (!c.switched() || told_switch) return;
    const BaseMotion& m = mirror.physics().motion;
    std::ostringstream cmd;
    cmd.precision(17);
    cmd << "timestep " << c.dt1 << "\n";
    if (m.moving()) {
      std::ostringstream t;
      t.precision(17);
      t << "(" << c.switch_time << "+(step-" << c.switch_step << ")*dt)";
      cmd << "variable base_z equal \"" << m.amplitude << "*sin(" << m.omega << "*" << t.str() << ")\"\n"
          << "variable base_vz equal \"" << m.amplitude << "*" << m.omega << "*cos(" << m.omega << "*" << t.str()
          << ")\"";
    }
    lammps.execute(cmd.str());
    std::fprintf(stderr, "approach: LAMMPS steps at dt = %g from t = %g (step %lld)\n", c.dt1, c.switch_time,
                 static_cast<long long>(c.switch_step));
    told_switch = true;
    first_run = true;
  };
  tell_switch();
  std::fprintf(stderr, "%s on %d rank%s: %zu flowing + %zu base grains (%s)\n", lammps.version().c_str(), ranks,
               ranks > 1 ? "s" : "", mirror.grains().n_flowing, mirror.grains().n_base(), dir.c_str());
  const std::string dump = "gather.dump";
  // LAMMPS's run from the mirror's step to `step`: the first (and the first after a switch) sets up in full,
  // the others go on from the state the last one left (pre no).
  auto run_to = [&](std::int64_t step) {
    const std::string c = "run " + std::to_string(step - mirror.steps()) + (first_run ? " post no" : " pre no post no");
    first_run = false;
    return c;
  };
  auto advance_to = [&](std::int64_t step) {
    lammps.execute(run_to(step) + "\nwrite_dump flowing custom " + dump +
                   " id x y z vx vy vz omegax omegay omegaz modify sort id format float %.17g");
    const std::int64_t at =
        read_flowing_dump((std::filesystem::path(dir) / dump).string(), mirror.grains(), slot_of_id);
    if (at != step)
      throw std::runtime_error("LAMMPS's dump is at step " + std::to_string(at) + ", the driver asked for " +
                               std::to_string(step));
    mirror.set_steps(step);
    mirror.setup();  // the base at z_b(t), the contacts of the gathered state
  };
  // A step where only the sampler's probe is due (observe/cycle_average.hpp: 8 a cycle): v̄_x alone,
  // LAMMPS's sum over its ranks (the same number to round-off); the mirror keeps its last state.
  auto probe_at = [&](std::int64_t step) {
    const std::string answer = lammps.query(run_to(step) + "\nprint \"@vx $(c_vx_mean:%.17g)\"", "@vx ");
    char* end = nullptr;
    const double v = std::strtod(answer.c_str(), &end);
    if (answer.empty() || end == answer.c_str())
      throw std::runtime_error("LAMMPS gave no mean v_x at step " + std::to_string(step) + " (\"" + answer + "\")");
    mirror.set_steps(step);
    observers.probe(v);
  };

  // ---- The loop: run to the next step anything is due, gather, observe, guard, checkpoint.
  RunLoop loop(scene, options, mirror, *before, ranks);  // LAMMPS's ranks are busy throughout
  loop.guard(mirror);
  std::string previous_restart;
  auto write_checkpoint = [&] {
    const std::string name = restart_name(mirror.steps());
    lammps.execute("write_restart " + name);
    write_run_checkpoint(checkpoint, scene_text, loop.costs(), mirror, observers);
    if (!previous_restart.empty() && previous_restart != name)
      std::filesystem::remove(std::filesystem::path(dir) / previous_restart);
    previous_restart = name;
  };
  // Guards check every gathered state (every time-series row at least), not every guard.check_interval steps:
  // a gather costs a dump of every grain. LAMMPS stops on its own errors (lost atoms) in between.
  // run.duration in steps of the current clock (a switch changes it).
  auto end_step = [&] { return mirror.clock().step_at(scene.run.duration); };
  while (mirror.steps() < end_step() && !observers.finished()) {
    const std::int64_t end = end_step();
    const std::int64_t next = std::min(observers.next_due(mirror), end);
    if (next < end && observers.only_probe_due(mirror, next)) {
      probe_at(next);
      continue;
    }
    advance_to(next);
    observers.after_step(mirror);  // may switch the mirror's time step (the coarse-dt approach)
    tell_switch();
    loop.guard(mirror);
    loop.checkpoint_if_due(mirror, checkpoint, write_checkpoint);
    loop.report(mirror);
  }

  // ---- The summary and the run file, as the engine's own run writes them.
  const RunSummary sum =
      finish_run(mirror, observers, mirror.steps() - loop.first_step(), loop.elapsed(),
                 "lammps pair gran/" + std::string(NormalLaws::names_of(mirror.physics().normal).lammps) + "/" +
                     std::string(TangentialLaws::names_of(mirror.physics().tangential).lammps) + ", " +
                     std::to_string(ranks) + " rank" + (ranks > 1 ? "s" : ""),
                 loop.line());
  const RunRecord record{sum,  loop.costs(), advice.collision_time, warm ? &*warm : nullptr, "lammps", lammps.version(),
                         ranks};
  write_run_file(scene, options, record, mirror, base, observers);
  std::filesystem::remove(checkpoint);
  observers.remove_segments();
  // The run file holds everything but LAMMPS's own log, which is kept beside it.
  std::error_code ignored;
  std::filesystem::copy_file(std::filesystem::path(dir) / "log.lammps", options.out + ".lammps.log",
                             std::filesystem::copy_options::overwrite_existing, ignored);
  std::filesystem::remove_all(dir, ignored);
  return sum;
}

}  // namespace vibrochute
