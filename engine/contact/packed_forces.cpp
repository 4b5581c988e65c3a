#include "contact/packed_forces.hpp"

#include <cstdint>

#include "core/transpose8.hpp"

#if defined(__AVX512F__)
#include <immintrin.h>
#define VIBROCHUTE_PACKED_FORCES_AVX512 1
#endif

namespace vibrochute::detail {
namespace {

// One contact's terms, the scalar way (the batch's tail, and every contact without AVX-512).
template <bool Rotation>
[[gnu::always_inline]] inline void add_one(PackedForce* __restrict rows, const ContactBatch& b, std::size_t k) {
  double* __restrict fi = rows[b.gi[k]].f;
  double* __restrict fj = rows[b.gj[k]].f;
  fi[0] += b.fx[k], fi[1] += b.fy[k], fi[2] += b.fz[k];
  if constexpr (Rotation) {
    const double r = b.ri[k];
    fi[4] -= r * b.lx[k], fi[5] -= r * b.ly[k], fi[6] -= r * b.lz[k];
  }
  fj[0] -= b.fx[k], fj[1] -= b.fy[k], fj[2] -= b.fz[k];
  if constexpr (Rotation) {
    const double r = b.rj[k];
    fj[4] -= r * b.lx[k], fj[5] -= r * b.ly[k], fj[6] -= r * b.lz[k];
  }
}

}  // namespace

template <bool Rotation>
void add_packed(PackedForce* __restrict rows, const ContactBatch& b, std::size_t count) {
  std::size_t k = 0;
#ifdef VIBROCHUTE_PACKED_FORCES_AVX512
  const __m512d zero = _mm512_setzero_pd();
  // -v with its sign bit flipped: x + (-y) is x - y exactly, signed zeros too.
  const auto neg = [](__m512d v) {
    return _mm512_castsi512_pd(_mm512_xor_si512(_mm512_castpd_si512(v), _mm512_set1_epi64(INT64_MIN)));
  };
  for (; k + 8 <= count; k += 8) {
    const __m512d fx = _mm512_loadu_pd(b.fx.data() + k), fy = _mm512_loadu_pd(b.fy.data() + k);
    const __m512d fz = _mm512_loadu_pd(b.fz.data() + k);
    const __m512d lx = _mm512_loadu_pd(b.lx.data() + k), ly = _mm512_loadu_pd(b.ly.data() + k);
    const __m512d lz = _mm512_loadu_pd(b.lz.data() + k);
    // Row u of `out`: contact k + u's term on one of its grains, (x, y, z, 0, -R l, 0) with R from radius.
    const auto terms = [&](__m512d x, __m512d y, __m512d z, const double* radius, __m512d* out) {
      __m512d c[8] = {x, y, z, zero, zero, zero, zero, zero};
      if constexpr (Rotation) {
        const __m512d r = _mm512_loadu_pd(radius + k);
        c[4] = neg(_mm512_mul_pd(r, lx)), c[5] = neg(_mm512_mul_pd(r, ly)), c[6] = neg(_mm512_mul_pd(r, lz));
      }
      transpose8(c, out);
    };
    __m512d on_i[8], on_j[8];
    terms(fx, fy, fz, b.ri.data(), on_i);
    terms(neg(fx), neg(fy), neg(fz), b.rj.data(), on_j);
    for (std::size_t u = 0; u < 8; ++u) {
      double* fi = rows[b.gi[k + u]].f;
      _mm512_store_pd(fi, _mm512_add_pd(_mm512_load_pd(fi), on_i[u]));
      double* fj = rows[b.gj[k + u]].f;
      _mm512_store_pd(fj, _mm512_add_pd(_mm512_load_pd(fj), on_j[u]));
    }
  }
#endif
  for (; k < count; ++k) add_one<Rotation>(rows, b, k);
}

template void add_packed<true>(PackedForce*, const ContactBatch&, std::size_t);
template void add_packed<false>(PackedForce*, const ContactBatch&, std::size_t);

void unpack_forces(PackedForce* __restrict rows, Grains& g, std::size_t begin, std::size_t end) {
  double* __restrict fx = g.fx.data(), * __restrict fy = g.fy.data(), * __restrict fz = g.fz.data();
  double* __restrict tx = g.tx.data(), * __restrict ty = g.ty.data(), * __restrict tz = g.tz.data();
  const std::size_t n = end;
  std::size_t q = begin;
#ifdef VIBROCHUTE_PACKED_FORCES_AVX512
  const __m512d zero = _mm512_setzero_pd();
  for (; q + 8 <= n; q += 8) {
    __m512d r[8], c[8];
    for (std::size_t u = 0; u < 8; ++u) r[u] = _mm512_load_pd(rows[q + u].f), _mm512_store_pd(rows[q + u].f, zero);
    transpose8(r, c);
    _mm512_storeu_pd(fx + q, c[0]), _mm512_storeu_pd(fy + q, c[1]), _mm512_storeu_pd(fz + q, c[2]);
    _mm512_storeu_pd(tx + q, c[4]), _mm512_storeu_pd(ty + q, c[5]), _mm512_storeu_pd(tz + q, c[6]);
  }
#endif
  for (; q < n; ++q) {
    double* f = rows[q].f;
    fx[q] = f[0], fy[q] = f[1], fz[q] = f[2], tx[q] = f[4], ty[q] = f[5], tz[q] = f[6];
    for (int u = 0; u < 8; ++u) f[u] = 0.0;
  }
}

}  // namespace vibrochute::detail
