// The per-step contact test of the near list (contact_selection.hpp: select_near), and its
// reference. With AVX-512 (VL) eight near pairs at a time: each pair's two packed records
// (packed_positions.hpp) subtracted as one vector (their radii added), eight such differences
// transposed into x, y, z vectors, the image shift (from the pair's code) added and |.|^2 compared
// with (R_i + R_j)^2; the pairs in contact are compressed into the output (near index and
// separation) with no branch and no pass of flags.
// Every lane takes the scalar path's operations in its order — (x_i - x_j) + s_x, (dx dx + dy dy) +
// dz dz — so the same bits (tests/unit/near_test_test.cpp compares the two).
#include <bit>
#include <cstring>

#include "contact/contact_selection.hpp"
#include "contact/pair_view.hpp"

#if defined(__AVX512F__) && defined(__AVX512VL__)
#include <immintrin.h>
#define VIBROCHUTE_NEAR_TEST_AVX512 1
#endif

namespace vibrochute::detail {
namespace {

#ifdef VIBROCHUTE_NEAR_TEST_AVX512
// Pairs [k, k + 8) as columns: their separations at their images, |.|^2 and, with Radii, R_i + R_j.
// Each pair's two records subtracted (with Radii, their radii added) as one vector; the eight
// transposed by unpacking and one permute. Lanes at or past `lanes` read record 0; `live` masks them.
// Lanes [0, lanes) of eight, all of them when not a tail.
template <bool Tail>
[[gnu::always_inline]] inline __mmask8 live_lanes(unsigned lanes) {
  return Tail ? static_cast<__mmask8>((1u << lanes) - 1) : static_cast<__mmask8>(0xff);
}
struct EightPairs {
  __m512d dx, dy, dz, rsq, radsum;
  __mmask8 live;
};
// Their image shifts (sx, sy) are given, a lane a pair.
template <bool Tail, bool Radii>
[[gnu::always_inline]] inline EightPairs eight_pairs(const PackedPosition* __restrict p,
                                                     const std::uint32_t* __restrict pi,
                                                     const std::uint32_t* __restrict pj, __m512d sx, __m512d sy,
                                                     std::size_t k, unsigned lanes) {
  __m256d d[8];
  for (unsigned u = 0; u < 8; ++u) {
    std::uint32_t i = 0, j = 0;
    if (!Tail || u < lanes) i = pi[k + u], j = pj[k + u];
    const __m256d a = _mm256_load_pd(&p[i].x), c = _mm256_load_pd(&p[j].x);
    d[u] = Radii ? _mm256_blend_pd(_mm256_sub_pd(a, c), _mm256_add_pd(a, c), 0b1000) : _mm256_sub_pd(a, c);
  }
  // e[u] = pair u's (dx, dy, dz, R) then pair u + 4's.
  __m512d e[4];
  for (int u = 0; u < 4; ++u) e[u] = _mm512_insertf64x4(_mm512_castpd256_pd512(d[u]), d[u + 4], 1);
  const __m512d t0 = _mm512_unpacklo_pd(e[0], e[1]), t1 = _mm512_unpackhi_pd(e[0], e[1]);
  const __m512d t2 = _mm512_unpacklo_pd(e[2], e[3]), t3 = _mm512_unpackhi_pd(e[2], e[3]);
  const __m512i even = _mm512_setr_epi64(0, 1, 8, 9, 4, 5, 12, 13), odd = _mm512_setr_epi64(2, 3, 10, 11, 6, 7, 14, 15);
  EightPairs q;
  q.live = live_lanes<Tail>(lanes);
  q.dx = _mm512_add_pd(_mm512_permutex2var_pd(t0, even, t2), sx);
  q.dy = _mm512_add_pd(_mm512_permutex2var_pd(t1, even, t3), sy);
  q.dz = _mm512_permutex2var_pd(t0, odd, t2);
  q.rsq = _mm512_add_pd(_mm512_add_pd(_mm512_mul_pd(q.dx, q.dx), _mm512_mul_pd(q.dy, q.dy)), _mm512_mul_pd(q.dz, q.dz));
  q.radsum = Radii ? _mm512_permutex2var_pd(t1, odd, t3) : _mm512_setzero_pd();
  return q;
}

// Near pairs [k, k + 8) (lanes at or past `lanes` never count), their contacts written from out[m];
// returns the new m. Their shifts from their codes (NearList) through the axis's table of values,
// in contact below (R_i + R_j)^2 of their packed radii.
template <bool Tail>
[[gnu::always_inline]] inline std::size_t test_eight(const PackedPosition* __restrict p,
                                                     const std::uint32_t* __restrict pi,
                                                     const std::uint32_t* __restrict pj,
                                                     const std::uint8_t* __restrict code, __m512d table_x,
                                                     __m512d table_y, std::size_t k, unsigned lanes, std::size_t m,
                                                     std::uint32_t* __restrict out, const BatchView& b) {
  std::uint64_t bytes = 0;
  std::memcpy(&bytes, code + k, Tail ? lanes : 8);
  const __m512i codes = _mm512_cvtepu8_epi64(_mm_cvtsi64_si128(static_cast<long long>(bytes)));
  const __m512d sx = _mm512_permutexvar_pd(_mm512_and_epi64(codes, _mm512_set1_epi64(7)), table_x);
  const __m512d sy = _mm512_permutexvar_pd(_mm512_srli_epi64(codes, 4), table_y);
  const EightPairs q = eight_pairs<Tail, true>(p, pi, pj, sx, sy, k, lanes);
  const __mmask8 touch = _mm512_mask_cmp_pd_mask(q.live, q.rsq, _mm512_mul_pd(q.radsum, q.radsum), _CMP_LT_OQ);
  const __m256i index =
      _mm256_add_epi32(_mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7), _mm256_set1_epi32(static_cast<int>(k)));
  _mm256_storeu_si256(reinterpret_cast<__m256i*>(out + m), _mm256_maskz_compress_epi32(touch, index));
  _mm512_storeu_pd(b.dx + m, _mm512_maskz_compress_pd(touch, q.dx));
  _mm512_storeu_pd(b.dy + m, _mm512_maskz_compress_pd(touch, q.dy));
  _mm512_storeu_pd(b.dz + m, _mm512_maskz_compress_pd(touch, q.dz));
  _mm512_storeu_pd(b.rsq + m, _mm512_maskz_compress_pd(touch, q.rsq));
  return m + static_cast<std::size_t>(std::popcount(static_cast<unsigned>(touch)));
}

// Per 8-bit mask, its bits spread to the low bit of eight bytes (a flag a candidate).
struct SpreadBits {
  std::uint64_t to_bytes[256] = {};
  constexpr SpreadBits() {
    for (unsigned mask = 0; mask < 256; ++mask)
      for (unsigned b = 0; b < 8; ++b)
        if (mask >> b & 1) to_bytes[mask] |= std::uint64_t{1} << (8 * b);
  }
};
constexpr SpreadBits kSpread;

// Candidates [k, k + 8) of the pair list: flag_all's flags (kNear within R_i + R_j + skin, kTouch
// in contact) into flags[k, k + 8); lanes at or past `lanes` flag nothing.
template <bool Tail>
[[gnu::always_inline]] inline void flag_eight(const PackedPosition* __restrict p, const std::uint32_t* __restrict pi,
                                              const std::uint32_t* __restrict pj, const double* __restrict sx,
                                              const double* __restrict sy, __m512d skin, std::size_t k, unsigned lanes,
                                              std::uint8_t* __restrict flags) {
  const __mmask8 live = live_lanes<Tail>(lanes);
  const EightPairs q = eight_pairs<Tail, true>(p, pi, pj, _mm512_maskz_loadu_pd(live, sx + k),
                                               _mm512_maskz_loadu_pd(live, sy + k), k, lanes);
  const __m512d reach = _mm512_add_pd(q.radsum, skin);
  const auto touch =
      static_cast<unsigned>(_mm512_mask_cmp_pd_mask(q.live, q.rsq, _mm512_mul_pd(q.radsum, q.radsum), _CMP_LT_OQ));
  const auto near =
      static_cast<unsigned>(_mm512_mask_cmp_pd_mask(q.live, q.rsq, _mm512_mul_pd(reach, reach), _CMP_LT_OQ));
  const std::uint64_t bytes = kSpread.to_bytes[touch] * kTouchFlag | kSpread.to_bytes[near] * kNearFlag;
  std::memcpy(flags + k, &bytes, 8);
}
#endif

}  // namespace

