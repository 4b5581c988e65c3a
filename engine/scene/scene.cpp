#include "scene/scene.hpp"

#include <toml++/toml.h>

#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <numbers>
#include <sstream>
#include <variant>

#include "contact/contact_laws.hpp"
#include "scene/time_step.hpp"

namespace vibrochute {

SceneError::SceneError(const std::string& f, const std::string& k, const std::string& r)
    : std::runtime_error(f + ": " + (k.empty() ? std::string() : "key '" + k + "': ") + r),
      file(f),
      key(k),
      reason(r) {}

double Scene::omega() const { return 2.0 * std::numbers::pi * vibration.frequency; }

double Scene::S() const {
  if (!vibrated()) return 0.0;
  const double aw = vibration.amplitude * omega();
  return aw * aw / (gravity.magnitude * grains.diameter);
}

double Scene::grain_mass(double r) const { return grains.density * 4.0 / 3.0 * std::numbers::pi * r * r * r; }

double Scene::Gamma() const { return vibrated() ? vibration.amplitude * omega() * omega() / gravity.magnitude : 0.0; }

namespace {

using Slot = std::variant<double*, std::int64_t*, std::string*>;
struct Field {
  std::string key;  // dotted path
  Slot slot;
  std::string doc;
};

// The schema: every key a scene may hold. One list, so loading, printing and documenting agree.
std::vector<Field> fields(Scene& s) {
  return {
      {"seed", &s.seed, "seed of the flowing grains' placement"},
      {"box.length", &s.box.length, "L, periodic length along the flow x (d)"},
      {"box.width", &s.box.width, "W, periodic width along y (d)"},
      {"gravity.angle", &s.gravity.angle, "theta, inclination in degrees"},
      {"gravity.magnitude", &s.gravity.magnitude, "g (units of g)"},
      {"grains.count", &s.grains.count, "N, flowing grains"},
      {"grains.diameter", &s.grains.diameter, "mean diameter d"},
      {"grains.polydispersity", &s.grains.polydispersity, "diameters uniform in d(1 +- p)"},
      {"grains.density", &s.grains.density, "rho (m_d/d^3); 6/pi gives a d-grain unit mass"},
      {"grains.initial_packing", &s.grains.initial_packing, "loose | dense"},
      {"grains.loose_fraction", &s.grains.loose_fraction, "phi_i of the loose random placement"},
      {"grains.dense_settle_time", &s.grains.dense_settle_time, "dense: longest settling before t = 0"},
      {"contact.normal", &s.contact.normal, NormalLaws::summary()},
      {"contact.tangential", &s.contact.tangential, TangentialLaws::summary()},
      {"contact.kn", &s.contact.kn, "normal stiffness k_n (m_d g / d)"},
      {"contact.kt_over_kn", &s.contact.kt_over_kn, "k_t / k_n"},
      {"contact.gamma_n", &s.contact.gamma_n, "normal damping gamma_n (sqrt(g/d))"},
      {"contact.gamma_t", &s.contact.gamma_t, "tangential damping gamma_t (sqrt(g/d))"},
      {"contact.friction", &s.contact.friction, "Coulomb coefficient mu"},
      {"contact.base_mass", &s.contact.base_mass, "frozen (m_eff = m_flowing) | pair (m_i m_j/(m_i+m_j))"},
      {"base.file", &s.base.file, "bumpy base HDF5 from `vibrochute base`; empty: build it in the run"},
      {"base.seed", &s.base.seed, "seed of the base pour"},
      {"base.diameter", &s.base.diameter, "base grain diameter (d)"},
      {"base.bed_count", &s.base.bed_count, "grains poured to make the bed (of one tile with base.tiles)"},
      {"base.slab_thickness", &s.base.slab_thickness, "t_b, slab cut around the bed's mid-plane (d)"},
      {"base.keep", &s.base.keep, "whole (grain wholly inside the slab) | centre (centre inside)"},
      {"base.pour_dt", &s.base.pour_dt, "time step of the pour"},
      {"base.rest_speed", &s.base.rest_speed, "bed at rest when every grain is slower (sqrt(g d))"},
      {"base.max_pour_time", &s.base.max_pour_time, "longest pour before giving up (sqrt(d/g))"},
      {"base.tiles", &s.base.tiles,
       "the base poured on an (L / tiles) x (W / tiles) box, repeated tiles x tiles times (1: poured on the whole "
       "box)"},
      {"vibration.amplitude", &s.vibration.amplitude, "A (d); z_b = A sin(omega t)"},
      {"vibration.frequency", &s.vibration.frequency, "f (f_g); omega = 2 pi f"},
      {"run.dt", &s.run.dt, "time step (sqrt(d/g))"},
      {"run.duration", &s.run.duration, "simulated time (sqrt(d/g))"},
      {"run.skin", &s.run.skin, "Verlet-list skin (d)"},
      {"run.timeseries_interval", &s.run.timeseries_interval, "time between time-series rows"},
      {"run.snapshot_interval", &s.run.snapshot_interval, "time between snapshots (0: none)"},
      {"run.progress", &s.run.progress, "auto | on | off | lines: progress on stderr"},
      {"run.reorder", &s.run.reorder,
       "off (slots in the order the grains were made) | cells (renumbered in cell order at each neighbour rebuild: "
       "big scenes run at small ones' per-grain speed; other bits than off)"},
      {"run.from", &s.run.from,
       "warm start: a finished run file (same base, grains, N and box) whose final state the flowing grains "
       "start from, springs included; time and base motion start afresh (empty: the initial packing)"},
      {"run.engine", &s.run.engine,
       "vibrochute (this engine) | lammps (LAMMPS's lmp under mpirun, x-y decomposed, for scenes beyond one core; "
       "observed, sampled and written by this engine's code: README, Big scenes)"},
      {"run.ranks", &s.run.ranks, "run.engine = lammps: MPI ranks (1: lmp without mpirun)"},
      {"approach.dt", &s.approach.dt,
       "coarse-dt approach: the transient's time step until the sampler's verdict (steady, or the bound), then "
       "run.dt for approach.settle and the whole sampling window; springs carry over (0: off, run.dt throughout)"},
      {"approach.settle", &s.approach.settle,
       "coarse-dt approach: time at run.dt between the switch and the first snapshot (sqrt(d/g))"},
      {"approach.accelerating", &s.approach.accelerating,
       "coarse-dt approach: wait | final. wait: an accelerating verdict at approach.dt does not end the approach, "
       "which goes on to a steady verdict or the bound (a quasi-linear stretch of a slow approach was called "
       "accelerating at 29 deg, S = 247); final: it ends it, as steady.on_unsteady says"},
      {"frames.interval", &s.frames.interval,
       "time between frames (sqrt(d/g)); 0: none. A frame holds every grain's position, velocity and spin, "
       "the base, the time: /frames of the run file and an XDMF sidecar (ParaView); never changes a trajectory"},
      {"frames.start", &s.frames.start, "time of the first frame (sqrt(d/g)); frame k at start + k interval"},
      {"guard.max_overlap", &s.guard.max_overlap, "stop when a contact overlap exceeds this (d)"},
      {"guard.max_speed", &s.guard.max_speed, "stop when a grain is faster than this (sqrt(g d))"},
      {"guard.max_height", &s.guard.max_height, "stop when a grain rises above this (d)"},
      {"guard.min_height", &s.guard.min_height, "stop when a flowing grain sinks below this (d)"},
      {"guard.max_energy_error", &s.guard.max_energy_error,
       "energy ledger on (`run` without --no-ledger): stop when |ledger residual| exceeds this fraction of its "
       "scale (dissipated + held energy + the layer's weight x d); measured 7e-5 at the paper's dt, 1.5 % at the "
       "stability bound, 21-27 % at 3x it"},
      {"guard.max_energy_jump", &s.guard.max_energy_jump,
       "stop when the flowing grains' kinetic energy rises by more than this between two checks (m_d g d per "
       "flowing grain); the base kicks of the paper's hardest cases reach 2.2 at the paper's dt"},
      {"guard.check_interval", &s.guard.check_interval, "steps between guard checks"},
      {"sampling.snapshots", &s.sampling.snapshots, "snapshots averaged at steady state (paper: 4000)"},
      {"sampling.interval_steps", &s.sampling.interval_steps, "fixed base: steps between snapshots (paper: 500)"},
      {"sampling.phases", &s.sampling.phases,
       "vibrated base: snapshots per cycle at equal phases (paper: 40); cycles = snapshots / phases"},
      {"sampling.bin_width", &s.sampling.bin_width, "depth-bin thickness (d), bins fixed in the lab frame"},
      {"sampling.z_top", &s.sampling.z_top, "top of the highest bin (d); bins start at z = 0"},
      {"steady.mode", &s.steady.mode,
       "detect (sample once steady) | fixed (sample from steady.start_time) | off (no sampling)"},
      {"steady.start_time", &s.steady.start_time, "fixed: sampling start; detect: earliest verdict (sqrt(d/g))"},
      {"steady.check_interval", &s.steady.check_interval, "detect: time between verdicts (sqrt(d/g))"},
      {"steady.window", &s.steady.window,
       "detect: window w; steady is tested on trailing records of >= 2 w (sqrt(d/g))"},
      {"steady.stop_speed", &s.steady.stop_speed, "detect: flow stopped when |mean v_x| < this (sqrt(g d))"},
      {"steady.accel_threshold", &s.steady.accel_threshold, "detect: accelerating when dv_x/dt stays above (g)"},
      {"steady.accel_decay_time", &s.steady.accel_decay_time,
       "detect: accelerating only if the slopes of 3 windows decay slower than this (sqrt(d/g))"},
      {"steady.drift_tolerance", &s.steady.drift_tolerance,
       "detect: steady when the drift over steady.drift_horizon is bounded by this fraction of v_x (95 %)"},
      {"steady.drift_horizon", &s.steady.drift_horizon,
       "detect: horizon of the drift test, at least the averaging window (sqrt(d/g))"},
      {"steady.on_unsteady", &s.steady.on_unsteady,
       "stopping or accelerating verdict: sample (anyway, flagged) | stop (end the run) | wait (for a steady "
       "verdict until the bound)"},
  };
}

const char* type_name(const Slot& s) {
  return std::visit(
      [](auto* p) -> const char* {
        using T = std::remove_pointer_t<decltype(p)>;
        if constexpr (std::is_same_v<T, double>)
          return "float";
        else if constexpr (std::is_same_v<T, std::int64_t>)
          return "integer";
        else
          return "string";
      },
      s);
}

std::string format_double(double v) {
  char buf[64];
  auto [end, ec] = std::to_chars(buf, buf + sizeof buf, v);
  std::string out(buf, end);
  // TOML floats need a '.' or an exponent.
  if (out.find_first_of(".eE") == std::string::npos && out.find_first_of("ni") == std::string::npos) out += ".0";
  return out;
}

std::string quote(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out + "\"";
}

std::string value_text(const Slot& slot) {
  return std::visit(
      [](auto* p) -> std::string {
        using T = std::remove_pointer_t<decltype(p)>;
        if constexpr (std::is_same_v<T, double>)
          return format_double(*p);
        else if constexpr (std::is_same_v<T, std::int64_t>)
          return std::to_string(*p);
        else
          return quote(*p);
      },
      slot);
}

const char* toml_type(const toml::node& n) {
  switch (n.type()) {
    case toml::node_type::table:
      return "a table";
    case toml::node_type::array:
      return "an array";
    case toml::node_type::string:
      return "a string";
    case toml::node_type::integer:
      return "an integer";
    case toml::node_type::floating_point:
      return "a float";
    case toml::node_type::boolean:
      return "a boolean";
    default:
      return "a date or time";
  }
}

// Assigns a TOML node to a schema slot, checking its type.
void assign(const Field& f, const toml::node& node, const std::string& file) {
  std::visit(
      [&](auto* p) {
        using T = std::remove_pointer_t<decltype(p)>;
        if constexpr (std::is_same_v<T, double>) {
          if (!node.is_number())
            throw SceneError(file, f.key, std::string("expected a number, got ") + toml_type(node));
          *p = node.value<double>().value();
          if (!std::isfinite(*p)) throw SceneError(file, f.key, "must be finite");
        } else if constexpr (std::is_same_v<T, std::int64_t>) {
          if (node.is_integer()) {
            *p = node.value<std::int64_t>().value();
          } else if (node.is_floating_point() && std::floor(*node.value<double>()) == *node.value<double>() &&
                     std::abs(*node.value<double>()) < 9e15) {
            *p = static_cast<std::int64_t>(*node.value<double>());
          } else {
            throw SceneError(file, f.key, std::string("expected an integer, got ") + toml_type(node));
          }
        } else {
          if (!node.is_string())
            throw SceneError(file, f.key, std::string("expected a string, got ") + toml_type(node));
          *p = *node.value<std::string>();
        }
      },
      f.slot);
}

void apply_table(const toml::table& table, const std::string& prefix, std::map<std::string, const Field*>& by_key,
                 const std::string& file) {
  for (auto&& [k, node] : table) {
    const std::string key = prefix.empty() ? std::string(k.str()) : prefix + "." + std::string(k.str());
    if (const auto* sub = node.as_table()) {
      apply_table(*sub, key, by_key, file);
      continue;
    }
    auto it = by_key.find(key);
    if (it == by_key.end()) throw SceneError(file, key, "unknown key (`vibrochute keys` lists them)");
    assign(*it->second, node, file);
  }
}

void apply_override(const std::string& text, std::map<std::string, const Field*>& by_key) {
  const auto eq = text.find('=');
  if (eq == std::string::npos || eq == 0) throw SceneError("--set", text, "expected key.path=value");
  const std::string key = text.substr(0, eq);
  const std::string value = text.substr(eq + 1);
  auto it = by_key.find(key);
  if (it == by_key.end()) throw SceneError("--set", key, "unknown key (`vibrochute keys` lists them)");
  toml::table parsed;
  try {
    parsed = toml::parse("v = " + value);
  } catch (const toml::parse_error&) {
    parsed = toml::table{{"v", value}};  // a bare word is a string
  }
  if (std::holds_alternative<std::string*>(it->second->slot) && !parsed["v"].is_string())
    parsed = toml::table{{"v", value}};
  assign(*it->second, *parsed.get("v"), "--set");
}

// The schema's fields by key (they point into the scene `schema` was made from).
std::map<std::string, const Field*> by_key_of(const std::vector<Field>& schema) {
  std::map<std::string, const Field*> by_key;
  for (const auto& f : schema) by_key[f.key] = &f;
  return by_key;
}

Scene parse_impl(const std::string& text, const std::string& file, const std::vector<std::string>& overrides) {
  Scene scene;
  const auto schema = fields(scene);
  auto by_key = by_key_of(schema);
  toml::table table;
  try {
    table = toml::parse(text, file);
  } catch (const toml::parse_error& e) {
    std::ostringstream where;
    where << "line " << e.source().begin.line << ", column " << e.source().begin.column;
    throw SceneError(file, "", "malformed TOML at " + where.str() + ": " + std::string(e.description()));
  }
  apply_table(table, "", by_key, file);
  for (const auto& o : overrides) apply_override(o, by_key);
  validate(scene, file);
  return scene;
}

}  // namespace

Scene parse_scene(const std::string& text, const std::string& file, const std::vector<std::string>& overrides) {
  return parse_impl(text, file, overrides);
}

Scene with_override(const Scene& scene, const std::string& assignment) {
  Scene copy = scene;
  const auto schema = fields(copy);
  auto by_key = by_key_of(schema);
  apply_override(assignment, by_key);
  return copy;
}

Scene load_scene(const std::string& path, const std::vector<std::string>& overrides) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) throw SceneError(path, "", "is a folder, not a scene file");
  if (!std::filesystem::exists(path, ec)) throw SceneError(path, "", "no such file (a scene file)");
  std::ifstream in(path);
  if (!in) throw SceneError(path, "", "cannot open the scene file");
  std::stringstream ss;
  ss << in.rdbuf();
  return parse_impl(ss.str(), path, overrides);
}

