#include "campaign/cost_study.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "campaign/toml_values.hpp"

namespace vibrochute {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::vector<std::string> sets_of(const toml::table& t, const std::string& file, const std::string& where) {
  std::vector<std::string> out;
  for (auto&& [k, node] : t) out.push_back(std::string(k.str()) + "=" + toml_literal(node, file, where));
  return out;
}

std::vector<std::string> literals(const toml::node_view<const toml::node> n, const std::string& file,
                                  const std::string& where) {
  std::vector<std::string> out;
  if (!n) return out;
  const auto* arr = n.as_array();
  if (!arr) throw SceneError(file, where, "must be a list of values");
  for (const auto& v : *arr) out.push_back(toml_literal(v, file, where));
  return out;
}

}  // namespace

CostStudy load_cost_study(const std::string& path) {
  const auto t = parse_toml_file(path);
  const auto* study = t["study"].as_table();
  if (!study) throw SceneError(path, "study", "must be a table ([study])");
  CostStudy out;
  const auto* scenes = (*study)["scenes"].as_array();
  if (!scenes || scenes->empty())
    throw SceneError(path, "study.scenes", "missing: a list of { name = ..., set = { ... } } scenes");
  for (std::size_t k = 0; k < scenes->size(); ++k) {
    const std::string where = "study.scenes[" + std::to_string(k) + "]";
    const auto* s = scenes->get(k)->as_table();
    const std::string name = s ? (*s)["name"].value_or(std::string()) : std::string();
    if (name.empty() || name.find_first_of(" -/") != std::string::npos)
      throw SceneError(path, where + ".name", "missing, or contains ' ', '-' or '/' (it names files)");
    const auto* set = (*s)["set"].as_table();
    out.scenes.emplace_back(name, set ? sets_of(*set, path, where + ".set") : std::vector<std::string>{});
  }
  for (auto&& [k, node] : *study) {
    const std::string name(k.str());
    if (name == "scenes") continue;
    const std::string where = "study." + name;
    const auto* s = node.as_table();
    if (!s) throw SceneError(path, where, "must be a table: a scale of the study ([study." + name + "])");
    for (auto&& [kk, nn] : *s) {
      static const char* known[] = {"fidelities", "reference_tier", "reference", "dt",
                                    "snapshots",  "start_time",     "skin",      "tier_points"};
      if (std::find(std::begin(known), std::end(known), std::string(kk.str())) == std::end(known))
        throw SceneError(path, where + "." + std::string(kk.str()),
                         "unknown key (fidelities, reference_tier, reference, dt, snapshots, start_time, skin, "
                         "tier_points)");
    }
    CostStudyScale sc;
    sc.name = name;
    sc.fidelities = literals((*s)["fidelities"], path, where + ".fidelities");
    if (sc.fidelities.empty()) throw SceneError(path, where + ".fidelities", "missing: the FIDELITY values it serves");
    sc.reference_tier = (*s)["reference_tier"].value_or(std::string());
    if (const auto* ref = (*s)["reference"].as_table()) sc.reference = sets_of(*ref, path, where + ".reference");
    if (sc.reference_tier.empty() == sc.reference.empty())
      throw SceneError(path, where, "give exactly one of reference_tier and reference");
    sc.dt = literals((*s)["dt"], path, where + ".dt");
    sc.snapshots = literals((*s)["snapshots"], path, where + ".snapshots");
    sc.start_time = literals((*s)["start_time"], path, where + ".start_time");
    sc.skin = literals((*s)["skin"], path, where + ".skin");
    sc.tier_points = literals((*s)["tier_points"], path, where + ".tier_points");
    for (const auto& other : out.scales)
      for (const auto& f : sc.fidelities)
        if (std::find(other.fidelities.begin(), other.fidelities.end(), f) != other.fidelities.end())
          throw SceneError(path, where + ".fidelities", "'" + f + "' is also served by study." + other.name);
    out.scales.push_back(std::move(sc));
  }
  if (out.scales.empty()) throw SceneError(path, "study", "no scale: add a [study.<name>] table with fidelities");
  return out;
}

