#pragma once
// The first pass of a step (initial_integrate<Rotation, true>: the last step's weight and second half
// kick, the first half kick, the drift) taking the last step's contact sums from the one-thread
// loop's rows (packed_forces.hpp) instead of the grains' columns: the rows are read and zeroed, the
// columns, zero since that loop wrote only the rows, end so (the grains short of a vector of eight,
// the base grains, and every grain without AVX-512 go through them: unpacked, then initial_integrate). Where the loop
// left its sums in rows (add_pair_forces' keep_rows), writing them to the columns and reading them back cost a pass.
// The same operations as initial_integrate's on the same numbers, so the same bits
// (tests/physics/deferred_kick_test.cpp runs a step looked at, whose sums are unpacked, against one not).
#include <cstddef>

#include "contact/packed_forces.hpp"
#include "core/grains.hpp"
#include "integrate/velocity_verlet.hpp"

namespace vibrochute {

// Slots [0, g.size()): the flowing grains integrated, every row zeroed. With a watch, returns how many
// flowing grains end further than sqrt(watch->limit_sq) from its positions.
template <bool Rotation>
std::size_t initial_integrate_from_rows(Grains& g, PackedForce* rows, const IntegrationFactors& k, double dt,
                                        const DriftWatch* watch, double gx, double gz);

}  // namespace vibrochute