namespace {
std::string toml_text(const Scene& scene, bool identity_only) {
  Scene copy = scene;
  std::ostringstream out;
  std::string section;
  for (const auto& f : fields(copy)) {
    if (identity_only && (f.key.rfind("guard.", 0) == 0 || f.key == "run.progress")) continue;
    if (identity_only && f.key.rfind("frames.", 0) == 0 && scene.frames.interval == 0) continue;
    // Absent unless set, so that the text (and every case id) of a scene without it is unchanged.
    if (f.key == "run.from" && copy.run.from.empty()) continue;
    if (f.key == "base.tiles" && copy.base.tiles == 1) continue;
    if (f.key == "run.reorder" && copy.run.reorder == "off") continue;
    if (f.key == "run.engine" && copy.run.engine == "vibrochute") continue;
    if (f.key == "run.ranks" && copy.run.ranks == 1) continue;
    if (f.key.rfind("approach.", 0) == 0 && !copy.approach.on()) continue;
    const auto dot = f.key.rfind('.');
    const std::string sec = dot == std::string::npos ? "" : f.key.substr(0, dot);
    const std::string name = dot == std::string::npos ? f.key : f.key.substr(dot + 1);
    if (sec != section) {
      out << "\n[" << sec << "]\n";
      section = sec;
    }
    out << name << " = " << value_text(f.slot) << "\n";
  }
  return out.str();
}
}  // namespace

