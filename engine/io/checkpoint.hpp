#pragma once
// A simulation's full dynamical state, enough to continue it bit for bit: every grain (flowing and
// base), the step count, the open contacts' springs by grain id, and the energy ledger's running sums
// when the simulation keeps one (<group>/ledger), and the neighbour list's reference positions
// (<group>/neighbor): the resumed run rebuilds the same list and then rebuilds, and wraps
// positions, on the same schedule as an uninterrupted one, so a checkpoint may be taken at any step.
#include <string>

#include "core/hdf5_file.hpp"
#include "sim/simulation.hpp"

namespace vibrochute {

void write_simulation_state(H5File& f, const std::string& group, const Simulation& sim);
// Restores grains, step and contacts into a simulation built from the same scene (same physics).
// Throws if the state does not match (grain count, ids), or if the simulation keeps a ledger and the
// state holds none; with `ledger` false the ledger is left as it is (its sums start where they are).
void read_simulation_state(const H5File& f, const std::string& group, Simulation& sim, bool ledger = true);

}  // namespace vibrochute
