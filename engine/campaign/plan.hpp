#pragma once
// A campaign plan: every case of a manifest resolved at a tier into a full scene with an identity
// (the hash of its resolved parameters and the physics version), a run folder, and the shared
// bumpy base it stands on. A case shared by several figures has one id, so it runs once.
#include <map>
#include <string>
#include <vector>

#include "campaign/manifest.hpp"
#include "scene/scene.hpp"

namespace vibrochute {

// Bumped whenever a change alters trajectories, so that finished runs are not mistaken for current.
inline constexpr const char* kPhysicsVersion = "vibrochute-physics-1";

struct ResolvedCase {
  CaseSpec spec;
  Scene scene;
  std::string id;       // 16 hex digits
  std::string dir;      // runs/<tier>/<id>
  std::string base_id;  // the base it stands on: runs/bases/<base_id>.h5
};

struct Plan {
  Manifest manifest;
  Tier tier;
  std::string root;
  std::vector<ResolvedCase> cases;
  std::map<std::string, Scene> bases;  // base_id -> the scene that builds it
};

// 64-bit FNV-1a of the text, as 16 hex digits.
std::string hash_hex(const std::string& text);
// The identity of a resolved scene: the hash of identity_toml (no [guard] keys, no run.progress).
std::string case_id(const Scene& scene);
// The scene that builds a case's base: only the keys the pour depends on.
Scene base_scene(const Scene& scene);

Plan make_plan(const std::string& manifest_path, const std::string& tiers_path, const std::string& tier,
               const std::string& root = "runs");

// Writes each case's case.toml (and label.txt) and each base's base.toml, only when their text
// changed, so Make does not see churn.
void write_case_files(const Plan& plan);

// The id `campaign plan` wrote into DIR/case.toml ("# case <id>"); empty when it has none.
std::string planned_case_id(const std::string& dir);

// write_case_files, and a Makefile fragment with one rule per run and per base.
void write_plan(const Plan& plan, const std::string& makefile);

}  // namespace vibrochute
