// A campaign case's identity (campaign/plan.hpp): what changes a trajectory changes it; the guards
// (they only stop a run) and how a run reports itself do not, so a new guard key or a changed
// threshold reruns no finished case.
#include <gtest/gtest.h>

#include "campaign/plan.hpp"
#include "io/warm_start.hpp"

using namespace vibrochute;

namespace {
Scene paper(const std::vector<std::string>& sets = {}) {
  return load_scene(VIBROCHUTE_SOURCE_DIR "/campaigns/scenes/paper.toml", sets);
}
}  // namespace

TEST(CaseId, GuardKeysAndProgressAreNotPartOfIt) {
  const std::string id = case_id(paper());
  for (const char* set :
       {"guard.max_overlap=0.3", "guard.max_speed=50", "guard.max_height=100", "guard.min_height=-1",
        "guard.max_energy_error=0.5", "guard.max_energy_jump=100", "guard.check_interval=7", "run.progress=off"})
    EXPECT_EQ(case_id(paper({set})), id) << set;
  EXPECT_EQ(case_id(paper({"guard.max_energy_error=1e-3", "guard.max_energy_jump=1", "guard.check_interval=1000"})),
            id);
  // Left out, not reset to defaults: a guard key added later cannot change the text either.
  const std::string text = identity_toml(paper());
  EXPECT_EQ(text.find("[guard]"), std::string::npos) << text;
  EXPECT_EQ(text.find("max_energy"), std::string::npos) << text;
  EXPECT_EQ(text.find("progress"), std::string::npos) << text;
  EXPECT_NE(to_toml(paper()).find("[guard]"), std::string::npos) << "the provenance keeps them";
}

TEST(CaseId, WhatChangesATrajectoryChangesIt) {
  const std::string id = case_id(paper());
  for (const char* set : {"run.dt=4e-5", "run.duration=400", "gravity.angle=23", "contact.kn=1e5", "seed=2",
                          "base.file=runs/bases/x.h5", "sampling.snapshots=400", "run.skin=0.2"})
    EXPECT_NE(case_id(paper({set})), id) << set;
  const std::string vibrated = case_id(paper({"vibration.amplitude=0.1", "vibration.frequency=3"}));
  EXPECT_NE(vibrated, id);
  EXPECT_NE(case_id(paper({"vibration.amplitude=0.2", "vibration.frequency=3"})), vibrated);
}

TEST(CaseId, BaseIdentityIgnoresGuardsToo) {
  // A case's id holds its base's path, runs/bases/<base id>.h5: the base id leaves the guards out too.
  const Plan plan = make_plan(VIBROCHUTE_SOURCE_DIR "/tests/slurm/campaign.toml",
                              VIBROCHUTE_SOURCE_DIR "/campaigns/tiers.toml", "smoke", "unused-root");
  ASSERT_FALSE(plan.cases.empty());
  for (const auto& c : plan.cases) {
    const Scene b = base_scene(c.scene);
    EXPECT_EQ(c.base_id, hash_hex(physics_tag() + "\n" + identity_toml(b)));
    Scene identity = c.scene;
    identity.base.file = "bases/" + c.base_id + ".h5";
    EXPECT_EQ(c.id, case_id(identity));
  }
  EXPECT_EQ(identity_toml(base_scene(paper())), identity_toml(base_scene(paper({"guard.max_overlap=0.3"}))));
  EXPECT_NE(identity_toml(base_scene(paper())), identity_toml(base_scene(paper({"base.seed=2"}))));
}

TEST(CaseId, TheSameCaseUnderTwoRootsHasOneId) {
  // The base's path inside the case depends on the root; the id must not (a cache moved or shared
  // between roots reruns nothing).
  const auto plan_at = [](const std::string& root) {
    return make_plan(VIBROCHUTE_SOURCE_DIR "/tests/slurm/campaign.toml", VIBROCHUTE_SOURCE_DIR "/campaigns/tiers.toml",
                     "smoke", root);
  };
  const Plan a = plan_at("runs"), b = plan_at("/somewhere/else/runs");
  ASSERT_EQ(a.cases.size(), b.cases.size());
  ASSERT_FALSE(a.cases.empty());
  for (std::size_t k = 0; k < a.cases.size(); ++k) {
    EXPECT_EQ(a.cases[k].id, b.cases[k].id) << a.cases[k].spec.label;
    EXPECT_NE(a.cases[k].scene.base.file, b.cases[k].scene.base.file);
  }
}

TEST(CaseId, FramesOffLeaveItAsItWasOnMakeAnotherCase) {
  // Off (the default, frames.interval = 0): the [frames] keys are not in the identity at all, so
  // every scene without frames keeps the id it had before frames existed, whatever frames.start says.
  const std::string id = case_id(paper());
  const std::string text = identity_toml(paper());
  EXPECT_EQ(text.find("frames"), std::string::npos) << text;
  EXPECT_EQ(case_id(paper({"frames.start=5"})), id);
  EXPECT_EQ(case_id(paper({"frames.interval=0", "frames.start=30"})), id);
  // On: the run file holds the frames, so it is another product and another case (a frame-less run
  // must not stand for a case that asks for frames, nor the reverse).
  const std::string with = case_id(paper({"frames.interval=0.05"}));
  EXPECT_NE(with, id);
  EXPECT_NE(case_id(paper({"frames.interval=0.1"})), with);
  EXPECT_NE(case_id(paper({"frames.interval=0.05", "frames.start=10"})), with);
  EXPECT_NE(identity_toml(paper({"frames.interval=0.05"})).find("[frames]"), std::string::npos);
  EXPECT_NE(to_toml(paper()).find("[frames]"), std::string::npos) << "the provenance keeps them";
}

TEST(CaseId, AWarmStartIsIdentifiedByItsPredecessorsIdentityNotItsPath) {
  // run.from is absent from the text until set: every id of a scene without it is what it was.
  EXPECT_EQ(identity_toml(paper()).find("from"), std::string::npos);
  EXPECT_EQ(to_toml(paper()).find("from"), std::string::npos);
  const Scene a = paper({"run.from=runs/a/run.h5"}), b = paper({"run.from=/elsewhere/b.h5"});
  EXPECT_NE(identity_toml(a).find("from = \"runs/a/run.h5\""), std::string::npos);
  EXPECT_EQ(run_identity(a, "0123456789abcdef"), run_identity(b, "0123456789abcdef"));
  EXPECT_NE(run_identity(a, "0123456789abcdef"), run_identity(a, "0123456789abcdee"));
  EXPECT_NE(run_identity(a, "0123456789abcdef"), case_id(paper()));
  EXPECT_EQ(run_identity(paper(), "ignored without run.from"), case_id(paper()));
}
