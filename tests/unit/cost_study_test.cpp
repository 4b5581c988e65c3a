// The accuracy-cost study (campaign/cost_study.hpp): the shipped manifest plans at every tier, its
// knobs change exactly one setting of the reference (a dt case keeps the time between snapshots),
// bad studies are refused naming the key, and the comparison's numbers on hand-made profiles.
#include "campaign/cost_study.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>

#include "campaign/plan.hpp"

using namespace vibrochute;
namespace fs = std::filesystem;

namespace {

const std::string kTiers = VIBROCHUTE_SOURCE_DIR "/campaigns/tiers.toml";
const std::string kManifest = VIBROCHUTE_SOURCE_DIR "/campaigns/accuracy-cost.toml";

std::string refusal(const std::function<void()>& f) {
  try {
    f();
  } catch (const SceneError& e) {
    return e.what();
  }
  return "";
}

// A manifest in a temporary folder next to a copy of the paper scene.
std::string write_manifest(const std::string& name, const std::string& study) {
  const fs::path dir = fs::temp_directory_path() / "vibrochute_cost_study_test";
  fs::create_directories(dir / "scenes");
  fs::copy_file(VIBROCHUTE_SOURCE_DIR "/campaigns/scenes/paper.toml", dir / "scenes/paper.toml",
                fs::copy_options::overwrite_existing);
  const auto path = (dir / name).string();
  std::ofstream(path) << "figure = \"fig-cost\"\nscene = \"scenes/paper.toml\"\n" << study;
  return path;
}

const char* kScenes = "[study]\nscenes = [ { name = \"fixed\", set = { \"gravity.angle\" = 26.0 } } ]\n";

const ResolvedCase& find(const Plan& p, const std::string& knob, const std::string& value = "") {
  for (const auto& c : p.cases)
    if (c.spec.study_knob == knob && c.spec.study_value == value) return c;
  throw std::runtime_error("no case " + knob + "=" + value);
}

}  // namespace

TEST(CostStudy, ShippedManifestPlansAtEveryTier) {
  const fs::path root = fs::temp_directory_path() / "vibrochute_cost_study_runs";
  for (const char* tier : {"smoke", "quick", "paper"}) {
    const Plan p = make_plan(kManifest, kTiers, tier, root.string());
    std::map<std::string, int> per_scene;
    for (const auto& c : p.cases) ++per_scene[c.spec.study_scene];
    EXPECT_EQ(per_scene.size(), 2u) << tier;
    EXPECT_EQ(per_scene["fixed"], per_scene["vibrated"]) << tier;
  }
  // quick and paper serve the same full study against the paper tier.
  const Plan quick = make_plan(kManifest, kTiers, "quick", root.string());
  const Plan paper = make_plan(kManifest, kTiers, "paper", root.string());
  ASSERT_EQ(quick.cases.size(), paper.cases.size());
  for (std::size_t k = 0; k < quick.cases.size(); ++k) EXPECT_EQ(quick.cases[k].id, paper.cases[k].id);
  const Scene& ref = find(paper, "reference").scene;
  EXPECT_EQ(ref.sampling.snapshots, 4000);
  EXPECT_EQ(ref.steady.mode, "detect");
  EXPECT_DOUBLE_EQ(ref.run.dt, 5e-5);
}

TEST(CostStudy, EachKnobChangesOneSetting) {
  const Plan p = make_plan(kManifest, kTiers, "quick", "runs");
  const Scene& ref = find(p, "reference").scene;
  const Scene& dt = find(p, "dt", "1e-04").scene;
  EXPECT_DOUBLE_EQ(dt.run.dt, 1e-4);
  EXPECT_EQ(dt.sampling.interval_steps, 250);  // 500 steps of 5e-5: the same 0.025 between snapshots
  EXPECT_EQ(dt.sampling.snapshots, ref.sampling.snapshots);
  EXPECT_EQ(dt.seed, ref.seed + 1);  // an independent realisation of the same flow
  EXPECT_EQ(find(p, "tier", "quick").scene.seed, ref.seed);
  const Scene& cut = find(p, "start_time", "30.0").scene;
  EXPECT_EQ(cut.steady.mode, "fixed");
  EXPECT_DOUBLE_EQ(cut.steady.start_time, 30.0);
  EXPECT_DOUBLE_EQ(cut.run.dt, ref.run.dt);
  const Scene& skin = find(p, "skin", "0.15").scene;
  EXPECT_DOUBLE_EQ(skin.run.skin, 0.15);
  // The skin does not change the base a case stands on (the pour is independent of it).
  EXPECT_EQ(find(p, "skin", "0.15").base_id, find(p, "reference").base_id);
  const Scene& avg = find(p, "snapshots", "400").scene;
  EXPECT_EQ(avg.sampling.snapshots, 400);
  EXPECT_EQ(avg.steady.mode, ref.steady.mode);
  // A tier point is that tier's own setting, the same case as a figure's at that tier.
  const Scene& quick = find(p, "tier", "quick").scene;
  EXPECT_DOUBLE_EQ(quick.run.duration, 70.0);
  EXPECT_EQ(quick.sampling.snapshots, 400);
  const Plan fig4 = make_plan(VIBROCHUTE_SOURCE_DIR "/campaigns/fig-4.toml", kTiers, "quick", "runs");
  bool shared = false;
  for (const auto& c : fig4.cases) shared |= c.id == find(p, "tier", "quick").id;
  EXPECT_TRUE(shared) << "the quick tier point should be fig-4's 26 degree case";
}

