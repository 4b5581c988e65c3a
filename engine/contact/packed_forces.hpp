#pragma once
// The one-thread force loop's sums, one cache line a grain: (fx, fy, fz, -, tx, ty, tz, -). Adding
// a contact to its grain is then one vector add to one line, where the grains' columns take six
// read-modify-writes on six lines; with AVX-512 eight contacts' rows are made at once by a transpose
// of the batch's columns. Every grain receives its contacts' terms in the contacts' order, i's
// before j's, each term the scalar path's (f on i, -f on j, -R l on each, negated by the sign bit: x - y is
// x + (-y) exactly in IEEE arithmetic), so the sums are the same bits; unpack_forces then writes them to the grains'
// columns. tests/unit/packed_forces_test.cpp compares both with accumulate_side.
#include <cstddef>
#include <vector>

#include "contact/contact_batch.hpp"
#include "core/cache_aligned.hpp"
#include "core/grains.hpp"

namespace vibrochute {

struct alignas(64) PackedForce {
  double f[8];  // fx, fy, fz, 0, tx, ty, tz, 0
};
using PackedForces = std::vector<PackedForce, CacheAligned<PackedForce>>;

namespace detail {

// Contacts [0, count) of the batch (gi, gj, fx..fz, lx..lz, ri, rj set) added to their grains' rows,
// in order; with Rotation the torques -R_k l too (without, the torque lanes stay as they are).
template <bool Rotation>
void add_packed(PackedForce* forces, const ContactBatch& b, std::size_t count);

// rows[begin, end) (every row without a range) written to the grains' force and torque columns, and
// the rows zeroed for the next call.
void unpack_forces(PackedForce* rows, Grains& g, std::size_t begin, std::size_t end);
inline void unpack_forces(PackedForce* rows, Grains& g) { unpack_forces(rows, g, 0, g.size()); }

}  // namespace detail
}  // namespace vibrochute