std::string to_toml(const Scene& scene) { return toml_text(scene, false); }

std::string identity_toml(const Scene& scene) { return toml_text(scene, true); }

std::string describe_keys() {
  Scene defaults;
  std::ostringstream out;
  for (const auto& f : fields(defaults)) {
    out << f.key << " (" << type_name(f.slot) << ", default " << value_text(f.slot) << ")\n    " << f.doc << "\n";
  }
  return out.str();
}

namespace {
void require(bool ok, const std::string& file, const std::string& key, const std::string& reason) {
  if (!ok) throw SceneError(file, key, reason);
}
bool one_of(const std::string& v, std::initializer_list<const char*> options) {
  for (const char* o : options)
    if (v == o) return true;
  return false;
}
}  // namespace

void validate(const Scene& s, const std::string& file) {
  require(s.seed >= 0, file, "seed", "must be >= 0");
  require(s.box.length > 0, file, "box.length", "must be > 0");
  require(s.box.width > 0, file, "box.width", "must be > 0");
  require(s.gravity.angle >= 0 && s.gravity.angle < 90, file, "gravity.angle", "must lie in [0, 90) degrees");
  require(s.gravity.magnitude >= 0, file, "gravity.magnitude", "must be >= 0");
  require(s.grains.count >= 1 && s.grains.count <= 10'000'000, file, "grains.count", "must lie in [1, 1e7]");
  require(s.grains.diameter > 0, file, "grains.diameter", "must be > 0");
  require(s.grains.polydispersity >= 0 && s.grains.polydispersity < 0.5, file, "grains.polydispersity",
          "must lie in [0, 0.5)");
  require(s.grains.density > 0, file, "grains.density", "must be > 0");
  require(one_of(s.grains.initial_packing, {"loose", "dense"}), file, "grains.initial_packing",
          "must be \"loose\" or \"dense\", got \"" + s.grains.initial_packing + "\"");
  require(s.grains.loose_fraction > 0 && s.grains.loose_fraction <= 0.35, file, "grains.loose_fraction",
          "must lie in (0, 0.35]: random sequential placement jams near 0.38");
  require(s.grains.dense_settle_time > 0, file, "grains.dense_settle_time", "must be > 0");
  require(NormalLaws::contains(s.contact.normal), file, "contact.normal",
          "must be " + NormalLaws::alternatives() + ", got \"" + s.contact.normal + "\"");
  require(TangentialLaws::contains(s.contact.tangential), file, "contact.tangential",
          "must be " + TangentialLaws::alternatives() + ", got \"" + s.contact.tangential + "\"");
  require(s.contact.kn > 0, file, "contact.kn", "must be > 0");
  require(s.contact.kt_over_kn >= 0, file, "contact.kt_over_kn", "must be >= 0");
  require(s.contact.gamma_n >= 0, file, "contact.gamma_n", "must be >= 0");
  require(s.contact.gamma_t >= 0, file, "contact.gamma_t", "must be >= 0");
  require(s.contact.friction >= 0, file, "contact.friction", "must be >= 0");
  require(one_of(s.contact.base_mass, {"frozen", "pair"}), file, "contact.base_mass",
          "must be \"frozen\" or \"pair\", got \"" + s.contact.base_mass + "\"");
  require(s.base.diameter > 0, file, "base.diameter", "must be > 0");
  require(s.base.seed >= 0, file, "base.seed", "must be >= 0");
  require(s.base.bed_count >= 1, file, "base.bed_count", "must be >= 1");
  require(s.base.slab_thickness > s.base.diameter, file, "base.slab_thickness",
          "must exceed base.diameter, or no grain lies wholly in the slab");
  require(one_of(s.base.keep, {"whole", "centre"}), file, "base.keep",
          "must be \"whole\" or \"centre\", got \"" + s.base.keep + "\"");
  require(s.base.pour_dt > 0, file, "base.pour_dt", "must be > 0");
  require(s.base.rest_speed > 0, file, "base.rest_speed", "must be > 0");
  require(s.base.max_pour_time > 0, file, "base.max_pour_time", "must be > 0");
  require(s.base.tiles >= 1, file, "base.tiles", "must be >= 1");
  // The pour's neighbour list needs 3 x 3 columns of (base.diameter + run.skin) on one tile.
  const double tile_min = 3.0 * (s.base.diameter + s.run.skin);
  require(s.base.tiles == 1 || std::min(s.box.length, s.box.width) / static_cast<double>(s.base.tiles) >= tile_min,
          file, "base.tiles",
          "a tile of the box (" + format_double(s.box.length / static_cast<double>(s.base.tiles)) + " x " +
              format_double(s.box.width / static_cast<double>(s.base.tiles)) +
              " d) must be at least 3 (base.diameter + run.skin) = " + format_double(tile_min) +
              " d across for the pour");
  require(s.vibration.amplitude >= 0, file, "vibration.amplitude", "must be >= 0");
  require(s.vibration.frequency >= 0, file, "vibration.frequency", "must be >= 0");
  // One of the two alone would silently run a fixed base (vibrated() needs both).
  if ((s.vibration.amplitude > 0) != (s.vibration.frequency > 0)) {
    const bool a = s.vibration.amplitude > 0;
    throw SceneError(
        file, a ? "vibration.amplitude" : "vibration.frequency",
        std::string(a ? "A = " + format_double(s.vibration.amplitude) + " d without vibration.frequency"
                      : "f = " + format_double(s.vibration.frequency) + " f_g without vibration.amplitude") +
            ": a vibrated base needs both vibration.amplitude and vibration.frequency > 0, a fixed one "
            "both 0");
  }
  require(s.run.dt > 0, file, "run.dt", "must be > 0");
  require(s.run.duration >= 0, file, "run.duration", "must be >= 0");
  require(s.run.skin > 0, file, "run.skin", "must be > 0");
  require(one_of(s.run.reorder, {"off", "cells"}), file, "run.reorder",
          "must be \"off\" or \"cells\", got \"" + s.run.reorder + "\"");
  require(one_of(s.run.engine, {"vibrochute", "lammps"}), file, "run.engine",
          "must be \"vibrochute\" or \"lammps\", got \"" + s.run.engine + "\"");
  require(s.run.ranks >= 1, file, "run.ranks", "must be >= 1");
  require(s.run.ranks == 1 || s.run.engine == "lammps", file, "run.ranks",
          "ranks are LAMMPS's: set run.engine = \"lammps\" (this engine's own runs take run --threads)");
  require(s.run.timeseries_interval > 0, file, "run.timeseries_interval", "must be > 0");
  require(s.run.snapshot_interval >= 0, file, "run.snapshot_interval", "must be >= 0");
  require(s.frames.interval >= 0, file, "frames.interval", "must be >= 0 (0: no frames)");
  require(s.frames.interval == 0 || s.frames.interval >= s.run.dt, file, "frames.interval",
          "must be at least run.dt: frames closer than one time step");
  require(s.frames.start >= 0, file, "frames.start", "must be >= 0");
  require(s.guard.max_overlap > 0, file, "guard.max_overlap", "must be > 0");
  require(s.guard.max_speed > 0, file, "guard.max_speed", "must be > 0");
  require(s.guard.max_height > s.guard.min_height, file, "guard.max_height", "must exceed guard.min_height");
  require(s.guard.max_energy_error > 0, file, "guard.max_energy_error", "must be > 0");
  require(s.guard.max_energy_jump > 0, file, "guard.max_energy_jump", "must be > 0");
  require(s.guard.check_interval >= 1, file, "guard.check_interval", "must be >= 1");
  require(one_of(s.run.progress, {"auto", "on", "off", "lines"}), file, "run.progress",
          "must be auto, on, off or lines");
  require(s.sampling.snapshots >= 1, file, "sampling.snapshots", "must be >= 1");
  require(s.sampling.interval_steps >= 1, file, "sampling.interval_steps", "must be >= 1");
  require(s.sampling.phases >= 1, file, "sampling.phases", "must be >= 1");
  require(s.sampling.bin_width > 0, file, "sampling.bin_width", "must be > 0");
  require(s.sampling.z_top >= 2 * s.sampling.bin_width, file, "sampling.z_top", "must hold at least two bins");
  require(one_of(s.steady.mode, {"detect", "fixed", "off"}), file, "steady.mode",
          "must be \"detect\", \"fixed\" or \"off\", got \"" + s.steady.mode + "\"");
  require(s.steady.start_time >= 0, file, "steady.start_time", "must be >= 0");
  require(s.steady.check_interval > 0, file, "steady.check_interval", "must be > 0");
  require(s.steady.window > 0, file, "steady.window", "must be > 0");
  require(s.steady.stop_speed >= 0, file, "steady.stop_speed", "must be >= 0");
  require(s.steady.accel_threshold > 0, file, "steady.accel_threshold", "must be > 0");
  require(s.steady.drift_tolerance >= 0, file, "steady.drift_tolerance", "must be >= 0");
  require(s.steady.drift_horizon > 0, file, "steady.drift_horizon", "must be > 0");
  require(s.steady.accel_decay_time > 0, file, "steady.accel_decay_time", "must be > 0");
  require(one_of(s.steady.on_unsteady, {"sample", "stop", "wait"}), file, "steady.on_unsteady",
          "must be \"sample\", \"stop\" or \"wait\", got \"" + s.steady.on_unsteady + "\"");
  if (s.vibrated() && s.steady.mode != "off") {
    require(s.sampling.snapshots % s.sampling.phases == 0, file, "sampling.snapshots",
            "must be a whole number of cycles: a multiple of sampling.phases");
    require(1.0 / (s.vibration.frequency * static_cast<double>(s.sampling.phases)) >= s.run.dt, file, "sampling.phases",
            "gives snapshots closer than one time step: 1 / (f phases) < run.dt");
  }
  const double cutoff = 2 * 0.5 * std::max(s.grains.diameter * (1 + s.grains.polydispersity), s.base.diameter);
  require(s.box.length >= 3 * (cutoff + s.run.skin), file, "box.length",
          "must be at least three neighbour cells (3 x (largest diameter + skin))");
  require(s.box.width >= 3 * (cutoff + s.run.skin), file, "box.width",
          "must be at least three neighbour cells (3 x (largest diameter + skin))");
  const auto advice = advise_time_step(s);
  if (s.run.dt > advice.stability_limit) {
    std::ostringstream why;
    why << "dt = " << s.run.dt << " exceeds the stability bound " << advice.stability_limit
        << " (2/(sqrt(12) omega0), t_c = " << advice.collision_time << "); see `vibrochute check`";
    throw SceneError(file, "run.dt", why.str());
  }
  require(s.approach.dt >= 0, file, "approach.dt", "must be >= 0 (0: no coarse-dt approach)");
  if (s.approach.on()) {
    require(s.approach.dt > s.run.dt, file, "approach.dt",
            "must exceed run.dt (" + format_double(s.run.dt) + "), the time step it switches to");
    if (s.approach.dt > advice.stability_limit) {
      std::ostringstream why;
      why << "dt = " << s.approach.dt << " exceeds the stability bound " << advice.stability_limit
          << " (2/(sqrt(12) omega0), t_c = " << advice.collision_time << "); see `vibrochute check`";
      throw SceneError(file, "approach.dt", why.str());
    }
    require(s.steady.mode != "off", file, "approach.dt",
            "needs steady.mode = detect or fixed: with steady.mode = off nothing says when to switch to run.dt");
    require(s.approach.settle >= 0, file, "approach.settle", "must be >= 0");
    require(one_of(s.approach.accelerating, {"wait", "final"}), file, "approach.accelerating",
            "must be \"wait\" or \"final\", got \"" + s.approach.accelerating + "\"");
  }
  // What LAMMPS is not told (app/lammps_run.hpp): refused, never run differently.
  if (s.run.engine == "lammps") {
    require(s.run.reorder == "off", file, "run.reorder",
            "run.engine = lammps: LAMMPS orders its own atoms (atom_modify sort); leave run.reorder off");
  }
  if (s.base.pour_dt > advice.stability_limit) {
    throw SceneError(file, "base.pour_dt", "exceeds the stability bound " + format_double(advice.stability_limit));
  }
}

}  // namespace vibrochute