std::vector<CaseSpec> cost_study_cases(const CostStudy& study, const std::string& fidelity,
                                       const std::string& manifest_path, const std::string& tiers_path,
                                       const std::string& scene_path) {
  const CostStudyScale* scale = nullptr;
  std::string served;
  for (const auto& s : study.scales) {
    for (const auto& f : s.fidelities) served += (served.empty() ? "" : ", ") + f;
    if (std::find(s.fidelities.begin(), s.fidelities.end(), fidelity) != s.fidelities.end()) scale = &s;
  }
  if (!scale) throw SceneError(manifest_path, "study", "no scale serves fidelity '" + fidelity + "' (" + served + ")");
  const std::string where = "study." + scale->name;
  const auto reference =
      scale->reference_tier.empty() ? scale->reference : load_tier(tiers_path, scale->reference_tier).sets;

  std::vector<CaseSpec> cases;
  for (const auto& [scene, scene_sets] : study.scenes) {
    auto add = [&, &scene = scene, &scene_sets = scene_sets](const std::string& knob, const std::string& value,
                                                             std::vector<std::string> base,
                                                             const std::vector<std::string>& extra) {
      CaseSpec c;
      c.series = scene + "-" + knob;
      c.sets = std::move(base);
      c.sets.insert(c.sets.end(), scene_sets.begin(), scene_sets.end());
      c.sets.insert(c.sets.end(), extra.begin(), extra.end());
      c.label = scene + " " + knob + (value.empty() ? "" : "=" + value);
      c.study_scene = scene;
      c.study_knob = knob;
      c.study_value = value;
      cases.push_back(std::move(c));
    };
    add("reference", "", reference, {});
    // The reference's time between snapshots, kept when dt changes.
    std::vector<std::string> ref_sets = reference;
    ref_sets.insert(ref_sets.end(), scene_sets.begin(), scene_sets.end());
    const Scene ref = load_scene(scene_path, ref_sets);
    // The knobs' runs are independent realisations of the reference's flow (another seed: another
    // initial packing, the same base), so that the noise of a difference is sqrt(se^2 + se_ref^2).
    // The tier points keep the scene's seed: they are the figures' own cases.
    const std::string other_seed = "seed=" + std::to_string(ref.seed + 1);
    auto knob = [&](const std::string& name, const std::string& value, std::vector<std::string> extra) {
      extra.push_back(other_seed);
      add(name, value, reference, extra);
    };
    for (const auto& v : scale->dt) {
      const double dt = std::stod(v);
      const double steps = static_cast<double>(ref.sampling.interval_steps) * ref.run.dt / dt;
      if (!(dt > 0) || std::abs(steps - std::round(steps)) > 1e-6 * steps || std::round(steps) < 1)
        throw SceneError(manifest_path, where + ".dt",
                         "dt = " + v + " does not divide the reference's time between snapshots (" +
                             std::to_string(ref.sampling.interval_steps) + " steps of " + std::to_string(ref.run.dt) +
                             ")");
      knob("dt", v, {"run.dt=" + v, "sampling.interval_steps=" + std::to_string(std::lround(steps))});
    }
    for (const auto& v : scale->snapshots) knob("snapshots", v, {"sampling.snapshots=" + v});
    for (const auto& v : scale->start_time) knob("start_time", v, {"steady.mode=fixed", "steady.start_time=" + v});
    for (const auto& v : scale->skin) knob("skin", v, {"run.skin=" + v});
    for (const auto& tier : scale->tier_points) add("tier", tier, load_tier(tiers_path, tier).sets, {});
  }
  return cases;
}

namespace {

CostComparison scalar(double v, double se, double ref, double ref_se) {
  const double scale = std::abs(ref);
  if (!(scale > 0) || !std::isfinite(v)) return {kNaN, kNaN, kNaN};
  return {std::abs(v - ref) / scale, std::sqrt(se * se + ref_se * ref_se) / scale, ref_se / scale};
}

CostComparison profile(const std::vector<double>& z, const Estimate& e, const Estimate& ref, double z_lo, double z_hi) {
  double d2 = 0, n2 = 0, f2 = 0, r2 = 0;
  std::size_t used = 0;
  for (std::size_t b = 0; b < z.size() && b < e.value.size() && b < ref.value.size(); ++b) {
    if (z[b] < z_lo - 1e-9 || z[b] > z_hi) continue;
    const double v = e.value[b], r = ref.value[b];
    if (!std::isfinite(r)) continue;
    if (!std::isfinite(v)) return {kNaN, kNaN, kNaN};  // the case lost a bin the reference has
    const double d = v - r;
    d2 += d * d;
    n2 += e.se[b] * e.se[b] + ref.se[b] * ref.se[b];
    f2 += ref.se[b] * ref.se[b];
    r2 += r * r;
    ++used;
  }
  if (used == 0 || !(r2 > 0)) return {kNaN, kNaN, kNaN};
  const double norm = std::sqrt(r2);
  return {std::sqrt(d2) / norm, std::sqrt(n2) / norm, std::sqrt(f2) / norm};
}

}  // namespace

CostRow compare_with_reference(const ReducedRun& run, const ReducedRun& ref, double z_min) {
  CostRow row;
  row.Q = scalar(run.flow.Q, run.flow.Q_se, ref.flow.Q, ref.flow.Q_se);
  row.v_s = scalar(run.flow.slip, run.flow.slip_se, ref.flow.slip, ref.flow.slip_se);
  const bool same_bins = run.profile.z == ref.profile.z;
  const double top = ref.flow.H;
  row.vx =
      same_bins ? profile(ref.profile.z, run.profile.vx, ref.profile.vx, z_min, top) : CostComparison{kNaN, kNaN, kNaN};
  row.phi = same_bins ? profile(ref.profile.z, run.profile.phi, ref.profile.phi, z_min, top)
                      : CostComparison{kNaN, kNaN, kNaN};
  return row;
}

}  // namespace vibrochute
