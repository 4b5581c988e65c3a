// The one-thread force loop's sums in a row a grain (packed_forces.hpp: eight contacts at a time
// with AVX-512) equal accumulate_side's on the grains' columns bit for bit, with and without
// torques, over a ragged count of contacts that share grains (as consecutive contacts of one grain
// do) and terms of zero of either sign; unpacking leaves the rows zero.
#include "contact/packed_forces.hpp"

#include <gtest/gtest.h>

#include <algorithm>

#include "contact/evaluate_contact.hpp"
#include "core/rng.hpp"
#include "random_contacts.hpp"
#include "same_bits.hpp"

using namespace vibrochute;
using vibrochute::test::same_bits;

namespace {

template <class Tangential>
void expect_packed_equals_columns(std::uint64_t seed) {
  Rng rng(seed);
  Grains g;
  for (int k = 0; k < 150; ++k) g.add(0, 0, 0, rng.uniform(0.45, 0.55), 1.0, k);
  g.n_flowing = 120;
  const std::size_t m = 203;  // not a multiple of 8
  ContactBatch b;
  b.reserve(m);
  test::ascending_contacts(rng, b, m, 140);
  for (std::size_t k = 0; k < m; ++k) {
    b.ri[k] = g.radius[b.gi[k]], b.rj[k] = g.radius[b.gj[k]];
    for (Column* c : {&b.fx, &b.fy, &b.fz, &b.lx, &b.ly, &b.lz}) (*c)[k] = rng.uniform(-1e3, 1e3);
    if (k % 17 == 0) b.fx[k] = 0.0, b.ly[k] = -0.0;
  }
  Grains columns = g;
  columns.zero_forces();
  for (std::size_t k = 0; k < m; ++k) {
    detail::accumulate_side<Tangential, true>(columns, b.gi[k], b.fx[k], b.fy[k], b.fz[k], b.lx[k], b.ly[k], b.lz[k]);
    detail::accumulate_side<Tangential, false>(columns, b.gj[k], b.fx[k], b.fy[k], b.fz[k], b.lx[k], b.ly[k], b.lz[k]);
  }
  PackedForces rows(g.size());
  g.zero_forces();
  detail::add_packed<Tangential::needs_rotation>(rows.data(), b, m);
  detail::unpack_forces(rows.data(), g);
  EXPECT_TRUE(same_bits(g.fx, columns.fx));
  EXPECT_TRUE(same_bits(g.fy, columns.fy));
  EXPECT_TRUE(same_bits(g.fz, columns.fz));
  EXPECT_TRUE(same_bits(g.tx, columns.tx));
  EXPECT_TRUE(same_bits(g.ty, columns.ty));
  EXPECT_TRUE(same_bits(g.tz, columns.tz));
  // Torques summed only where the law has them.
  EXPECT_EQ(std::any_of(g.tx.begin(), g.tx.end(), [](double t) { return t != 0.0; }), Tangential::needs_rotation);
  EXPECT_TRUE(std::all_of(rows.begin(), rows.end(), [](const PackedForce& r) {
    return std::all_of(r.f, r.f + 8, [](double v) { return v == 0.0; });
  }));
}

TEST(PackedForces, EqualColumnsBitForBitWithTorques) {
  for (std::uint64_t seed : {1u, 2u, 3u}) expect_packed_equals_columns<HistoryTangential>(seed);
}

TEST(PackedForces, EqualColumnsBitForBitWithoutTorques) { expect_packed_equals_columns<NoTangential>(4); }

}  // namespace
