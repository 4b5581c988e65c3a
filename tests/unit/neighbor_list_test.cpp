// The cell-column Verlet list equals the N^2 oracle (CabanaMD's tstNeighbor idea), across periodic
// edges and at any height; contact history survives rebuilds.
#include "neighbor/neighbor_list.hpp"

#include <gtest/gtest.h>

#include <map>
#include <set>
#include <tuple>

#include "core/rng.hpp"

using namespace vibrochute;

namespace {

Grains random_grains(std::size_t n, std::size_t n_base, const Box& box, double height, std::uint64_t seed) {
  Rng rng(seed);
  Grains g;
  for (std::size_t k = 0; k < n + n_base; ++k)
    g.add(rng.uniform(0, box.length), rng.uniform(0, box.width), rng.uniform(0, height), rng.uniform(0.45, 0.55), 1.0,
          static_cast<std::int64_t>(k));
  g.n_flowing = n;
  return g;
}

std::set<std::tuple<std::uint32_t, std::uint32_t, double, double>> as_set(const PairList& p) {
  std::set<std::tuple<std::uint32_t, std::uint32_t, double, double>> s;
  for (std::size_t k = 0; k < p.size(); ++k) s.insert({p.i[k], p.j[k], p.sx[k], p.sy[k]});
  return s;
}

}  // namespace

TEST(NeighborList, EqualsBruteForceOnRandomConfigurations) {
  const Box box{10, 8};
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    Grains g = random_grains(400, 60, box, 12.0, seed);
    NeighborList nl(box, 1.1, 0.3);
    nl.build(g);
    const auto oracle = brute_force_pairs(g, box, 0.3);
    ASSERT_GT(oracle.size(), 100u);
    EXPECT_EQ(as_set(nl.pairs()), as_set(oracle)) << "seed " << seed;
  }
}

TEST(NeighborList, FindsPairsAcrossPeriodicEdgesAndFarAboveTheBed) {
  const Box box{10, 10};
  Grains g;
  g.add(0.1, 5.0, 100.0, 0.5, 1, 0);  // thrown 100 d high, next to the x edge
  g.add(9.8, 5.0, 100.2, 0.5, 1, 1);  // its periodic neighbour
  g.add(5.0, 0.05, 1e4, 0.5, 1, 2);   // far above everything, at the y edge
  g.add(5.0, 9.9, 1e4 + 0.5, 0.5, 1, 3);
  g.add(5.0, 5.0, -3.0, 0.5, 1, 4);  // below the base
  g.n_flowing = 5;
  NeighborList nl(box, 1.0, 0.3);
  nl.build(g);
  EXPECT_EQ(as_set(nl.pairs()), as_set(brute_force_pairs(g, box, 0.3)));
  EXPECT_EQ(nl.pairs().size(), 2u);
}

TEST(NeighborList, BaseBasePairsAreNeverListed) {
  const Box box{10, 10};
  Grains g = random_grains(10, 200, box, 2.0, 3);
  NeighborList nl(box, 1.1, 0.3);
  nl.build(g);
  for (std::size_t p = 0; p < nl.pairs().size(); ++p)
    EXPECT_FALSE(g.is_base(nl.pairs().i[p]) && g.is_base(nl.pairs().j[p]));
}

TEST(NeighborList, RebuildRuleIsHalfTheSkin) {
  const Box box{10, 10};
  Grains g = random_grains(50, 0, box, 5.0, 4);
  NeighborList nl(box, 1.1, 0.4);
  nl.build(g);
  EXPECT_FALSE(nl.needs_rebuild(g));
  g.z[7] += 0.199;
  EXPECT_FALSE(nl.needs_rebuild(g));
  g.z[7] += 0.002;
  EXPECT_TRUE(nl.needs_rebuild(g));
}

TEST(NeighborList, HistoryIsCarriedByIdAcrossRebuilds) {
  const Box box{10, 10};
  Grains g = random_grains(300, 0, box, 6.0, 5);
  NeighborList nl(box, 1.1, 0.3);
  nl.build(g);
  auto& p = nl.pairs();
  // Give every listed pair a distinct spring, then perturb the positions a little and rebuild.
  std::map<std::pair<std::int64_t, std::int64_t>, double> spring;
  for (std::size_t k = 0; k < p.size(); ++k) {
    p.hx[k] = 1.0 + static_cast<double>(k);
    p.hy[k] = -2.0 * static_cast<double>(k);
    spring[{g.id[p.i[k]], g.id[p.j[k]]}] = p.hx[k];
  }
  for (std::size_t k = 0; k < g.size(); ++k) g.x[k] += 0.01;
  nl.build(g);
  std::size_t found = 0;
  for (std::size_t k = 0; k < nl.pairs().size(); ++k) {
    auto it = spring.find({g.id[nl.pairs().i[k]], g.id[nl.pairs().j[k]]});
    if (it == spring.end()) continue;
    EXPECT_EQ(nl.pairs().hx[k], it->second);
    ++found;
  }
  EXPECT_EQ(found, spring.size());
}
