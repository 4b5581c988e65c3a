#pragma once
// A simulation's full dynamical state, enough to continue it bit for bit: every grain (flowing and
// base), the step count, and the open contacts' springs by grain id. Written only right after a
// neighbour-list rebuild, so that the positions are already wrapped into the box and the resumed
// run rebuilds on the same schedule as an uninterrupted one.
#include <string>

#include "io/hdf5_file.hpp"
#include "sim/simulation.hpp"

namespace vibrochute {

void write_simulation_state(H5File& f, const std::string& group, const Simulation& sim);
// Restores grains, step and contacts into a simulation built from the same scene (same physics).
// Throws if the state does not match (grain count, ids).
void read_simulation_state(const H5File& f, const std::string& group, Simulation& sim);

}  // namespace vibrochute
