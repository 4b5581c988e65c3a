#pragma once
// The accuracy-cost study (campaigns/accuracy-cost.toml, `make fig-cost`): the knobs that trade
// accuracy for time (dt, averaging length, transient cut, neighbour skin) varied one at a time from
// a reference, on a few scenes, plus each fidelity tier's own settings as a point. The manifest's
// [study] table expands into ordinary cases, so the study's runs are cached, resumed, run with
// make -j and sent to a cluster like any figure's; the reduction compares every case with its
// scene's reference in the paper's observables and writes the cost table the figure plots.
#include <string>
#include <vector>

#include "app/reduce.hpp"
#include "campaign/manifest.hpp"

namespace vibrochute {

// One [study.<name>] table: the study at the fidelities it lists.
struct CostStudyScale {
  std::string name;
  std::vector<std::string> fidelities;                       // FIDELITY values that select this scale
  std::string reference_tier;                                // the reference takes that tier's settings ...
  std::vector<std::string> reference;                        // ... or these overrides (exactly one of the two)
  std::vector<std::string> dt, snapshots, start_time, skin;  // knob values (TOML literals)
  std::vector<std::string> tier_points;                      // tiers whose own settings become points of the figure
};

struct CostStudy {
  std::vector<std::pair<std::string, std::vector<std::string>>> scenes;  // name, overrides
  std::vector<CostStudyScale> scales;
};

// Reads the manifest's [study]; throws SceneError(file, key, reason).
CostStudy load_cost_study(const std::string& manifest_path);

// The study's cases at `fidelity` (series "<scene>-<knob>"; knobs reference, dt, snapshots,
// start_time, skin, tier). Knob cases run with the reference's seed + 1 (independent realisations);
// tier points keep the scene's seed (the figures' own cases). A dt case keeps the reference's time between snapshots
// (sampling.interval_steps scaled by dt_ref / dt, which must come out whole). The sets are complete:
// the plan applies no tier under them.
std::vector<CaseSpec> cost_study_cases(const CostStudy& study, const std::string& fidelity,
                                       const std::string& manifest_path, const std::string& tiers_path,
                                       const std::string& scene_path);

// One case against its scene's reference, errors relative to the reference's value (the L2 norm of
// the profile over the bins from z_min to the reference's free surface for v_x(z) and phi(z)).
// `noise` is the statistical error of the difference, sqrt(se^2 + se_ref^2), on the same scale;
// `floor` the reference's own: an error at or below the noise is not resolved by the reference.
struct CostComparison {
  double err = 0, noise = 0, floor = 0;
};
struct CostRow {
  std::string scene, knob, value, label, stem;
  double wall_seconds = 0;
  double cpu_seconds = 0;  // 0: the run file predates the attribute
  CostComparison Q, v_s, vx, phi;
};
CostRow compare_with_reference(const ReducedRun& run, const ReducedRun& reference, double z_min = 1.75);

}  // namespace vibrochute
