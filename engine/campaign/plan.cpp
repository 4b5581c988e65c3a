#include "campaign/plan.hpp"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <tuple>

#include "campaign/cost_study.hpp"
#include "io/warm_start.hpp"

namespace vibrochute {
namespace fs = std::filesystem;

Scene base_scene(const Scene& scene) {
  Scene b;
  b.box = scene.box;
  b.gravity.magnitude = scene.gravity.magnitude;
  b.grains.density = scene.grains.density;
  b.contact = scene.contact;
  b.base = scene.base;
  b.base.file.clear();
  // The pour runs at the default skin whatever the flow's: the skin changes only the bits of a
  // trajectory, and a study of the skin's cost must not also change the base it stands on.
  return b;
}

namespace {

void write_if_changed(const std::string& path, const std::string& text) {
  if (fs::exists(path)) {
    std::ifstream in(path);
    std::stringstream old;
    old << in.rdbuf();
    if (old.str() == text) return;
  }
  if (const auto dir = fs::path(path).parent_path(); !dir.empty()) fs::create_directories(dir);
  const std::string tmp = path + ".partial";
  std::ofstream(tmp) << text;
  fs::rename(tmp, path);
}

// The order of a chain: S, then Gamma (two pairs may share S).
std::tuple<double, double> chain_order(const Scene& s) { return {s.S(), s.Gamma()}; }

// What the cases of one chain share: every key of their identity but the vibration's.
std::string group_key(Scene s) {
  s.vibration = Scene::VibrationSpec{};
  s.run.from.clear();
  return identity_toml(s);
}

// A label without its vibration keys (the fixed-base start of a chain).
std::string fixed_label(const std::string& label) {
  std::istringstream in(label);
  std::string out;
  for (std::string w; in >> w;)
    if (w.rfind("vibration.", 0) != 0) out += (out.empty() ? "" : " ") + w;
  return "chain start (fixed base)" + (out.empty() ? std::string() : " " + out);
}

ChainSpec resolve_chain(const ChainOptions& cli, const ChainOptions& manifest, const ChainOptions& tier) {
  ChainSpec c;
  for (const auto* o : {&tier, &manifest, &cli}) {
    if (!o->start.empty()) c.start = o->start;
    if (o->split > 0) c.split = o->split;
  }
  return c;
}

// Links the plan's vibrated cases into chains (ChainSpec); `identity` holds each case's scene as
// its id is computed (the base by its id).
void link_chains(Plan& plan, const std::vector<Scene>& identity) {
  std::map<std::string, std::vector<std::size_t>> by_id;  // a case's id before chaining -> its entries
  std::vector<std::string> group_order;
  std::map<std::string, std::vector<std::string>> groups;  // group -> ids, each once
  std::map<std::string, std::size_t> fixed;                // group -> the figure's own fixed-base case
  for (std::size_t n = 0; n < plan.cases.size(); ++n) {
    const ResolvedCase& c = plan.cases[n];
    if (!c.scene.run.from.empty()) continue;  // the manifest chose its start itself
    const std::string key = group_key(identity[n]);
    if (!c.scene.vibrated()) {
      fixed.emplace(key, n);
      continue;
    }
    auto& entries = by_id[c.id];
    if (entries.empty()) {
      if (!groups.count(key)) group_order.push_back(key);
      groups[key].push_back(c.id);
    }
    entries.push_back(n);
  }
  std::set<std::string> starts;
  for (const auto& key : group_order) {
    auto ids = groups[key];
    std::stable_sort(ids.begin(), ids.end(), [&](const std::string& a, const std::string& b) {
      return chain_order(plan.cases[by_id[a].front()].scene) < chain_order(plan.cases[by_id[b].front()].scene);
    });
    std::string start_id, start_dir;
    if (plan.chain.start == "fixed") {
      if (const auto it = fixed.find(key); it != fixed.end()) {
        start_id = plan.cases[it->second].id;
        start_dir = plan.cases[it->second].dir;
      } else {
        // The figure does not show its fixed-base case: the chain runs it first anyway.
        const std::size_t n0 = by_id[ids.front()].front();
        ResolvedCase sc = plan.cases[n0];
        Scene id_scene = identity[n0];
        sc.scene.vibration = id_scene.vibration = Scene::VibrationSpec{};
        sc.id = start_id = case_id(id_scene);
        sc.dir = start_dir = plan.root + "/" + plan.tier.name + "/" + sc.id;
        sc.spec.series = "chain-start";
        sc.spec.label = fixed_label(sc.spec.label);
        sc.spec.sets.clear();
        if (starts.insert(sc.id).second) plan.starts.push_back(std::move(sc));
      }
    }
    for (int lane = 0; lane < plan.chain.split && static_cast<std::size_t>(lane) < ids.size(); ++lane) {
      std::vector<std::string> dirs;
      if (!start_dir.empty()) dirs.push_back(start_dir);
      std::string pred_id = start_id, pred_dir = start_dir;
      for (std::size_t k = static_cast<std::size_t>(lane); k < ids.size();
           k += static_cast<std::size_t>(plan.chain.split)) {
        const auto& entries = by_id[ids[k]];
        Scene id_scene = identity[entries.front()];
        Scene scene = plan.cases[entries.front()].scene;
        if (!pred_id.empty()) {
          id_scene.run.from = predecessor_key(pred_id);
          scene.run.from = pred_dir + "/run.h5";
        }
        const std::string id = case_id(id_scene), dir = plan.root + "/" + plan.tier.name + "/" + id;
        for (const std::size_t n : entries) {
          ResolvedCase& c = plan.cases[n];
          c.id = id;
          c.dir = dir;
          c.scene = scene;
          c.predecessor = pred_dir;
        }
        dirs.push_back(dir);
        pred_id = id;
        pred_dir = dir;
      }
      plan.chains.push_back(std::move(dirs));
    }
  }
}

}  // namespace

std::vector<const ResolvedCase*> cases_to_run(const Plan& plan) {
  std::vector<const ResolvedCase*> out;
  std::set<std::string> seen;
  for (const auto* list : {&plan.cases, &plan.starts})
    for (const auto& c : *list)
      if (seen.insert(c.dir).second) out.push_back(&c);
  return out;
}

Plan make_plan(const std::string& manifest_path, const std::string& tiers_path, const std::string& tier,
               const std::string& root, const ChainOptions& chain) {
  Plan plan;
  plan.manifest = load_manifest(manifest_path);
  plan.tier = load_tier(tiers_path, tier);
  plan.root = root;
  // A manifest's tier table must name a tier that exists (a misspelt one would silently do nothing).
  for (const auto& [name, sets] : plan.manifest.tier_sets) {
    try {
      load_tier(tiers_path, name);
    } catch (const SceneError& e) {
      throw SceneError(manifest_path, "tier." + name, e.reason + " in " + tiers_path);
    }
  }
  const auto own = plan.manifest.tier_sets.find(tier);
  const std::vector<std::string> figure_tier_sets =
      own == plan.manifest.tier_sets.end() ? std::vector<std::string>{} : own->second;
  // A study's cases carry their whole setting (the tier chose the study's scale instead).
  if (plan.manifest.has_study)
    plan.manifest.cases =
        cost_study_cases(load_cost_study(manifest_path), tier, manifest_path, tiers_path, plan.manifest.scene);
  std::map<std::string, int> in_series;  // a case's table stem <series>-<k> is the same in every part
  for (auto& spec : plan.manifest.cases) spec.index = ++in_series[spec.series];
  std::vector<Scene> identity;  // each case's scene as its id is computed
  for (const auto& spec : plan.manifest.cases) {
    std::vector<std::string> sets = plan.manifest.has_study ? std::vector<std::string>{} : plan.tier.sets;
    sets.insert(sets.end(), figure_tier_sets.begin(), figure_tier_sets.end());
    sets.insert(sets.end(), spec.sets.begin(), spec.sets.end());
    Scene scene;
    try {
      scene = load_scene(plan.manifest.scene, sets);
    } catch (const SceneError& e) {
      throw SceneError(manifest_path, e.key,
                       "case '" + spec.label + "' of series '" + spec.series + "' (tier " + tier + "): " + e.reason);
    }
    ResolvedCase rc;
    rc.spec = spec;
    const Scene b = base_scene(scene);
    rc.base_id = hash_hex(physics_tag() + "\n" + identity_toml(b));  // as case_id
    plan.bases.emplace(rc.base_id, b);
    // The id names the base by its identity, not by where this root keeps it: the same case planned
    // under two roots is one case, with one id.
    scene.base.file = "bases/" + rc.base_id + ".h5";
    rc.id = case_id(scene);
    identity.push_back(scene);
    scene.base.file = root + "/bases/" + rc.base_id + ".h5";
    rc.scene = scene;
    rc.dir = root + "/" + tier + "/" + rc.id;
    plan.cases.push_back(std::move(rc));
  }
  plan.chain = resolve_chain(chain, plan.manifest.chain, plan.tier.chain);
  if (plan.manifest.has_study) plan.chain = ChainSpec{};  // a study compares cold runs
  if (plan.chain.on()) link_chains(plan, identity);
  return plan;
}

namespace {

// Whether the scene already holds `assignment`: setting it (as --set does) changes nothing.
bool holds(const Scene& scene, const std::string& assignment) {
  try {
    return to_toml(with_override(scene, assignment)) == to_toml(scene);
  } catch (const SceneError& e) {  // an unknown key, or a value of the wrong type
    throw SceneError("--where", e.key, e.reason);
  }
}

void require_assignments(const std::vector<std::string>& where) {
  for (const auto& w : where)
    if (w.find('=') == std::string::npos) throw SceneError("--where", w, "expected key=value, e.g. gravity.angle=23");
}

bool holds_all(const Scene& scene, const std::vector<std::string>& where) {
  return std::all_of(where.begin(), where.end(), [&](const std::string& w) { return holds(scene, w); });
}

}  // namespace

bool has_part(const Plan& plan, const std::vector<std::string>& where) {
  require_assignments(where);
  return where.empty() || std::any_of(plan.cases.begin(), plan.cases.end(),
                                      [&](const ResolvedCase& c) { return holds_all(c.scene, where); });
}

void select_cases(Plan& plan, const std::vector<std::string>& where) {
  if (where.empty()) return;
  require_assignments(where);
  std::vector<ResolvedCase> kept;
  for (const auto& c : plan.cases)
    if (holds_all(c.scene, where)) kept.push_back(c);
  std::string joined;
  for (const auto& w : where) joined += (joined.empty() ? "" : " ") + w;
  if (kept.empty())
    throw SceneError("--where", joined, "no case of " + plan.manifest.path + " at tier " + plan.tier.name + " has it");
  std::set<std::string> dirs, needed_starts;
  for (const auto& c : kept) dirs.insert(c.dir);
  std::set<std::string> start_dirs;
  for (const auto& s : plan.starts) start_dirs.insert(s.dir);
  for (const auto& c : kept) {
    if (c.predecessor.empty() || dirs.count(c.predecessor)) continue;
    if (!start_dirs.count(c.predecessor))
      throw SceneError("--where", joined,
                       "case '" + c.spec.label + "' is a chain link whose predecessor " + c.predecessor +
                           " is not selected: select whole chains (e.g. by gravity.angle)");
    needed_starts.insert(c.predecessor);
  }
  std::vector<ResolvedCase> starts;
  for (auto& s : plan.starts)
    if (needed_starts.count(s.dir)) starts.push_back(std::move(s));
  std::vector<std::vector<std::string>> chains;
  for (auto& chain : plan.chains)
    if (std::any_of(chain.begin(), chain.end(), [&](const std::string& d) { return dirs.count(d) > 0; }))
      chains.push_back(std::move(chain));
  std::map<std::string, Scene> bases;
  for (const auto* list : {&kept, &starts})
    for (const auto& c : *list) bases.emplace(c.base_id, plan.bases.at(c.base_id));
  plan.cases = std::move(kept);
  plan.starts = std::move(starts);
  plan.chains = std::move(chains);
  plan.bases = std::move(bases);
}

void write_case_files(const Plan& plan) {
  for (const ResolvedCase* cp : cases_to_run(plan)) {
    const ResolvedCase& c = *cp;
    // case.toml is the case's identity (a prerequisite of its run); the label is only for people.
    write_if_changed(c.dir + "/case.toml", "# case " + c.id + "\n" + to_toml(c.scene));
    if (!fs::exists(c.dir + "/label.txt"))
      std::ofstream(c.dir + "/label.txt") << plan.manifest.figure << " " << c.spec.label << "\n";
  }
  for (const auto& [id, scene] : plan.bases)
    write_if_changed(plan.root + "/bases/" + id + ".toml", "# bumpy base\n" + to_toml(scene));
}

std::string planned_case_id(const std::string& dir) {
  std::ifstream in(dir + "/case.toml");
  std::string line;
  const std::string prefix = "# case ";
  if (!std::getline(in, line) || line.rfind(prefix, 0) != 0) return "";
  return line.substr(prefix.size());
}

void write_plan(const Plan& plan, const std::string& makefile) {
  write_case_files(plan);
  std::ostringstream mk;
  const std::string var = plan.manifest.figure + "_" + plan.tier.name;
  mk << "# Generated by `vibrochute campaign plan " << plan.manifest.path << " --tier " << plan.tier.name
     << "`: do not edit.\n";
  mk << plan.manifest.figure << "_MANIFEST := " << plan.manifest.path << "\n";
  mk << var << "_RUNS :=";
  for (const auto& c : plan.cases) mk << " \\\n  " << c.dir << "/run.h5";
  mk << "\n";
  // The runs of each series, <figure>_<tier>_<series>_RUNS (`make movie CASE=<series>` finds its run).
  std::map<std::string, std::string> by_series;
  for (const auto& c : plan.cases) by_series[c.spec.series] += " " + c.dir + "/run.h5";
  for (const auto& [series, runs] : by_series) mk << var << "_" << series << "_RUNS :=" << runs << "\n";
  mk << "\n";
  // Recipes are pattern rules in the static campaign makefile; here only prerequisites, which may
  // repeat harmlessly when several figures' fragments are included together.
  // A chain link also waits for its predecessor's run file: a failed link stops only what follows it,
  // and a link whose predecessor is newer is checked again (campaign run-case reruns it if stale).
  for (const ResolvedCase* c : cases_to_run(plan)) {
    mk << c->dir << "/run.h5: " << plan.root << "/bases/" << c->base_id << ".h5";
    if (!c->predecessor.empty()) mk << " " << c->predecessor << "/run.h5";
    mk << "\n";
  }
  write_if_changed(makefile, mk.str());
}

}  // namespace vibrochute
