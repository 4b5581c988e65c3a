#pragma once
// The springs of a run of contacts, by near pair: what the force loop lends itself between calls
// (contact_selection.hpp) and what each member of a team writes for its share (split_forces.hpp).
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "contact/contact_batch.hpp"
#include "core/grains.hpp"

namespace vibrochute {

// The springs of the open contacts while the pair list has lent them (PairList::springs_lent):
// contact k is near pair near[k] (ascending) with spring (hx, hy, hz)[k]; every other pair's spring
// is zero, in the pair list too. The one-thread loop reads the previous call's by a merge and
// writes this call's beside them, then swaps the two: a step moves the contacts' springs, streaming,
// not one cache line of each of hx, hy, hz per contact through the pair list.
struct ContactSprings {
  std::vector<std::uint32_t> near;
  Column hx, hy, hz;
  std::size_t count = 0;

  // Room for n springs (grow_to's headroom: no allocation once warm).
  void grow(std::size_t n) { grow_to(near, n), grow_to(hx, n), grow_to(hy, n), grow_to(hz, n); }
  // Springs [at, at + n) set to near pairs q with springs (sx, sy, sz), n of each.
  void put(std::size_t at, const std::uint32_t* q, const double* sx, const double* sy, const double* sz,
           std::size_t n) {
    const auto to = static_cast<std::ptrdiff_t>(at);
    std::copy_n(q, n, near.begin() + to);
    std::copy_n(sx, n, hx.begin() + to), std::copy_n(sy, n, hy.begin() + to), std::copy_n(sz, n, hz.begin() + to);
  }
};

}  // namespace vibrochute