TEST(CostStudy, RefusesBadStudies) {
  auto plan = [](const std::string& study, const char* tier = "paper") {
    return refusal([&] { make_plan(write_manifest("bad.toml", study), kTiers, tier, "runs"); });
  };
  EXPECT_NE(plan(std::string(kScenes) + "[study.full]\nfidelities = [\"paper\"]\nreference_tier = \"paper\"\n"
                                        "dt = [3.0e-4]\n")
                .find("study.full.dt"),
            std::string::npos);  // 500 x 5e-5 / 3e-4 is not whole
  EXPECT_NE(plan(std::string(kScenes) + "[study.full]\nfidelities = [\"paper\"]\n").find("exactly one of"),
            std::string::npos);
  EXPECT_NE(
      plan(std::string(kScenes) + "[study.full]\nfidelities = [\"paper\"]\nreference_tier = \"paper\"\nwhat = 1\n")
          .find("study.full.what"),
      std::string::npos);
  EXPECT_NE(plan(std::string(kScenes) + "[study.full]\nfidelities = [\"paper\"]\nreference_tier = \"paper\"\n", "smoke")
                .find("no scale serves fidelity 'smoke'"),
            std::string::npos);
  EXPECT_NE(plan(std::string(kScenes) + "[study.a]\nfidelities = [\"paper\"]\nreference_tier = \"paper\"\n"
                                        "[study.b]\nfidelities = [\"paper\"]\nreference_tier = \"quick\"\n")
                .find("also served"),
            std::string::npos);
  EXPECT_NE(
      plan(
          "[study]\nscenes = [ { name = \"a-b\" } ]\n[study.s]\nfidelities = [\"paper\"]\nreference_tier = \"paper\"\n")
          .find("study.scenes[0].name"),
      std::string::npos);
  // A knob value the scene refuses names the case and the key.
  EXPECT_NE(plan(std::string(kScenes) + "[study.full]\nfidelities = [\"paper\"]\nreference_tier = \"paper\"\n"
                                        "skin = [-1.0]\n")
                .find("run.skin"),
            std::string::npos);
}

TEST(CostStudy, ComparisonNumbers) {
  ReducedRun ref, run;
  ref.flow.Q = 100;
  ref.flow.Q_se = 3;
  run.flow.Q = 110;
  run.flow.Q_se = 4;
  ref.flow.slip = 0.5;
  ref.flow.slip_se = 0.01;
  run.flow.slip = 0.45;
  run.flow.slip_se = 0.02;
  ref.flow.H = 3.0;  // bins at 1.25 (below z_min), 1.75, 2.25, 2.75 count; 3.25 is above the surface
  ref.profile.z = run.profile.z = {1.25, 1.75, 2.25, 2.75, 3.25};
  ref.profile.vx = {{9, 1, 2, 2, 9}, {0, 0.1, 0.1, 0.1, 0}};
  run.profile.vx = {{0, 1, 2, 4, 0}, {0, 0.2, 0.2, 0.2, 0}};
  ref.profile.phi = {{0, 0.5, 0.5, 0.5, 0}, {0, 0.01, 0.01, 0.01, 0}};
  run.profile.phi = {{0, 0.5, 0.5, 0.5, 0}, {0, 0.01, 0.01, 0.01, 0}};
  const CostRow r = compare_with_reference(run, ref);
  EXPECT_DOUBLE_EQ(r.Q.err, 0.1);
  EXPECT_DOUBLE_EQ(r.Q.noise, 0.05);
  EXPECT_DOUBLE_EQ(r.Q.floor, 0.03);
  EXPECT_NEAR(r.v_s.err, 0.1, 1e-12);
  EXPECT_NEAR(r.vx.err, 2.0 / 3.0, 1e-12);                    // |(0, 0, 2)| / |(1, 2, 2)|
  EXPECT_NEAR(r.vx.noise, std::sqrt(3 * 0.05) / 3.0, 1e-12);  // sqrt(3 (0.2^2 + 0.1^2)) / 3
  EXPECT_NEAR(r.vx.floor, std::sqrt(3 * 0.01) / 3.0, 1e-12);
  EXPECT_DOUBLE_EQ(r.phi.err, 0.0);
  // A case that lost a bin the reference has is not comparable: NaN, not a small error.
  run.profile.vx.value[2] = std::nan("");
  EXPECT_TRUE(std::isnan(compare_with_reference(run, ref).vx.err));
}
