#include "app/run_file.hpp"

#include <cstdio>
#include <filesystem>
#include <sstream>

#include "core/hdf5_file.hpp"
#include "io/base_file.hpp"
#include "io/provenance.hpp"
#include "io/version.hpp"
#include "io/xdmf.hpp"

namespace vibrochute {

RunSummary finish_run(const Simulation& sim, const RunObservers& observers, std::int64_t steps_done,
                      double wall_seconds, const std::string& kernel, ProgressLine& line) {
  RunSummary sum;
  sum.wall_seconds = wall_seconds;
  sum.steps = steps_done;
  sum.steps_per_second = wall_seconds > 0 ? static_cast<double>(steps_done) / wall_seconds : 0;
  sum.steady = observers.sampler().verdict();
  sum.snapshots = observers.sampler().samples().size();
  sum.n_flowing = sim.grains().n_flowing;
  sum.n_base = sim.grains().n_base();
  sum.particle_steps_per_second = sum.steps_per_second * static_cast<double>(sim.grains().size());
  sum.kernel = kernel;
  std::ostringstream s;
  s << "done: " << steps_done << " steps in " << format_duration(wall_seconds) << ", "
    << static_cast<long>(sum.steps_per_second) << " steps/s";
  line.finish(s.str());
  for (const auto& message : observers.sampler().report()) std::fprintf(stderr, "%s\n", message.c_str());
  return sum;
}

void write_run_file(const Scene& scene, const RunOptions& options, const RunRecord& record, const Simulation& sim,
                    const BumpyBase& base, RunObservers& observers) {
  const std::string partial = options.out + ".partial";
  const RunSummary& sum = record.summary;
  try {
    auto f = H5File::create(partial);
    write_provenance(f, scene, Provenance{options.command_line, "run"});
    f.attr("/", "identity",
           options.identity.empty() ? run_identity(scene, record.warm ? record.warm->identity : "") : options.identity);
    if (record.warm) write_warm_provenance(f, *record.warm);
    f.attr("/", "kernel", sum.kernel);
    f.attr("/", "engine", record.engine);
    f.attr("/", "engine_version",
           record.engine_version.empty() ? std::string(engine_version()) : record.engine_version);
    f.attr("/", "ranks", record.ranks);
    f.attr("/", "wall_seconds", record.costs.wall_seconds);
    f.attr("/", "cpu_seconds", record.costs.cpu_seconds);
    f.attr("/", "threads", static_cast<std::int64_t>(sim.threads()));
    f.attr("/", "steps_per_second", sum.steps_per_second);
    f.attr("/", "particle_steps_per_second", sum.particle_steps_per_second);
    f.attr("/", "collision_time", record.collision_time);
    write_base_group(f, base);
    write_final_state(f, sim);  // what a warm start from this run continues from
    observers.write(f, sim.grains());
  } catch (...) {
    std::filesystem::remove(partial);
    throw;
  }
  // The XDMF sidecar (ParaView) names OUT; written before OUT appears, so a present OUT has it.
  const FrameRecorder& frames = observers.frames();
  if (frames.count() > 0)
    write_xdmf(FrameReader(partial), std::filesystem::path(options.out).filename().string(), xdmf_path(options.out));
  else if (frames.on())
    std::fprintf(stderr, "warning: frames.interval is set but no frame fell before the end of the run\n");
  std::filesystem::rename(partial, options.out);
}

void write_breach_file(const std::string& path, const Scene& scene, const RunOptions& options, const Grains& good,
                       std::int64_t good_step, const Simulation& sim, const std::string& breach) {
  auto f = H5File::create(path);
  write_provenance(f, scene, Provenance{options.command_line, "breach"});
  f.attr("/", "breach", breach);
  auto columns = [&](const std::string& g, const Grains& slots, std::int64_t step) {
    Grains copy;
    const Grains& s = in_id_order(slots, copy);  // in id order, whatever the slots (run.reorder)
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

}  // namespace vibrochute
