#include "io/warm_start.hpp"

#include <cstdio>
#include <cstring>
#include <filesystem>

#include "setup/initial_packing.hpp"
#include "sim/case_id.hpp"

namespace vibrochute {
namespace {

using ColumnOf = Column Grains::*;

// Interleaves three columns of the flowing grains as an n x 3 array.
std::vector<double> xyz(const Grains& g, ColumnOf a, ColumnOf b, ColumnOf c) {
  const std::size_t n = g.n_flowing;
  std::vector<double> out(3 * n);
  for (std::size_t k = 0; k < n; ++k) {
    out[3 * k] = (g.*a)[k];
    out[3 * k + 1] = (g.*b)[k];
    out[3 * k + 2] = (g.*c)[k];
  }
  return out;
}

// 64-bit FNV-1a over the bytes of the arrays, in order.
class Digest {
 public:
  template <class T>
  void add(const std::vector<T>& v) {
    const auto* p = reinterpret_cast<const unsigned char*>(v.data());
    for (std::size_t k = 0; k < v.size() * sizeof(T); ++k) {
      h_ ^= p[k];
      h_ *= 0x100000001b3ULL;
    }
  }
  std::string hex() const {
    char buf[17];
    std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h_));
    return buf;
  }

 private:
  std::uint64_t h_ = 0xcbf29ce484222325ULL;
};

// What the forces of a state depend on besides the state: equal texts, equal forces.
std::string force_text(const Scene& s) {
  Scene f;
  f.contact = s.contact;
  f.gravity = s.gravity;
  f.grains.density = s.grains.density;
  f.run.skin = s.run.skin;  // the stored list was built with it
  return to_toml(f);
}

std::string number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.9g", v);
  return buf;
}

}  // namespace

std::string write_final_state(H5File& f, const Simulation& sim) {
  const auto by_id = slots_by_id(sim.grains());
  Grains copy;
  const Grains& g = in_id_order(sim.grains(), by_id, copy);  // in id order, whatever the slots (run.reorder)
  const auto reference = [&](const Column& v) {
    std::vector<double> out(v.size());
    for (std::size_t q = 0; q < v.size(); ++q) out[q] = v[slot_at(by_id, q)];
    return out;
  };
  const std::size_t n = g.n_flowing;
  const auto position = xyz(g, &Grains::x, &Grains::y, &Grains::z);
  const auto velocity = xyz(g, &Grains::vx, &Grains::vy, &Grains::vz);
  const auto spin = xyz(g, &Grains::wx, &Grains::wy, &Grains::wz);
  const auto force = xyz(g, &Grains::fx, &Grains::fy, &Grains::fz);
  const auto torque = xyz(g, &Grains::tx, &Grains::ty, &Grains::tz);
  const auto open = sim.neighbors().open_contacts(sim.grains());
  std::vector<std::int64_t> ids;
  std::vector<double> springs;
  for (const auto& c : open) {
    ids.insert(ids.end(), {c.a, c.b});
    springs.insert(springs.end(), {c.hx, c.hy, c.hz});
  }
  const NeighborList& nl = sim.neighbors();
  f.write("/final/position", position, {n, 3}, "d");
  f.write("/final/velocity", velocity, {n, 3}, "sqrt(g d)");
  f.write("/final/angular_velocity", spin, {n, 3}, "sqrt(g/d)");
  f.write("/final/force", force, {n, 3}, "m_d g");
  f.write("/final/torque", torque, {n, 3}, "m_d g d");
  f.write("/final/radius", std::vector<double>(g.radius.begin(), g.radius.begin() + n), {n}, "d");
  f.write("/final/id", std::vector<std::int64_t>(g.id.begin(), g.id.begin() + n), {n}, "1");
  f.write("/final/contacts/ids", ids, {open.size(), 2}, "1");
  f.write("/final/contacts/spring", springs, {open.size(), 3}, "d");
  const auto x0 = reference(nl.reference_x()), y0 = reference(nl.reference_y()), z0 = reference(nl.reference_z());
  f.write("/final/neighbor/x0", x0, {g.size()}, "d");
  f.write("/final/neighbor/y0", y0, {g.size()}, "d");
  f.write("/final/neighbor/z0", z0, {g.size()}, "d");
  f.attr("/final", "time", sim.time());
  f.attr("/final", "step", sim.steps());
  f.attr("/final", "base_offset", sim.physics().motion.offset(sim.time()));
  Digest d;
  for (const std::vector<double>* v : std::initializer_list<const std::vector<double>*>{
           &position, &velocity, &spin, &force, &torque, &springs, &x0, &y0, &z0})
    d.add(*v);
  d.add(ids);
  const std::string digest = d.hex();
  f.attr("/final", "digest", digest);
  return digest;
}

