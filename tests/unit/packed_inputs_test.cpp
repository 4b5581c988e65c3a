// The contact gather's grain inputs from the packed records (packed_inputs.hpp: eight contacts at a
// time with AVX-512) equal gather_grain_inputs's from the grains' columns bit for bit, over a
// ragged count of contacts that share grains, a range that starts inside the batch, zeros of either
// sign and a frozen base grain's zero mass term; the batch outside the range is left as it was.
#include "contact/packed_inputs.hpp"

#include <gtest/gtest.h>

#include "contact/evaluate_contact.hpp"
#include "core/rng.hpp"
#include "random_contacts.hpp"
#include "same_bits.hpp"

using namespace vibrochute;
using vibrochute::test::same_bits;

namespace {

TEST(PackedInputs, GatherEqualsTheColumnsBitForBit) {
  for (std::uint64_t seed : {1u, 2u, 3u}) {
    Rng rng(seed);
    Grains g;
    for (int k = 0; k < 150; ++k) g.add(0, 0, 0, rng.uniform(0.45, 0.55), rng.uniform(0.8, 1.2), k);
    g.n_flowing = 130;
    for (std::size_t k = 0; k < g.size(); ++k) {
      for (Column* c : {&g.vx, &g.vy, &g.vz, &g.wx, &g.wy, &g.wz}) (*c)[k] = rng.uniform(-3, 3);
      g.pair_inv_mass[k] = k < g.n_flowing ? 1.0 / g.mass[k] : 0.0;
      if (k % 13 == 0) g.vx[k] = -0.0, g.wy[k] = 0.0;
    }
    const std::size_t m = 211, begin = 5;  // a range not starting at 0, not a multiple of 8 long
    ContactBatch columns;
    columns.reserve(m);
    test::ascending_contacts(rng, columns, m, 139);
    for (std::size_t k = 0; k < m; ++k)
      for (Column* c : {&columns.ri, &columns.vrx, &columns.wsz, &columns.pimj}) (*c)[k] = -7.0;  // outside: kept
    ContactBatch packed = columns;
    detail::gather_grain_inputs(g, columns, begin, m);
    PackedInputs records;
    pack_inputs(g, records);
    ASSERT_EQ(records.size(), g.size());
    detail::gather_packed_inputs(records.data(), packed, begin, m);
    for (const auto c :
         {&ContactBatch::ri, &ContactBatch::rj, &ContactBatch::vrx, &ContactBatch::vry, &ContactBatch::vrz,
          &ContactBatch::wsx, &ContactBatch::wsy, &ContactBatch::wsz, &ContactBatch::pimi, &ContactBatch::pimj})
      EXPECT_TRUE(same_bits(packed.*c, columns.*c)) << "seed " << seed;
    EXPECT_EQ(packed.ri[0], -7.0);
  }
}

}  // namespace
