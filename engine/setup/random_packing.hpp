#pragma once
// Random sequential placement of spheres without overlap in a periodic column.
#include <vector>

#include "core/box.hpp"
#include "core/rng.hpp"

namespace vibrochute {

struct Placement {
  std::vector<double> x, y, z;
};

// Places spheres of the given diameters, in order, uniformly at random in [0,L) x [0,W) with
// centres in [z_lo + r, z_hi - r], none overlapping another. Returns false if a sphere found no
// room after max_tries attempts (the column is too full for random placement).
bool place_randomly(const std::vector<double>& diameters, const Box& box, double z_lo, double z_hi, Rng& rng,
                    Placement& out, int max_tries = 20000);

// Column height that holds spheres of these diameters at volume fraction phi over the box area.
double column_height(const std::vector<double>& diameters, const Box& box, double phi);

}  // namespace vibrochute
