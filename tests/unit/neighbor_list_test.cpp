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

// run.reorder = "cells": a renumbering build puts the grains in (column, z) order, flowing before
// base, lists the same pairs as the oracle on the renumbered grains, and carries every spring by
// grain id (negated where the pair's orientation turned); a second build of the same positions
// renumbers nothing.
TEST(NeighborList, RenumberingBuildKeepsEveryGrainAndSpring) {
  const Box box{10, 8};
  Grains g = random_grains(400, 60, box, 10.0, 11);
  NeighborList nl(box, 1.1, 0.3);
  nl.build(g);
  auto& p = nl.pairs();
  std::map<std::pair<std::int64_t, std::int64_t>, std::tuple<double, double, double>> spring;
  for (std::size_t k = 0; k < p.size(); k += 2) {  // every other pair open
    p.hx[k] = 1.0 + static_cast<double>(k), p.hy[k] = -0.5 * static_cast<double>(k), p.hz[k] = 0.25;
    spring[{g.id[p.i[k]], g.id[p.j[k]]}] = {p.hx[k], p.hy[k], p.hz[k]};
  }
  for (std::size_t k = 0; k < g.size(); ++k) g.x[k] += 0.01;
  std::map<std::int64_t, std::tuple<double, double, double, double>> grain;  // id -> x, y, z, radius
  for (std::size_t k = 0; k < g.size(); ++k) grain[g.id[k]] = {box.wrap_x(g.x[k]), g.y[k], g.z[k], g.radius[k]};

  ASSERT_TRUE(nl.build(g, true)) << "random slots are not in column order";
  for (std::size_t k = 0; k < g.size(); ++k) {
    EXPECT_EQ(g.id[k] < 400, k < g.n_flowing) << "a grain changed sides";
    EXPECT_EQ(grain.at(g.id[k]), std::make_tuple(g.x[k], g.y[k], g.z[k], g.radius[k])) << "grain " << g.id[k];
  }
  // (column, z) ascending over the flowing slots; the list's columns: 7 x 5 of >= 1.4 d.
  const auto column_z = [&](std::size_t k) {
    const int cx = std::min(6, static_cast<int>(g.x[k] / box.length * 7));
    const int cy = std::min(4, static_cast<int>(g.y[k] / box.width * 5));
    return std::make_pair(cx + 7 * cy, g.z[k]);
  };
  for (std::size_t k = 1; k < g.n_flowing; ++k) EXPECT_LE(column_z(k - 1), column_z(k)) << "slot " << k;
  EXPECT_EQ(as_set(nl.pairs()), as_set(brute_force_pairs(g, box, 0.3)));
  std::size_t found = 0;
  for (std::size_t k = 0; k < nl.pairs().size(); ++k) {
    const std::int64_t a = g.id[nl.pairs().i[k]], b = g.id[nl.pairs().j[k]];
    const auto h = std::make_tuple(nl.pairs().hx[k], nl.pairs().hy[k], nl.pairs().hz[k]);
    if (auto it = spring.find({a, b}); it != spring.end()) {
      EXPECT_EQ(h, it->second);
      ++found;
    } else if (auto jt = spring.find({b, a}); jt != spring.end()) {
      const auto [x, y, z] = jt->second;
      EXPECT_EQ(h, std::make_tuple(-x, -y, -z));
      ++found;
    } else {
      EXPECT_EQ(h, std::make_tuple(0.0, 0.0, 0.0)) << "a spring appeared";
    }
  }
  EXPECT_EQ(found, spring.size());
  EXPECT_FALSE(nl.build(g, true)) << "the same positions renumbered again";
}
