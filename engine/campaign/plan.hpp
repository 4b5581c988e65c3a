#pragma once
// A campaign plan: every case of a manifest resolved at a tier into a full scene with an identity
// (the hash of its resolved parameters and the physics version), a run folder, and the shared
// bumpy base it stands on. A case shared by several figures has one id, so it runs once.
#include <map>
#include <string>
#include <vector>

#include "campaign/manifest.hpp"
#include "scene/scene.hpp"
#include "sim/case_id.hpp"  // hash_hex, case_id: a case's identity

namespace vibrochute {

struct ResolvedCase {
  CaseSpec spec;
  Scene scene;
  std::string id;           // 16 hex digits
  std::string dir;          // runs/<tier>/<id>
  std::string base_id;      // the base it stands on: runs/bases/<base_id>.h5
  std::string predecessor;  // chains: the folder of the case whose final state it starts from; empty: none
};

// Chains: each group of a figure's vibrated cases that differ only in (A, f) (the same theta,
// packing, base and every other key) is ordered by S = (A omega)^2 / (g d) (then by Gamma) and each
// case runs from its predecessor's final state (io/warm_start.hpp, scene key run.from), the first
// from the group's fixed-base case (start "fixed") or from its initial packing ("loose"). A group is
// split into `split` sub-chains that take every split-th case in S, so that more cores have work;
// the split is part of each link's identity (its predecessor's), so it is fixed by the tier, the
// manifest or the command line, not by how many jobs run. A link's id holds its predecessor's id:
// the id of a chain holds every link before it.
struct ChainSpec {
  std::string start = "off";  // off | fixed | loose
  int split = 1;
  bool on() const { return start != "off"; }
};

struct Plan {
  Manifest manifest;
  Tier tier;
  std::string root;
  std::vector<ResolvedCase> cases;
  std::map<std::string, Scene> bases;  // base_id -> the scene that builds it
  ChainSpec chain;
  // The fixed-base cases that chains start from and the figure does not show itself.
  std::vector<ResolvedCase> starts;
  // Each sub-chain's case folders in order, its fixed-base start first (start "fixed").
  std::vector<std::vector<std::string>> chains;
};

// Every case the plan runs, once each: the figure's cases, then the chain starts it does not show.
std::vector<const ResolvedCase*> cases_to_run(const Plan& plan);

// The scene that builds a case's base: only the keys the pour depends on.
Scene base_scene(const Scene& scene);

// `chain` (the command line's choice) overrides the manifest's, which overrides the tier's.
Plan make_plan(const std::string& manifest_path, const std::string& tiers_path, const std::string& tier,
               const std::string& root = "runs", const ChainOptions& chain = {});

// Keeps the cases whose scene holds every `key=value` of `where` (scene keys, values read as --set
// reads them): one part of a figure too long for one sitting, e.g. gravity.angle=23. The figure's
// other cases are dropped from its runs and its tables; ids are unchanged, so a part's runs are the
// whole figure's. Refused (SceneError on "--where"): a malformed or unknown key, a value no case has,
// or a part that splits a chain (a kept link whose predecessor is dropped).
void select_cases(Plan& plan, const std::vector<std::string>& where);
// Whether some case holds every `key=value` of `where` (true when empty); refuses a malformed or unknown
// key as select_cases does. `campaign status` over several figures skips those without the part.
bool has_part(const Plan& plan, const std::vector<std::string>& where);

// Writes each case's case.toml (and label.txt) and each base's base.toml, only when their text
// changed, so Make does not see churn.
void write_case_files(const Plan& plan);

// The id `campaign plan` wrote into DIR/case.toml ("# case <id>"); empty when it has none.
std::string planned_case_id(const std::string& dir);

// write_case_files, and a Makefile fragment with one rule per run and per base.
void write_plan(const Plan& plan, const std::string& makefile);

}  // namespace vibrochute
