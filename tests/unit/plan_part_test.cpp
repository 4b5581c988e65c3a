// A part of a figure (campaign/plan.hpp select_cases, `--where`, `make fig-N WHERE=...`): the cases
// whose scene holds each key=value, with the ids, folders and table stems they have in the whole plan;
// refused, naming --where: a malformed or unknown key, a value no case has, a part splitting a chain.
#include <gtest/gtest.h>

#include <set>

#include "campaign/plan.hpp"

using namespace vibrochute;

namespace {

const std::string kTiers = VIBROCHUTE_SOURCE_DIR "/campaigns/tiers.toml";
const std::string kFig8 = VIBROCHUTE_SOURCE_DIR "/campaigns/fig-8.toml";

SceneError refusal(const std::vector<std::string>& where, const ChainOptions& chain = {}) {
  Plan p = make_plan(kFig8, kTiers, "smoke", "runs", chain);
  try {
    select_cases(p, where);
  } catch (const SceneError& e) {
    return e;
  }
  ADD_FAILURE() << "accepted a part";
  return SceneError("", "", "");
}

}  // namespace

TEST(PlanPart, AnAngleKeepsItsCasesWithTheWholePlansIdsAndStems) {
  const Plan whole = make_plan(kFig8, kTiers, "smoke");
  Plan part = whole;
  select_cases(part, {"gravity.angle=23"});
  ASSERT_EQ(whole.cases.size(), 120u);
  ASSERT_EQ(part.cases.size(), 40u);  // the fixed base, 35 sweep cases, 4 extra
  std::set<std::string> ids;
  for (const auto& c : whole.cases) ids.insert(c.id + " " + c.spec.series + "-" + std::to_string(c.spec.index));
  for (const auto& c : part.cases) {
    EXPECT_EQ(c.scene.gravity.angle, 23.0);
    EXPECT_TRUE(ids.count(c.id + " " + c.spec.series + "-" + std::to_string(c.spec.index))) << c.spec.label;
  }
  // The 26° part's fixed base keeps its place in the series: its tables merge with the 23° part's.
  Plan p26 = whole;
  select_cases(p26, {"gravity.angle=26", "vibration.amplitude=0"});
  ASSERT_EQ(p26.cases.size(), 1u);
  EXPECT_EQ(p26.cases[0].spec.series, "fixed");
  EXPECT_EQ(p26.cases[0].spec.index, 2);
  EXPECT_EQ(p26.bases.size(), 1u);
}

TEST(PlanPart, ChainsStayWholeOrTheyAreRefused) {
  Plan p = make_plan(kFig8, kTiers, "smoke", "runs", ChainOptions{"fixed", 1});
  select_cases(p, {"gravity.angle=29"});
  ASSERT_EQ(p.chains.size(), 1u);  // the 29° chain, from its fixed base (a case of the part)
  for (const auto& c : p.cases) EXPECT_EQ(c.scene.gravity.angle, 29.0);
  const SceneError split = refusal({"vibration.frequency=3"}, ChainOptions{"fixed", 1});
  EXPECT_EQ(split.file, "--where");
  EXPECT_NE(std::string(split.what()).find("chain"), std::string::npos) << split.what();
}

TEST(PlanPart, AMalformedUnknownOrUnmatchedSelectionIsRefused) {
  for (const std::vector<std::string>& bad : std::vector<std::vector<std::string>>{
           {"gravity.angle"}, {"gravity.angel=23"}, {"gravity.angle=24"}, {"gravity.angle=23", "gravity.angle=26"}}) {
    const SceneError e = refusal(bad);
    EXPECT_EQ(e.file, "--where") << e.what();
  }
}

// `campaign status` over every figure with a part: the figures without it are skipped (has_part), a
// malformed or unknown key is still refused.
TEST(PlanPart, HasPartSaysWhichFiguresHoldThePart) {
  const Plan fig8 = make_plan(kFig8, kTiers, "smoke");
  const Plan fig1 = make_plan(VIBROCHUTE_SOURCE_DIR "/campaigns/fig-1.toml", kTiers, "smoke");
  EXPECT_TRUE(has_part(fig8, {"gravity.angle=29"}));
  EXPECT_TRUE(has_part(fig1, {}));
  EXPECT_FALSE(has_part(fig1, {"gravity.angle=29"}));  // fig-1 is one case at 26°
  EXPECT_FALSE(has_part(fig8, {"gravity.angle=29", "vibration.amplitude=0.35"}));
  EXPECT_THROW(has_part(fig1, {"gravity.angel=29"}), SceneError);
  EXPECT_THROW(has_part(fig1, {"gravity.angle"}), SceneError);
}
