#include "app/export_lammps.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <stdexcept>

#include "app/make_simulation.hpp"
#include "core/hdf5_file.hpp"
#include "io/base_file.hpp"
#include "io/provenance.hpp"
#include "setup/bumpy_base.hpp"
#include "setup/initial_packing.hpp"

namespace vibrochute {

Simulation flow_state(const Scene& scene, double time) {
  Simulation sim = make_simulation(scene, scene_base(scene));
  sim.setup();
  sim.run(std::llround(time / scene.run.dt));
  return sim;
}

Simulation state_from_run_file(const Scene& scene, const std::string& run_file) {
  auto f = H5File::open(run_file);
  std::vector<std::size_t> dims;
  const auto pos = f.read_doubles("/final/position", &dims);
  if (dims.size() != 2 || dims[1] != 3) throw std::runtime_error(run_file + ": /final/position is not N x 3");
  const std::size_t n = dims[0];
  const auto vel = f.read_doubles("/final/velocity");
  const auto ang = f.read_doubles("/final/angular_velocity");
  const auto radius = f.read_doubles("/final/radius");
  const auto id = f.read_ints("/final/id");
  if (vel.size() != 3 * n || ang.size() != 3 * n || radius.size() != n || id.size() != n)
    throw std::runtime_error(run_file + ": the /final datasets disagree in length");
  const BumpyBase base = read_base_file(run_file);  // the run file's /base group
  // Masses as every run computes them (Scene::grain_mass), so the state is the run's bit for bit.
  auto mass_of = [&scene](double r) { return scene.grain_mass(r); };
  Grains g;
  for (std::size_t k = 0; k < n; ++k) {
    const std::size_t s = g.add(pos[3 * k], pos[3 * k + 1], pos[3 * k + 2], radius[k], mass_of(radius[k]), id[k]);
    g.vx[s] = vel[3 * k];
    g.vy[s] = vel[3 * k + 1];
    g.vz[s] = vel[3 * k + 2];
    g.wx[s] = ang[3 * k];
    g.wy[s] = ang[3 * k + 1];
    g.wz[s] = ang[3 * k + 2];
  }
  g.n_flowing = n;
  for (std::size_t k = 0; k < base.size(); ++k)
    g.add(base.x[k], base.y[k], base.z[k], base.radius[k], mass_of(base.radius[k]), static_cast<std::int64_t>(n + k));
  // /final@step is an integer attribute; read_double_attr converts it. A coarse-dt approach took
  // steps of two sizes (/steady@switch_step): the state stands at the run.dt step of its time then.
  auto step = static_cast<std::int64_t>(std::llround(f.read_double_attr("/final", "step")));
  if (f.has_attr("/steady", "switch_step") && f.read_int_attr("/steady", "switch_step") >= 0)
    step = std::llround(f.read_double_attr("/final", "time") / scene.run.dt);
  Simulation sim = make_simulation(scene, std::move(g));
  sim.set_steps(step);
  sim.setup();
  return sim;
}

Simulation without_history(const Simulation& sim) {
  Simulation fresh(sim.grains(), sim.physics());
  fresh.set_steps(sim.steps());
  fresh.setup();
  return fresh;
}

void write_state_file(const std::string& path, const Simulation& sim, const Scene& scene,
                      const std::string& command_line) {
  Grains copy;
  const Grains& g = in_id_order(sim.grains(), copy);  // as a run file lists them (run.reorder)
  const std::size_t n = g.n_flowing;
  std::vector<double> pos(3 * n), vel(3 * n), ang(3 * n), radius(n);
  std::vector<std::int64_t> id(n);
  for (std::size_t k = 0; k < n; ++k) {
    pos[3 * k] = g.x[k], pos[3 * k + 1] = g.y[k], pos[3 * k + 2] = g.z[k];
    vel[3 * k] = g.vx[k], vel[3 * k + 1] = g.vy[k], vel[3 * k + 2] = g.vz[k];
    ang[3 * k] = g.wx[k], ang[3 * k + 1] = g.wy[k], ang[3 * k + 2] = g.wz[k];
    radius[k] = g.radius[k];
    id[k] = g.id[k];
  }
  BumpyBase base;  // the base grains at rest, as a base file holds them
  base.keep = scene.base.keep;
  for (std::size_t k = n; k < g.size(); ++k) {
    base.x.push_back(g.x[k]);
    base.y.push_back(g.y[k]);
    base.z.push_back(g.z_rest[k]);
    base.radius.push_back(g.radius[k]);
    base.thickness = std::max(base.thickness, g.z_rest[k] + g.radius[k]);
  }
  const std::string partial = path + ".partial";
  if (const auto parent = std::filesystem::path(path).parent_path(); !parent.empty())
    std::filesystem::create_directories(parent);
  {
    auto f = H5File::create(partial);
    write_provenance(f, scene, Provenance{command_line, "state"});
    write_base_group(f, base);
    f.write("/final/position", pos, {n, 3}, "d");
    f.write("/final/velocity", vel, {n, 3}, "sqrt(g d)");
    f.write("/final/angular_velocity", ang, {n, 3}, "sqrt(g/d)");
    f.write("/final/radius", radius, {n}, "d");
    f.write("/final/id", id, {n}, "1");
    f.attr("/final", "time", sim.time());
    f.attr("/final", "step", sim.steps());
    f.attr("/final", "base_offset", sim.physics().motion.offset(sim.time()));
  }
  std::filesystem::rename(partial, path);
}

LammpsFiles export_lammps(const Scene& scene, const ExportLammpsRequest& r) {
  Simulation sim = r.from.empty() ? flow_state(scene, r.time) : state_from_run_file(scene, r.from);
  if (!r.save_state.empty()) write_state_file(r.save_state, sim, scene, r.command_line);
  LammpsExportOptions o = r.options;
  if (o.source.empty()) o.source = r.from.empty() ? "the scene run for t = " + std::to_string(sim.time()) : r.from;
  return write_lammps_export(sim.grains(), sim.physics(), sim.steps(), r.dir, o);
}

}  // namespace vibrochute