bool vector_contact_tests() {
#ifdef VIBROCHUTE_NEAR_TEST_AVX512
  return true;
#else
  return false;
#endif
}

bool flag_candidates(const PackedPosition* p, const PairList& pl, double near_skin, std::size_t begin, std::size_t end,
                     std::uint8_t* flags) {
#ifdef VIBROCHUTE_NEAR_TEST_AVX512
  const std::uint32_t *pi = pl.i.data(), *pj = pl.j.data();
  const double *sx = pl.sx.data(), *sy = pl.sy.data();
  const __m512d skin = _mm512_set1_pd(near_skin);
  std::size_t k = begin;
  for (; k + 8 <= end; k += 8) flag_eight<false>(p, pi, pj, sx, sy, skin, k, 8, flags);
  if (k < end) flag_eight<true>(p, pi, pj, sx, sy, skin, k, static_cast<unsigned>(end - k), flags);
  return true;
#else
  (void)p, (void)pl, (void)near_skin, (void)begin, (void)end, (void)flags;
  return false;
#endif
}

std::size_t select_near(const Grains& g, const PackedPosition* p, NearList& nl, std::size_t begin, std::size_t end,
                        std::uint32_t* out, ContactBatch& batch) {
#ifdef VIBROCHUTE_NEAR_TEST_AVX512
  (void)g;
  const BatchView b(batch);
  const std::uint32_t *pi = nl.i.data(), *pj = nl.j.data();
  const std::uint8_t* code = nl.code.data();
  static_assert(NearList::kShiftValues == 8, "a table of shifts is one vector");
  const __m512d table_x = _mm512_loadu_pd(nl.shift_x.data()), table_y = _mm512_loadu_pd(nl.shift_y.data());
  std::size_t m = 0, k = begin;
  for (; k + 8 <= end; k += 8) m = test_eight<false>(p, pi, pj, code, table_x, table_y, k, 8, m, out, b);
  if (k < end) m = test_eight<true>(p, pi, pj, code, table_x, table_y, k, static_cast<unsigned>(end - k), m, out, b);
  return m;
#else
  (void)p;
  return select_near_scalar(g, nl, begin, end, out, batch);
#endif
}

}  // namespace vibrochute::detail
