#include "contact/packed_inputs.hpp"

#include "core/transpose8.hpp"

namespace vibrochute {

void pack_inputs(const Grains& g, PackedInputs& out) {
  const std::size_t n = g.size();
  out.resize(n);
  const double *vx = g.vx.data(), *vy = g.vy.data(), *vz = g.vz.data(), *r = g.radius.data();
  const double *wx = g.wx.data(), *wy = g.wy.data(), *wz = g.wz.data(), *m = g.pair_inv_mass.data();
  PackedInput* __restrict p = out.data();
  std::size_t q = 0;
#if defined(__AVX512F__)
  for (; q + 8 <= n; q += 8) {
    const __m512d c[8] = {_mm512_loadu_pd(vx + q), _mm512_loadu_pd(vy + q), _mm512_loadu_pd(vz + q),
                          _mm512_loadu_pd(r + q),  _mm512_loadu_pd(wx + q), _mm512_loadu_pd(wy + q),
                          _mm512_loadu_pd(wz + q), _mm512_loadu_pd(m + q)};
    __m512d rows[8];
    detail::transpose8(c, rows);
    for (std::size_t u = 0; u < 8; ++u) _mm512_store_pd(p[q + u].v, rows[u]);
  }
#endif
  for (; q < n; ++q) p[q] = PackedInput{{vx[q], vy[q], vz[q], r[q], wx[q], wy[q], wz[q], m[q]}};
}

namespace detail {

void gather_packed_inputs(const PackedInput* __restrict p, ContactBatch& b, std::size_t begin, std::size_t end) {
  const BatchView v(b);
  std::size_t k = begin;
#if defined(__AVX512F__)
  for (; k + 8 <= end; k += 8) {
    __m512d ri[8], rj[8], a[8], c[8];  // a: the i records' columns, c: the j records'
    for (std::size_t u = 0; u < 8; ++u)
      ri[u] = _mm512_load_pd(p[v.gi[k + u]].v), rj[u] = _mm512_load_pd(p[v.gj[k + u]].v);
    transpose8(ri, a);
    transpose8(rj, c);
    _mm512_storeu_pd(v.ri + k, a[3]), _mm512_storeu_pd(v.rj + k, c[3]);
    _mm512_storeu_pd(v.vrx + k, _mm512_sub_pd(a[0], c[0]));
    _mm512_storeu_pd(v.vry + k, _mm512_sub_pd(a[1], c[1]));
    _mm512_storeu_pd(v.vrz + k, _mm512_sub_pd(a[2], c[2]));
    // R_i w_i + R_j w_j: two products, then their sum (no fused multiply-add, as the scalar code).
    for (int d = 0; d < 3; ++d) {
      double* ws = d == 0 ? v.wsx : d == 1 ? v.wsy : v.wsz;
      _mm512_storeu_pd(ws + k, _mm512_add_pd(_mm512_mul_pd(a[3], a[4 + d]), _mm512_mul_pd(c[3], c[4 + d])));
    }
    _mm512_storeu_pd(v.pimi + k, a[7]), _mm512_storeu_pd(v.pimj + k, c[7]);
  }
#endif
  for (; k < end; ++k) {
    const double *qi = p[v.gi[k]].v, *qj = p[v.gj[k]].v;
    const double ri = qi[3], rj = qj[3];
    v.ri[k] = ri, v.rj[k] = rj;
    v.vrx[k] = qi[0] - qj[0], v.vry[k] = qi[1] - qj[1], v.vrz[k] = qi[2] - qj[2];
    v.wsx[k] = ri * qi[4] + rj * qj[4], v.wsy[k] = ri * qi[5] + rj * qj[5], v.wsz[k] = ri * qi[6] + rj * qj[6];
    v.pimi[k] = qi[7], v.pimj[k] = qj[7];
  }
}

}  // namespace detail
}  // namespace vibrochute
