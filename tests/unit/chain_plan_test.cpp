// Chains in campaign plans (campaign/plan.hpp): each group of a figure's vibrated cases that differ
// only in (A, f) is ordered by S and split into interleaved sub-chains; each link starts from its
// predecessor's final state, and its id holds its predecessor's, so the cache stays exact.
#include <gtest/gtest.h>

#include <filesystem>
#include <map>
#include <set>

#include "campaign/plan.hpp"
#include "io/warm_start.hpp"
#include "temp_manifest.hpp"

using namespace vibrochute;
namespace fs = std::filesystem;

namespace {

const std::string kTiers = VIBROCHUTE_SOURCE_DIR "/campaigns/tiers.toml";

Plan plan(const std::string& manifest, const std::string& start, int split, const std::string& root = "runs") {
  return make_plan(manifest, kTiers, "smoke", root, ChainOptions{start, split});
}

std::string fig(const char* name) { return std::string(VIBROCHUTE_SOURCE_DIR "/campaigns/") + name + ".toml"; }

double S(const Scene& s) {
  const double aw = s.vibration.amplitude * s.omega();
  return aw * aw / (s.gravity.magnitude * s.grains.diameter);
}

std::map<std::string, const ResolvedCase*> by_dir(const Plan& p) {
  std::map<std::string, const ResolvedCase*> m;
  for (const ResolvedCase* c : cases_to_run(p)) m[c->dir] = c;
  return m;
}

// A manifest of its own (a temporary file next to a copy of the paper scene's path).
std::string manifest(const std::string& name, const std::string& body) { return temp_manifest("chain", name, body); }

}  // namespace

TEST(ChainPlan, EachGroupRunsInOrderOfSInInterleavedSubChains) {
  const Plan p = plan(fig("fig-7"), "fixed", 2);
  const auto cases = by_dir(p);
  // fig-7: theta 23, 26, 29 x A = 0.1 .. 0.5 at f = 3, and one more A = 0.1 case at 23 and 29 deg (at
  // 26 deg it is f = 3 again): 6, 5 and 6 cases, 2 chains each.
  ASSERT_EQ(p.chains.size(), 6u);
  ASSERT_EQ(p.starts.size(), 3u) << "fig-7 shows no fixed-base case: each theta's chain runs one first";
  std::set<std::string> linked;
  for (std::size_t k = 0; k < p.chains.size(); k += 2) {
    const auto& a = p.chains[k];
    const auto& b = p.chains[k + 1];
    ASSERT_EQ(a.front(), b.front()) << "both sub-chains of a theta start from its fixed-base case";
    const Scene& start = cases.at(a.front())->scene;
    EXPECT_FALSE(start.vibrated());
    // Interleaved: the group in order of S is a1 b1 a2 b2 ...
    std::vector<double> order;
    for (std::size_t n = 1; n < std::max(a.size(), b.size()); ++n) {
      for (const auto* chain : {&a, &b}) {
        if (n >= chain->size()) continue;
        const ResolvedCase& c = *cases.at((*chain)[n]);
        EXPECT_EQ(c.scene.gravity.angle, start.gravity.angle);
        EXPECT_TRUE(linked.insert(c.dir).second) << "a case in two chains";
        order.push_back(S(c.scene));
        EXPECT_EQ(c.predecessor, (*chain)[n - 1]);
        EXPECT_EQ(c.scene.run.from, (*chain)[n - 1] + "/run.h5");
      }
    }
    EXPECT_EQ(order.size(), start.gravity.angle == 26.0 ? 5u : 6u);
    EXPECT_TRUE(std::is_sorted(order.begin(), order.end())) << "not in order of S";
  }
  // Every vibrated entry of the figure is a link, and one case shown twice (26 deg, A = 0.1, f = 3 is in
  // both series) has one folder.
  for (const auto& c : p.cases) EXPECT_TRUE(linked.count(c.dir)) << c.spec.label;
  EXPECT_EQ(linked.size(), 17u);
}

TEST(ChainPlan, ALinksIdHoldsItsPredecessorsId) {
  const Plan p = plan(fig("fig-6"), "fixed", 1);
  ASSERT_EQ(p.chains.size(), 1u);
  EXPECT_TRUE(p.starts.empty()) << "fig-6 shows its fixed-base case: the chain starts from it";
  const auto cases = by_dir(p);
  const auto& chain = p.chains.front();
  ASSERT_EQ(chain.size(), 6u);
  for (std::size_t n = 1; n < chain.size(); ++n) {
    const ResolvedCase& c = *cases.at(chain[n]);
    const ResolvedCase& before = *cases.at(chain[n - 1]);
    Scene identity = c.scene;
    identity.base.file = "bases/" + c.base_id + ".h5";
    identity.run.from = predecessor_key(before.id);
    EXPECT_EQ(c.id, case_id(identity));
    EXPECT_EQ(c.dir, "runs/smoke/" + c.id);
  }
  // Unchained, the same cases have other ids: a warm result is never taken for a cold one.
  const Plan cold = plan(fig("fig-6"), "off", 1);
  EXPECT_TRUE(cold.chains.empty());
  std::set<std::string> cold_ids;
  for (const auto& c : cold.cases) {
    cold_ids.insert(c.id);
    EXPECT_TRUE(c.predecessor.empty());
    EXPECT_TRUE(c.scene.run.from.empty());
  }
  for (std::size_t n = 1; n < chain.size(); ++n) EXPECT_FALSE(cold_ids.count(cases.at(chain[n])->id));
  EXPECT_TRUE(cold_ids.count(cases.at(chain[0])->id)) << "the fixed-base case itself is not chained";
  // And with no chain option anywhere the plan is what it always was.
  const Plan plain = make_plan(fig("fig-6"), kTiers, "smoke");
  ASSERT_EQ(plain.cases.size(), cold.cases.size());
  for (std::size_t k = 0; k < plain.cases.size(); ++k) EXPECT_EQ(plain.cases[k].id, cold.cases[k].id);
}

