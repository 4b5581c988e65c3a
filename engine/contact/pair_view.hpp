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
  PairView(const Grains& g, const PairList& pl) : PairView(g, pl.i.data(), pl.j.data(), pl.sx.data(), pl.sy.data()) {}
  // Pairs held elsewhere in the pair list's form (the near list's copies).
  PairView(const Grains& g, const std::uint32_t* i, const std::uint32_t* j, const double* shift_x,
           const double* shift_y)
      : x(g.x.data()), y(g.y.data()), z(g.z.data()), rad(g.radius.data()), sx(shift_x), sy(shift_y), pi(i), pj(j) {}
  [[gnu::always_inline]] Separation separation(std::size_t p) const { return separation(p, sx[p], sy[p]); }
  // The same with the pair's shifts given (the near list keeps them as codes).
  [[gnu::always_inline]] Separation separation(std::size_t p, double shift_x, double shift_y) const {
    const std::uint32_t i = pi[p], j = pj[p];
    const double dx = x[i] - x[j] + shift_x;
    const double dy = y[i] - y[j] + shift_y;
    const double dz = z[i] - z[j];
    return Separation{dx, dy, dz, dx * dx + dy * dy + dz * dz};
  }
  // R_i + R_j: the pair touches when rsq < radsum^2.
  [[gnu::always_inline]] double radsum(std::size_t p) const { return rad[pi[p]] + rad[pj[p]]; }
};

}  // namespace vibrochute