WarmStart load_warm_start(const Scene& scene, const BumpyBase& base) {
  WarmStart w;
  w.path = scene.run.from;
  const auto refuse = [&](const std::string& reason) { throw SceneError(w.path, "run.from", reason); };
  if (!std::filesystem::is_regular_file(w.path)) refuse("no such run file");
  try {
    const H5File f = H5File::open(w.path);
    const std::string format = f.has_attr("/", "format") ? f.read_string_attr("/", "format") : "";
    if (format != "vibrochute-run-1")
      refuse("not a finished run file (format '" + format + "', a run file has 'vibrochute-run-1')");
    if (!f.exists("/final/contacts/ids") || !f.has_attr("/", "identity"))
      refuse("written before warm starts existed: its /final holds no contact springs (rerun it)");
    w.identity = f.read_string_attr("/", "identity");
    w.digest = f.read_string_attr("/final", "digest");
    w.time = f.read_double_attr("/final", "time");
    w.base_offset = f.read_double_attr("/final", "base_offset");
    Scene before;
    try {
      before = parse_scene(f.read_string_attr("/", "scene"), w.path);
    } catch (const SceneError& e) {
      refuse("its scene does not load: " + std::string(e.what()));
    }

    const auto n = static_cast<std::size_t>(scene.grains.count);
    const auto id = f.read_ints("/final/id");
    const auto radius = f.read_doubles("/final/radius");
    if (id.size() != n)
      refuse("another N: it holds " + std::to_string(id.size()) + " flowing grains, the scene " + std::to_string(n) +
             " (grains.count)");
    if (before.box.length != scene.box.length || before.box.width != scene.box.width)
      refuse("another box: " + number(before.box.length) + " x " + number(before.box.width) + " d, the scene's is " +
             number(scene.box.length) + " x " + number(scene.box.width) + " d (box.length, box.width)");
    const auto radii = initial_radii(scene);
    for (std::size_t k = 0; k < n; ++k) {
      if (id[k] != static_cast<std::int64_t>(k))
        refuse("another grain set: slot " + std::to_string(k) + " holds grain " + std::to_string(id[k]));
      if (radius[k] != radii[k])
        refuse("another grain set: grain " + std::to_string(k) + " has radius " + number(radius[k]) + " d there and " +
               number(radii[k]) + " d in this scene (seed, grains.diameter, grains.polydispersity)");
    }
    const auto base_position = f.read_doubles("/base/position");
    const auto base_radius = f.read_doubles("/base/radius");
    if (base_radius.size() != base.size())
      refuse("another base: " + std::to_string(base_radius.size()) + " base grains, the scene's base has " +
             std::to_string(base.size()) + " (base.file, base.seed, ...)");
    for (std::size_t k = 0; k < base.size(); ++k)
      if (base_radius[k] != base.radius[k] || base_position[3 * k] != base.x[k] ||
          base_position[3 * k + 1] != base.y[k] || base_position[3 * k + 2] != base.z[k])
        refuse("another base: base grain " + std::to_string(k) + " differs (base.file, base.seed, ...)");

    // The flowing grains as they ended, on the base at rest: z shifted by the last base offset.
    const auto position = f.read_doubles("/final/position");
    const auto velocity = f.read_doubles("/final/velocity");
    const auto spin = f.read_doubles("/final/angular_velocity");
    Grains& g = w.grains;
    for (std::size_t k = 0; k < n; ++k) {
      const std::size_t s = g.add(position[3 * k], position[3 * k + 1], position[3 * k + 2] - w.base_offset, radius[k],
                                  scene.grain_mass(radius[k]), static_cast<std::int64_t>(k));
      g.vx[s] = velocity[3 * k], g.vy[s] = velocity[3 * k + 1], g.vz[s] = velocity[3 * k + 2];
      g.wx[s] = spin[3 * k], g.wy[s] = spin[3 * k + 1], g.wz[s] = spin[3 * k + 2];
    }
    g.n_flowing = n;
    for (std::size_t k = 0; k < base.size(); ++k)
      g.add(base.x[k], base.y[k], base.z[k], base.radius[k], scene.grain_mass(base.radius[k]),
            static_cast<std::int64_t>(n + k));

    const auto cid = f.read_ints("/final/contacts/ids");
    const auto spring = f.read_doubles("/final/contacts/spring");
    w.contacts.resize(cid.size() / 2);
    for (std::size_t k = 0; k < w.contacts.size(); ++k) {
      w.contacts[k] = {cid[2 * k], cid[2 * k + 1], spring[3 * k], spring[3 * k + 1], spring[3 * k + 2]};
      if (w.contacts[k].a < 0 || w.contacts[k].b >= static_cast<std::int64_t>(g.size()))
        refuse("a contact names grain " + std::to_string(w.contacts[k].b) + ", beyond the grains");
    }

    if (before.vibrated())
      w.exact_reason = "the predecessor's base was vibrated";
    else if (scene.vibrated())
      w.exact_reason = "this run's base is vibrated";
    else if (force_text(before) != force_text(scene))
      w.exact_reason = "another contact law, gravity, density or skin";
    else if (before.run.reorder != "off" || scene.run.reorder != "off")
      w.exact_reason = "run.reorder renumbers the grains, so the continuation sums in another order";
    w.exact = w.exact_reason.empty();
    if (w.exact) {
      w.x0 = f.read_doubles("/final/neighbor/x0");
      w.y0 = f.read_doubles("/final/neighbor/y0");
      w.z0 = f.read_doubles("/final/neighbor/z0");
      const auto force = f.read_doubles("/final/force");
      const auto torque = f.read_doubles("/final/torque");
      for (auto* v : {&w.fx, &w.fy, &w.fz, &w.tx, &w.ty, &w.tz}) v->resize(n);
      for (std::size_t k = 0; k < n; ++k) {
        w.fx[k] = force[3 * k], w.fy[k] = force[3 * k + 1], w.fz[k] = force[3 * k + 2];
        w.tx[k] = torque[3 * k], w.ty[k] = torque[3 * k + 1], w.tz[k] = torque[3 * k + 2];
      }
    }
  } catch (const SceneError&) {
    throw;
  } catch (const std::exception& e) {
    refuse(std::string("unreadable as a run file: ") + e.what());
  }
  return w;
}