TEST(ChainPlan, FromTheLooseStartTheFirstLinkIsTheColdCase) {
  const Plan cold = plan(fig("fig-6"), "off", 1);
  const Plan p = plan(fig("fig-6"), "loose", 2);
  EXPECT_TRUE(p.starts.empty());
  ASSERT_EQ(p.chains.size(), 2u);
  const auto cases = by_dir(p);
  for (const auto& chain : p.chains) {
    const ResolvedCase& first = *cases.at(chain.front());
    EXPECT_TRUE(first.predecessor.empty());
    EXPECT_TRUE(first.scene.vibrated());
    bool found = false;
    for (const auto& c : cold.cases) found = found || c.id == first.id;
    EXPECT_TRUE(found) << "a first link from the loose start is the cold case, cached as one";
  }
}

TEST(ChainPlan, AChangedLinkChangesItsIdAndThoseAfterItOnly) {
  const auto frequencies = [](const std::string& f3, const std::string& extra = "") {
    return manifest(extra.empty() ? "fig-chain.toml" : "fig-chain-guard.toml",
                    "[[series]]\nname = \"f\"\nset = { \"gravity.angle\" = 26.0, \"vibration.amplitude\" = 0.1" +
                        extra + " }\ngrid = { \"vibration.frequency\" = [1.0, 2.0, " + f3 + ", 4.0] }\n");
  };
  const Plan a = plan(frequencies("3.0"), "loose", 1);
  const Plan b = plan(frequencies("3.5"), "loose", 1);
  ASSERT_EQ(a.chains.size(), 1u);
  ASSERT_EQ(a.chains[0].size(), 4u);
  EXPECT_EQ(a.chains[0][0], b.chains[0][0]);
  EXPECT_EQ(a.chains[0][1], b.chains[0][1]);
  EXPECT_NE(a.chains[0][2], b.chains[0][2]);
  EXPECT_NE(a.chains[0][3], b.chains[0][3]) << "f = 4 follows the changed link: its predecessor changed";
  // Another split is another chain: its links have other predecessors, so other ids.
  const Plan two = plan(frequencies("3.0"), "loose", 2);
  EXPECT_EQ(two.chains.size(), 2u);
  EXPECT_NE(two.chains[0][1], a.chains[0][1]);
  // Guard keys are not part of a case, nor of its chain.
  const Plan guarded = plan(frequencies("3.0", ", \"guard.max_overlap\" = 0.3"), "loose", 1);
  EXPECT_EQ(guarded.chains, a.chains);
}

TEST(ChainPlan, ChainedIdsDoNotDependOnTheRoot) {
  const Plan a = plan(fig("fig-7"), "fixed", 2, "runs"), b = plan(fig("fig-7"), "fixed", 2, "/elsewhere/runs");
  ASSERT_EQ(a.cases.size(), b.cases.size());
  for (std::size_t k = 0; k < a.cases.size(); ++k) {
    EXPECT_EQ(a.cases[k].id, b.cases[k].id);
    EXPECT_EQ(b.cases[k].scene.run.from.rfind("/elsewhere/runs/smoke/", 0), 0u);
  }
}

TEST(ChainPlan, TheManifestAndTheTierChooseAndTheCommandLineOverrides) {
  const std::string m =
      manifest("fig-chain-opt.toml",
               "chain = { start = \"fixed\", split = 3 }\n[[series]]\nname = \"f\"\nset = { "
               "\"vibration.amplitude\" = 0.1 }\ngrid = { \"vibration.frequency\" = [1.0, 2.0, 3.0, 4.0] }\n");
  const Plan p = make_plan(m, kTiers, "smoke");
  EXPECT_EQ(p.chain.start, "fixed");
  EXPECT_EQ(p.chain.split, 3);
  EXPECT_EQ(p.chains.size(), 3u);
  const Plan off = make_plan(m, kTiers, "smoke", "runs", ChainOptions{"off", 0});
  EXPECT_TRUE(off.chains.empty());
  const Plan one = make_plan(m, kTiers, "smoke", "runs", ChainOptions{"", 1});
  EXPECT_EQ(one.chain.start, "fixed");
  EXPECT_EQ(one.chains.size(), 1u);
  for (const char* bad : {"chain = { start = \"warm\" }\n", "chain = { split = 0 }\n", "chain = { lanes = 2 }\n",
                          "chain = \"fixed\"\n"}) {
    const std::string path = manifest("fig-chain-bad.toml", std::string(bad) +
                                                                "[[series]]\nname = \"f\"\nset = { "
                                                                "\"vibration.amplitude\" = 0.1 }\n");
    try {
      make_plan(path, kTiers, "smoke");
      ADD_FAILURE() << "accepted " << bad;
    } catch (const SceneError& e) {
      EXPECT_EQ(e.file, path);
      EXPECT_EQ(e.key.rfind("chain", 0), 0u) << e.what();
    }
  }
}
