#pragma once
// A flowing state of the paper's scene for benchmarks: base poured, grains placed, flow run past
// the falling transient. Cached as a checkpoint under build/bench/ so later runs start at once.
#include <memory>
#include <string>
#include <vector>

#include "sim/simulation.hpp"

namespace vibrochute::bench {

// The paper scene with the overrides, run for `settle` time units (cached). With `ledger` the
// simulation returned keeps the energy ledger from there on (its sums start at zero).
std::unique_ptr<Simulation> flowing_state(const std::string& source_dir, const std::vector<std::string>& sets,
                                          double settle = 20.0, bool ledger = false);

}  // namespace vibrochute::bench
