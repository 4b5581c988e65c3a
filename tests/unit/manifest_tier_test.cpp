// A manifest's `[tier.<name>] set = { ... }` (campaign/manifest.hpp): overrides for a figure's cases
// at one tier only, over the tier's own and under each case's; a tier table naming no tier of
// tiers.toml is refused, naming the manifest and the key.
#include <gtest/gtest.h>

#include <filesystem>

#include "campaign/plan.hpp"
#include "temp_manifest.hpp"

using namespace vibrochute;
namespace fs = std::filesystem;

namespace {

const std::string kTiers = VIBROCHUTE_SOURCE_DIR "/campaigns/tiers.toml";

std::string manifest(const std::string& name, const std::string& body) { return temp_manifest("tier", name, body); }

const char* kBody = R"(
[[series]]
name = "s"
set = { "vibration.amplitude" = 0.1, "vibration.frequency" = 3.0 }
grid = { "gravity.angle" = [23.0, 26.0] }

[[series]]
name = "own"
set = { "vibration.amplitude" = 0.1, "vibration.frequency" = 3.0, "approach.settle" = 20.0 }

[tier.paper]
set = { "approach.dt" = 2e-4, "approach.settle" = 50.0 }
)";

}  // namespace

TEST(ManifestTier, SetsApplyAtTheirTierOnlyAndUnderTheCasesOwn) {
  const std::string path = manifest("tiered", kBody);
  const Plan paper = make_plan(path, kTiers, "paper", "runs", {});
  ASSERT_EQ(paper.cases.size(), 3u);
  for (const auto& c : paper.cases) {
    EXPECT_EQ(c.scene.approach.dt, 2e-4) << c.spec.label;
    EXPECT_EQ(c.scene.run.duration, 3000.0) << "the tier's own sets still apply";
  }
  EXPECT_EQ(paper.cases[0].scene.approach.settle, 50.0);
  EXPECT_EQ(paper.cases[2].scene.approach.settle, 20.0) << "a case's own set wins over the manifest's tier set";
  const Plan quick = make_plan(path, kTiers, "quick", "runs", {});
  for (const auto& c : quick.cases) EXPECT_FALSE(c.scene.approach.on()) << "another tier: " << c.spec.label;
  EXPECT_NE(paper.cases[0].id, make_plan(manifest("plain", R"(
[[series]]
name = "s"
set = { "vibration.amplitude" = 0.1, "vibration.frequency" = 3.0 }
grid = { "gravity.angle" = [23.0, 26.0] }
)"),
                                         kTiers, "paper", "runs", {})
                                   .cases[0]
                                   .id)
      << "the tier's sets are part of the case's identity";
}

TEST(ManifestTier, AMisspeltOrMalformedTierTableIsRefusedNamingTheKey) {
  try {
    make_plan(manifest("misspelt", std::string(kBody) + "\n[tier.papre]\nset = { \"run.dt\" = 4e-5 }\n"), kTiers,
              "paper", "runs", {});
    FAIL() << "a tier table naming no tier was accepted";
  } catch (const SceneError& e) {
    EXPECT_EQ(e.key, "tier.papre");
    EXPECT_NE(std::string(e.what()).find("misspelt"), std::string::npos) << e.what();
  }
  try {
    load_manifest(manifest("badkey", std::string(kBody) + "\n[tier.quick]\nsets = { \"run.dt\" = 4e-5 }\n"));
    FAIL() << "an unknown key of a tier table was accepted";
  } catch (const SceneError& e) {
    EXPECT_EQ(e.key, "tier.quick.sets");
  }
  try {
    load_manifest(manifest("notatable", "[[series]]\nname = \"s\"\n\n[tier]\npaper = 3\n"));
    FAIL() << "a tier entry that is no table was accepted";
  } catch (const SceneError& e) {
    EXPECT_EQ(e.key, "tier.paper");
  }
}
