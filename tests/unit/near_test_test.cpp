// The near list's per-step contact test (select_near: eight pairs at a time with AVX-512, from the
// packed positions) equals its scalar reference (select_near_scalar, through the grains' columns)
// bit for bit: the same contacts in the same order, the same separations, over whole chunks, the
// list to its ragged end and ranges that start inside it, with pairs across the periodic boundary;
// and the full pass's flags of every candidate likewise.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>
#include <stdexcept>
#include <string>

#include "contact/contact_selection.hpp"
#include "core/rng.hpp"
#include "neighbor/neighbor_list.hpp"

using namespace vibrochute;

namespace {

// A dense random packing with overlaps in a 6 d x 6 d periodic box, some base grains below.
Grains dense_grains(std::uint64_t seed) {
  Rng rng(seed);
  Grains g;
  const std::size_t n = 300, n_base = 40;
  for (std::size_t k = 0; k < n + n_base; ++k) {
    const double z = k < n ? rng.uniform(0.5, 5.0) : rng.uniform(-0.5, 0.5);
    g.add(rng.uniform(0, 6), rng.uniform(0, 6), z, rng.uniform(0.45, 0.55), 1.0, static_cast<std::int64_t>(k));
  }
  g.n_flowing = n;
  return g;
}

bool same_bits(const double* a, const double* b, std::size_t n) { return std::memcmp(a, b, n * sizeof(double)) == 0; }

TEST(NearTest, PackedEqualsScalarBitForBit) {
  for (std::uint64_t seed : {1u, 2u, 3u}) {
    Grains g = dense_grains(seed);
    NeighborList list(Box{6, 6}, 1.1, 0.2);
    list.build(g);
    ContactWorkspace ws;
    ws.near.skin = 0.1;
    // A full selection makes the near list.
    ASSERT_TRUE(detail::prepare_selection(g, list.pairs(), ws, 1));
    detail::select_share(g, list.pairs(), ws, true, 0, 1);
    detail::finish_selection(g, list.pairs(), ws, true, 1);
    NearList& nl = ws.near;
    const std::size_t n = nl.pairs.size();
    ASSERT_GT(n, 600u);
    ASSERT_NE(n % 8, 0u) << "the test wants a ragged tail";
    std::size_t across = 0;
    for (std::size_t k = 0; k < n; ++k) {
      const std::uint32_t p = nl.pairs[k];
      // The codes give back the pair list's shifts, bit for bit.
      EXPECT_EQ(std::memcmp(&list.pairs().sx[p], &nl.shift_x[nl.code[k] & 7], sizeof(double)), 0);
      EXPECT_EQ(std::memcmp(&list.pairs().sy[p], &nl.shift_y[nl.code[k] >> 4], sizeof(double)), 0);
      across += (nl.sx(k) != 0.0) + (nl.sy(k) != 0.0);
    }
    ASSERT_GT(across, 20u) << "pairs across the periodic boundary";
    // Move the grains a little (under half the near skin), as steps between remakes do: some pairs
    // close, some part.
    Rng rng(seed + 10);
    for (std::size_t k = 0; k < g.size(); ++k) g.x[k] += rng.uniform(-0.02, 0.02), g.z[k] += rng.uniform(-0.02, 0.02);
    ASSERT_FALSE(detail::prepare_selection(g, list.pairs(), ws, 1)) << "the near list holds: it is tested alone";
    PackedPositions packed;
    pack_positions(g, packed);
    for (const auto& [begin, end] : {std::pair<std::size_t, std::size_t>{0, n}, {0, 512}, {8, 8 + 16}, {16, n}}) {
      std::vector<std::uint32_t> out_p(end - begin + 8), out_s(end - begin + 8);
      ContactBatch bp, bs;
      bp.reserve(end - begin + 8), bs.reserve(end - begin + 8);
      const std::size_t mp = detail::select_near(g, packed.data(), nl, begin, end, out_p.data(), bp);
      const std::size_t ms = detail::select_near_scalar(g, nl, begin, end, out_s.data(), bs);
      ASSERT_EQ(mp, ms) << "seed " << seed << " [" << begin << ", " << end << ")";
      EXPECT_GT(ms, 0u);
      EXPECT_TRUE(std::equal(out_p.begin(), out_p.begin() + static_cast<std::ptrdiff_t>(ms), out_s.begin()));
      EXPECT_TRUE(same_bits(bp.dx.data(), bs.dx.data(), ms));
      EXPECT_TRUE(same_bits(bp.dy.data(), bs.dy.data(), ms));
      EXPECT_TRUE(same_bits(bp.dz.data(), bs.dz.data(), ms));
      EXPECT_TRUE(same_bits(bp.rsq.data(), bs.rsq.data(), ms));
      // Every contact found is one: its near index in range and its separation under contact.
      for (std::size_t c = 0; c < ms; ++c) {
        EXPECT_GE(out_s[c], begin);
        EXPECT_LT(out_s[c], end);
        const double radsum = g.radius[nl.i[out_s[c]]] + g.radius[nl.j[out_s[c]]];
        EXPECT_LT(bs.rsq[c], radsum * radsum);
      }
    }
  }
}

// A full pass (every candidate, at a new pair list or a stale near list) flags each candidate near
// and / or touching: from the packed positions eight at a time the same flags as the scalar pass,
// on one member and on two (the second's share starting inside the list).
TEST(NearTest, PackedFullPassFlagsEqualScalar) {
  for (std::uint64_t seed : {4u, 5u}) {
    Grains g = dense_grains(seed);
    NeighborList list(Box{6, 6}, 1.1, 0.2);
    list.build(g);
    const PairList& pl = list.pairs();
    ASSERT_NE(pl.size() % 8, 0u) << "the test wants a ragged tail";
    PackedPositions packed;
    pack_positions(g, packed);
    for (int members : {1, 2}) {
      ContactWorkspace scalar, vector;
      scalar.near.skin = vector.near.skin = 0.1;
      ASSERT_TRUE(detail::prepare_selection(g, pl, scalar, members));
      ASSERT_TRUE(detail::prepare_selection(g, pl, vector, members));
      for (int t = 0; t < members; ++t) {
        const Range a = detail::select_share(g, pl, scalar, true, t, members);
        const Range b = detail::select_share(g, pl, vector, true, t, members, packed.data());
        EXPECT_EQ(a.begin, b.begin);
        EXPECT_EQ(a.end, b.end);
      }
      const std::size_t padded = (pl.size() + 7) / 8 * 8;
      EXPECT_TRUE(std::equal(scalar.touch.begin(), scalar.touch.begin() + static_cast<std::ptrdiff_t>(padded),
                             vector.touch.begin()));
      const auto flagged = [&](std::uint8_t f) {
        return std::count(vector.touch.begin(), vector.touch.begin() + static_cast<std::ptrdiff_t>(pl.size()), f);
      };
      EXPECT_GT(flagged(detail::kNearFlag), 50) << "near, not touching";
      EXPECT_GT(flagged(detail::kNearFlag | detail::kTouchFlag), 50) << "touching";
      EXPECT_GT(flagged(0), 50) << "neither";
    }
  }
}

// The near list keeps a pair's shift as a code into its axis's 0, +L and -L: a pair list with any
// other shift (none a periodic box makes) is refused, not coded wrong.
TEST(NearTest, AFourthImageShiftIsRefused) {
  Grains g = dense_grains(6);
  PairList pl;
  const auto make = [&pl](bool fourth) {
    pl.clear();  // a new list, as a builder makes one
    pl.add(0, 1, 0.0, 0.0), pl.add(0, 2, 6.0, 0.0), pl.add(1, 2, -6.0, 0.0), pl.add(1, 3, 0.0, 6.0);
    if (fourth) pl.add(2, 3, 12.0, 0.0);
  };
  make(false);
  ContactWorkspace ws;
  ws.near.skin = 0.1;
  ASSERT_TRUE(detail::prepare_selection(g, pl, ws, 1));
  detail::select_share(g, pl, ws, true, 0, 1);
  EXPECT_NO_THROW(detail::finish_selection(g, pl, ws, true, 1));
  make(true);
  ASSERT_TRUE(detail::prepare_selection(g, pl, ws, 1));
  detail::select_share(g, pl, ws, true, 0, 1);
  try {
    detail::finish_selection(g, pl, ws, true, 1);
    ADD_FAILURE() << "a shift of 2 L coded";
  } catch (const std::logic_error& e) {
    EXPECT_NE(std::string(e.what()).find("image shift other than 0, +L and -L"), std::string::npos) << e.what();
  }
}

}  // namespace
