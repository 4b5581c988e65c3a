#pragma once
// An 8 x 8 transpose of doubles in AVX-512 registers: rows of per-grain records (one cache line each)
// to columns of eight grains, or back (packed_forces.cpp, packed_inputs.cpp). Only where AVX-512 is built.
#if defined(__AVX512F__)
#include <immintrin.h>

namespace vibrochute::detail {

// out[u] = column u of the 8 x 8 matrix whose rows are r[0..7].
[[gnu::always_inline]] inline void transpose8(const __m512d* r, __m512d* out) {
  __m512d t[8], u[8];
  for (int q = 0; q < 4; ++q)
    t[2 * q] = _mm512_unpacklo_pd(r[2 * q], r[2 * q + 1]), t[2 * q + 1] = _mm512_unpackhi_pd(r[2 * q], r[2 * q + 1]);
  const __m512i lo = _mm512_setr_epi64(0, 1, 8, 9, 4, 5, 12, 13), hi = _mm512_setr_epi64(2, 3, 10, 11, 6, 7, 14, 15);
  u[0] = _mm512_permutex2var_pd(t[0], lo, t[2]), u[1] = _mm512_permutex2var_pd(t[1], lo, t[3]);
  u[2] = _mm512_permutex2var_pd(t[0], hi, t[2]), u[3] = _mm512_permutex2var_pd(t[1], hi, t[3]);
  u[4] = _mm512_permutex2var_pd(t[4], lo, t[6]), u[5] = _mm512_permutex2var_pd(t[5], lo, t[7]);
  u[6] = _mm512_permutex2var_pd(t[4], hi, t[6]), u[7] = _mm512_permutex2var_pd(t[5], hi, t[7]);
  for (int q = 0; q < 4; ++q)
    out[q] = _mm512_shuffle_f64x2(u[q], u[q + 4], 0x44), out[q + 4] = _mm512_shuffle_f64x2(u[q], u[q + 4], 0xee);
}

}  // namespace vibrochute::detail
#endif
