#pragma once
// What the contact gather reads through a contact's grains (grain_inputs, evaluate_contact.hpp),
// packed per grain in one cache line: (vx, vy, vz, R, wx, wy, wz, 1/m entering m_eff). A contact then
// reads two lines, where the columns cost sixteen scattered loads on up to sixteen lines; with
// AVX-512 eight contacts' records are turned into the batch's columns by a transpose. Packed at
// the start of a force evaluation, after the step's first half kick; the columns stay the state.
#include <cstddef>
#include <vector>

#include "contact/contact_batch.hpp"
#include "core/cache_aligned.hpp"
#include "core/grains.hpp"

namespace vibrochute {

struct alignas(64) PackedInput {
  double v[8];  // vx, vy, vz, R, wx, wy, wz, pair_inv_mass
};
using PackedInputs = std::vector<PackedInput, CacheAligned<PackedInput>>;

void pack_inputs(const Grains& g, PackedInputs& out);

namespace detail {

// The batch's ri, rj, vrx..vrz, wsx..wsz, pimi, pimj of contacts [begin, end) (gi, gj set) from
// the packed records: the values gather_grain_inputs reads from the columns, bit for bit (the same
// operations on the same numbers; tests/unit/packed_inputs_test.cpp).
void gather_packed_inputs(const PackedInput* p, ContactBatch& b, std::size_t begin, std::size_t end);

}  // namespace detail
}  // namespace vibrochute
