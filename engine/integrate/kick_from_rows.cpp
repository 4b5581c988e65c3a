#include "integrate/kick_from_rows.hpp"

#include <bit>

#include "core/transpose8.hpp"

namespace vibrochute {
namespace {

using detail::unpack_forces;

template <bool Rotation, bool Watch>
std::size_t integrate(Grains& g, PackedForce* rows, const IntegrationFactors& k, double dt, const DriftWatch& w,
                      double gx, double gz) {
  std::size_t i = 0, beyond = 0;
#if defined(__AVX512F__)
  const std::size_t f = g.n_flowing;
  const __m512d zero = _mm512_setzero_pd(), vdt = _mm512_set1_pd(dt), vgx = _mm512_set1_pd(gx),
                vgz = _mm512_set1_pd(gz), limit = _mm512_set1_pd(w.limit_sq);
  const auto mul = _mm512_mul_pd;
  const auto add = _mm512_add_pd;
  for (; i + 8 <= f; i += 8) {
    __m512d r[8], c[8];  // c: fx, fy, fz, -, tx, ty, tz, - of the eight grains
    for (std::size_t u = 0; u < 8; ++u) r[u] = _mm512_load_pd(rows[i + u].f), _mm512_store_pd(rows[i + u].f, zero);
    detail::transpose8(r, c);
    const __m512d m = _mm512_loadu_pd(g.mass.data() + i), hm = _mm512_loadu_pd(k.half_dt_over_mass.data() + i);
    const __m512d ax = add(c[0], mul(m, vgx)), ay = c[1], az = add(c[2], mul(m, vgz));
    const __m512d ux = add(add(_mm512_loadu_pd(g.vx.data() + i), mul(hm, ax)), mul(hm, ax));
    const __m512d uy = add(add(_mm512_loadu_pd(g.vy.data() + i), mul(hm, ay)), mul(hm, ay));
    const __m512d uz = add(add(_mm512_loadu_pd(g.vz.data() + i), mul(hm, az)), mul(hm, az));
    _mm512_storeu_pd(g.vx.data() + i, ux), _mm512_storeu_pd(g.vy.data() + i, uy), _mm512_storeu_pd(g.vz.data() + i, uz);
    const __m512d px = add(_mm512_loadu_pd(g.x.data() + i), mul(vdt, ux));
    const __m512d py = add(_mm512_loadu_pd(g.y.data() + i), mul(vdt, uy));
    const __m512d pz = add(_mm512_loadu_pd(g.z.data() + i), mul(vdt, uz));
    _mm512_storeu_pd(g.x.data() + i, px), _mm512_storeu_pd(g.y.data() + i, py), _mm512_storeu_pd(g.z.data() + i, pz);
    if constexpr (Rotation) {
      const __m512d hi = _mm512_loadu_pd(k.half_dt_over_inertia.data() + i);
      double* w3[3] = {g.wx.data() + i, g.wy.data() + i, g.wz.data() + i};
      for (int d = 0; d < 3; ++d)
        _mm512_storeu_pd(w3[d], add(add(_mm512_loadu_pd(w3[d]), mul(hi, c[4 + d])), mul(hi, c[4 + d])));
    }
    if constexpr (Watch) {
      const __m512d dx = _mm512_sub_pd(px, _mm512_loadu_pd(w.x0 + i)),
                    dy = _mm512_sub_pd(py, _mm512_loadu_pd(w.y0 + i));
      const __m512d dz = _mm512_sub_pd(pz, _mm512_loadu_pd(w.z0 + i));
      const __m512d d2 = add(add(mul(dx, dx), mul(dy, dy)), mul(dz, dz));
      beyond +=
          static_cast<std::size_t>(std::popcount(static_cast<unsigned>(_mm512_cmp_pd_mask(d2, limit, _CMP_GT_OQ))));
    }
  }
#endif
  // The rest (the last flowing grains short of eight, the base grains; every grain without AVX-512):
  // the rows to the columns, then the columns' own pass.
  unpack_forces(rows, g, i, g.size());
  return beyond + initial_integrate<Rotation, true>(g, k, dt, i, g.size(), Watch ? &w : nullptr, gx, gz);
}

}  // namespace

template <bool Rotation>
std::size_t initial_integrate_from_rows(Grains& g, PackedForce* rows, const IntegrationFactors& k, double dt,
                                        const DriftWatch* watch, double gx, double gz) {
  return watch ? integrate<Rotation, true>(g, rows, k, dt, *watch, gx, gz)
               : integrate<Rotation, false>(g, rows, k, dt, DriftWatch{}, gx, gz);
}

template std::size_t initial_integrate_from_rows<true>(Grains&, PackedForce*, const IntegrationFactors&, double,
                                                       const DriftWatch*, double, double);
template std::size_t initial_integrate_from_rows<false>(Grains&, PackedForce*, const IntegrationFactors&, double,
                                                        const DriftWatch*, double, double);

}  // namespace vibrochute
