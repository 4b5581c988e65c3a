#include "campaign/manifest.hpp"

#include <charconv>
#include <filesystem>

#include "campaign/toml_values.hpp"

namespace vibrochute {

toml::table parse_toml_file(const std::string& path) {
  if (!std::filesystem::exists(path)) throw SceneError(path, "", "no such file");
  try {
    return toml::parse_file(path);
  } catch (const toml::parse_error& e) {
    throw SceneError(
        path, "",
        "malformed TOML at line " + std::to_string(e.source().begin.line) + ": " + std::string(e.description()));
  }
}

std::string toml_literal(const toml::node& n, const std::string& file, const std::string& key) {
  if (auto v = n.as_floating_point()) {
    char buf[64];
    auto [end, ec] = std::to_chars(buf, buf + sizeof buf, v->get());
    std::string s(buf, end);
    if (s.find_first_of(".eEni") == std::string::npos) s += ".0";
    return s;
  }
  if (auto v = n.as_integer()) return std::to_string(v->get());
  if (auto v = n.as_string()) return v->get();  // --set takes a bare string
  if (auto v = n.as_boolean()) return v->get() ? "true" : "false";
  throw SceneError(file, key, "values must be numbers or strings");
}

namespace {

struct Column {
  std::string key;
  std::vector<std::string> values;
};

std::vector<Column> columns(const toml::table& t, const std::string& file, const std::string& where) {
  std::vector<Column> out;
  for (auto&& [k, node] : t) {
    const std::string key(k.str());
    const auto* arr = node.as_array();
    if (!arr || arr->empty()) throw SceneError(file, where + "." + key, "must be a non-empty list of values");
    Column c{key, {}};
    for (const auto& v : *arr) c.values.push_back(toml_literal(v, file, where + "." + key));
    out.push_back(std::move(c));
  }
  return out;
}

}  // namespace

Manifest load_manifest(const std::string& path) {
  const auto t = parse_toml_file(path);
  Manifest m;
  m.path = path;
  for (auto&& [k, node] : t) {
    const std::string key(k.str());
    if (key != "figure" && key != "description" && key != "scene" && key != "series" && key != "study" &&
        key != "plot" && key != "notes" && key != "chain" && key != "tier")
      throw SceneError(path, key,
                       "unknown manifest key (figure, description, scene, series, study, plot, notes, chain, tier)");
  }
  if (const auto* tiers = t.get("tier")) {
    if (!tiers->is_table()) throw SceneError(path, "tier", "must be tables, e.g. [tier.paper] set = { ... }");
    for (auto&& [name, node] : *tiers->as_table()) {
      const std::string where = "tier." + std::string(name.str());
      const auto* tt = node.as_table();
      if (!tt) throw SceneError(path, where, "must be a table, e.g. [" + where + "] set = { ... }");
      auto& sets = m.tier_sets[std::string(name.str())];
      for (auto&& [k, v] : *tt) {
        if (k.str() != "set") throw SceneError(path, where + "." + std::string(k.str()), "unknown tier key (set)");
        const auto* set = v.as_table();
        if (!set) throw SceneError(path, where + ".set", "must be a table of key = value overrides");
        for (auto&& [sk, sv] : *set)
          sets.push_back(std::string(sk.str()) + "=" + toml_literal(sv, path, where + ".set"));
      }
    }
  }
  if (const auto* chain = t.get("chain")) m.chain = load_chain_options(*chain, path, "chain");
  m.figure = t["figure"].value_or(std::string());
  if (m.figure.empty()) throw SceneError(path, "figure", "missing: name the figure, e.g. \"fig-4\"");
  m.description = t["description"].value_or(std::string());
  const std::string scene = t["scene"].value_or(std::string());
  if (scene.empty()) throw SceneError(path, "scene", "missing: the scene file the cases override");
  m.scene = (std::filesystem::path(path).parent_path() / scene).lexically_normal().string();
  m.has_study = t.contains("study");  // campaign/cost_study.hpp expands it at plan time
  const auto* series = t["series"].as_array();
  if ((!series || series->empty()) && !m.has_study)
    throw SceneError(path, "series", "missing: at least one [[series]] of cases (or a [study])");
  int index = 0;
  const toml::array none;
  for (const auto& s : series ? *series : none) {
    const auto* st = s.as_table();
    const std::string where = "series[" + std::to_string(index++) + "]";
    if (!st) throw SceneError(path, where, "must be a table ([[series]])");
    for (auto&& [k, node] : *st) {
      const std::string key(k.str());
      if (key != "name" && key != "set" && key != "grid" && key != "zip")
        throw SceneError(path, where + "." + key, "unknown series key (name, set, grid, zip)");
    }
    const std::string name = (*st)["name"].value_or(where);
    std::vector<std::string> constant;
    if (const auto* set = (*st)["set"].as_table())
      for (auto&& [k, node] : *set)
        constant.push_back(std::string(k.str()) + "=" + toml_literal(node, path, where + ".set"));
    // Rows of the zip (parallel lists of equal length) ...
    std::vector<std::vector<std::string>> rows{{}};
    if (const auto* zip = (*st)["zip"].as_table()) {
      const auto cols = columns(*zip, path, where + ".zip");
      const std::size_t n = cols.front().values.size();
      for (const auto& c : cols)
        if (c.values.size() != n) throw SceneError(path, where + ".zip." + c.key, "zip lists must have equal lengths");
      rows.assign(n, {});
      for (std::size_t r = 0; r < n; ++r)
        for (const auto& c : cols) rows[r].push_back(c.key + "=" + c.values[r]);
    }
    // ... times the cartesian product of the grid.
    if (const auto* grid = (*st)["grid"].as_table()) {
      for (const auto& c : columns(*grid, path, where + ".grid")) {
        std::vector<std::vector<std::string>> next;
        for (const auto& row : rows)
          for (const auto& v : c.values) {
            auto r = row;
            r.push_back(c.key + "=" + v);
            next.push_back(std::move(r));
          }
        rows = std::move(next);
      }
    }
    for (const auto& row : rows) {
      CaseSpec cs;
      cs.series = name;
      cs.sets = constant;
      cs.sets.insert(cs.sets.end(), row.begin(), row.end());
      for (const auto& r : row) {
        if (!cs.label.empty()) cs.label.push_back(' ');
        cs.label.append(r);
      }
      if (cs.label.empty()) cs.label = name;
      m.cases.push_back(std::move(cs));
    }
  }
  return m;
}

ChainOptions load_chain_options(const toml::node& node, const std::string& file, const std::string& key) {
  const auto* t = node.as_table();
  if (!t) throw SceneError(file, key, "must be a table, e.g. { start = \"fixed\", split = 2 }");
  ChainOptions c;
  for (auto&& [k, v] : *t) {
    const std::string name(k.str());
    if (name == "start") {
      const auto s = v.value<std::string>();
      if (!s || (*s != "off" && *s != "fixed" && *s != "loose"))
        throw SceneError(file, key + ".start",
                         "must be \"fixed\" (the first link starts from the fixed-base case), "
                         "\"loose\" (from the initial packing) or \"off\" (no chains)");
      c.start = *s;
    } else if (name == "split") {
      const auto n = v.value<std::int64_t>();
      if (!v.is_integer() || !n || *n < 1 || *n > 1000)
        throw SceneError(file, key + ".split", "must be a whole number of sub-chains in [1, 1000]");
      c.split = static_cast<int>(*n);
    } else {
      throw SceneError(file, key + "." + name, "unknown chain key (start, split)");
    }
  }
  return c;
}

Tier load_tier(const std::string& tiers_path, const std::string& name) {
  const auto t = parse_toml_file(tiers_path);
  const auto* tier = t[name].as_table();
  if (!tier) {
    std::string known;
    for (auto&& [k, node] : t) {
      if (!known.empty()) known.append(", ");
      known.append(k.str());
    }
    throw SceneError(tiers_path, name, "no such tier (known: " + known + ")");
  }
  Tier out;
  out.name = name;
  out.description = (*tier)["description"].value_or(std::string());
  if (const auto* set = (*tier)["set"].as_table())
    for (auto&& [k, node] : *set)
      out.sets.push_back(std::string(k.str()) + "=" + toml_literal(node, tiers_path, name + ".set"));
  if (const auto* chain = tier->get("chain")) out.chain = load_chain_options(*chain, tiers_path, name + ".chain");
  return out;
}

}  // namespace vibrochute