void start_warm(Simulation& sim, const WarmStart& w) {
  Grains& g = sim.grains();
  if (w.exact)
    sim.neighbors().rebuild_from_reference(g, w.x0, w.y0, w.z0);
  else
    sim.neighbors().build(g);
  sim.neighbors().restore_contacts(g, w.contacts);
  // The forces (and the ledger's starting powers) of this state, springs read, not advanced ...
  sim.setup_keeping_list();
  if (!w.exact) return;
  // ... or, for the exact start, the predecessor's own: re-evaluating a sliding contact from its
  // capped spring rounds differently from the step that capped it. The set-up evaluation may have
  // rescaled such a spring: the stored springs go back too.
  const std::size_t n = g.n_flowing;
  std::copy_n(w.fx.begin(), n, g.fx.begin());
  std::copy_n(w.fy.begin(), n, g.fy.begin());
  std::copy_n(w.fz.begin(), n, g.fz.begin());
  std::copy_n(w.tx.begin(), n, g.tx.begin());
  std::copy_n(w.ty.begin(), n, g.ty.begin());
  std::copy_n(w.tz.begin(), n, g.tz.begin());
  sim.neighbors().restore_contacts(g, w.contacts);
}

void write_warm_provenance(H5File& f, const WarmStart& w) {
  f.attr("/", "from", w.path);
  f.attr("/", "from_identity", w.identity);
  f.attr("/", "from_digest", w.digest);
  f.attr("/", "from_time", w.time);
  f.attr("/", "from_base_offset", w.base_offset);
  f.attr("/", "from_start", w.exact ? std::string("exact") : "evaluated: " + w.exact_reason);
}

std::string predecessor_key(const std::string& identity) { return "identity:" + identity; }

std::string run_identity(const Scene& scene, const std::string& predecessor_identity) {
  Scene s = scene;
  if (!s.run.from.empty()) s.run.from = predecessor_key(predecessor_identity);
  return case_id(s);
}

}  // namespace vibrochute
