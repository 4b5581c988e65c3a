#pragma once
// "The same bits": columns compared byte for byte — by the determinism tests (physics/threads_test.cpp,
// physics/deferred_kick_test.cpp) for every column a step carries to the next, and by the packed-record
// kernels' tests (unit/packed_forces_test.cpp, unit/packed_inputs_test.cpp) against the columns' code.
#include <cstring>
#include <span>

#include "core/grains.hpp"
#include "neighbor/pair_list.hpp"

namespace vibrochute::test {

inline bool same_bits(std::span<const double> a, std::span<const double> b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0;
}

// Positions, velocities, spins, forces and torques.
inline bool same_grain_state(const Grains& a, const Grains& b) {
  for (auto m : {&Grains::x, &Grains::y, &Grains::z, &Grains::vx, &Grains::vy, &Grains::vz, &Grains::wx, &Grains::wy,
                 &Grains::wz, &Grains::fx, &Grains::fy, &Grains::fz, &Grains::tx, &Grains::ty, &Grains::tz})
    if (!same_bits(a.*m, b.*m)) return false;
  return true;
}

// The contacts' springs (both lists' springs at home).
inline bool same_springs(const PairList& a, const PairList& b) {
  return same_bits(a.hx, b.hx) && same_bits(a.hy, b.hy) && same_bits(a.hz, b.hz);
}

}  // namespace vibrochute::test
