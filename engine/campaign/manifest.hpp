#pragma once
// A figure's campaign manifest (campaigns/<fig>.toml): the cases it needs, as overrides of a scene,
// written as grids (cartesian products), zips (parallel lists) and constant sets; and the fidelity
// tiers (campaigns/tiers.toml), each a set of overrides applied under every case's own.
#include <toml++/toml.h>

#include <map>
#include <string>
#include <vector>

#include "scene/scene.hpp"

namespace vibrochute {

struct CaseSpec {
  std::string series;             // the [[series]] name
  std::vector<std::string> sets;  // "key=value" overrides, TOML literals
  std::string label;              // human-readable, e.g. "gravity.angle=23 vibration.frequency=3"
  int index = 0;                  // 1-based place in its series (the plan numbers it), kept by a part's --where
  // Cases of a [study] only (campaign/cost_study.hpp): which scene, which knob, which value.
  std::string study_scene, study_knob, study_value;
};

// Chains (campaign/plan.hpp): whether and how a figure's vibrated cases run one from another's
// final state. Unset fields (empty, 0) leave the choice to the next level: the command line over the
// manifest over the tier; unset everywhere: off, split 1.
struct ChainOptions {
  std::string start;  // off | fixed (first link from the fixed-base case) | loose (from the initial packing)
  int split = 0;      // sub-chains per chain, interleaved in S (>= 1)
};

struct Manifest {
  std::string path;    // the manifest file
  std::string figure;  // e.g. "fig-4"
  std::string description;
  std::string scene;  // scene file, resolved against the manifest's folder
  std::vector<CaseSpec> cases;
  bool has_study = false;  // a [study] table: its cases depend on the tier (campaign/cost_study.hpp)
  ChainOptions chain;      // `chain = { start = ..., split = ... }`
  // `[tier.<name>] set = { ... }`: overrides for this figure's cases at that tier only, applied over
  // the tier's and under each case's own (e.g. fig-8's coarse-dt approach at the paper tier).
  std::map<std::string, std::vector<std::string>> tier_sets;
};

struct Tier {
  std::string name, description;
  std::vector<std::string> sets;
  ChainOptions chain;  // `chain = { start = ..., split = ... }`
};

// Reads a `chain = { start = "fixed" | "loose" | "off", split = N }` table; throws SceneError naming
// the file and key.
ChainOptions load_chain_options(const toml::node& node, const std::string& file, const std::string& key);

// Throws SceneError(file, key, reason) on a malformed manifest.
Manifest load_manifest(const std::string& path);
Tier load_tier(const std::string& tiers_path, const std::string& name);

}  // namespace vibrochute
