#pragma once
// A pair's separation, the one place it is computed: x_i - x_j of candidate p at its periodic
// image, read through raw pointers so the loops that test or gather pairs see no vector bounds.
#include <cstddef>
#include <cstdint>

#include "core/grains.hpp"
#include "neighbor/pair_list.hpp"

namespace vibrochute {

struct Separation {
  double dx, dy, dz, rsq;  // x_i - x_j (periodic image), |.|^2
};

struct PairView {
  const double *x, *y, *z, *rad, *sx, *sy;
  const std::uint32_t *pi, *pj;
  PairView(const Grains& g, const PairList& pl)
      : x(g.x.data()),
        y(g.y.data()),
        z(g.z.data()),
        rad(g.radius.data()),
        sx(pl.sx.data()),
        sy(pl.sy.data()),
        pi(pl.i.data()),
        pj(pl.j.data()) {}
  [[gnu::always_inline]] Separation separation(std::size_t p) const {
    const std::uint32_t i = pi[p], j = pj[p];
    const double dx = x[i] - x[j] + sx[p];
    const double dy = y[i] - y[j] + sy[p];
    const double dz = z[i] - z[j];
    return Separation{dx, dy, dz, dx * dx + dy * dy + dz * dz};
  }
  // R_i + R_j: the pair touches when rsq < radsum^2.
  [[gnu::always_inline]] double radsum(std::size_t p) const { return rad[pi[p]] + rad[pj[p]]; }
};

}  // namespace vibrochute
