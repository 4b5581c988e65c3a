#pragma once
// Holes in the bumpy base: the widest vertical rod that misses every base grain. A flowing grain
// whose radius is below the rod's falls straight through the base (seen: a 28 d x 28 d base cut by
// the paper's slab rule had a 0.47 d hole, and a 0.45 d grain left the box through it at t = 7.9).
// The paper's 10 d x 10 d base (seed 1) has at most 0.400 d: its grains (r >= 0.45 d) are held.
#include "core/box.hpp"
#include "scene/scene.hpp"
#include "setup/bumpy_base.hpp"

namespace vibrochute {

struct BaseHole {
  double radius = 0;    // of the widest vertical rod through the base (d)
  double x = 0, y = 0;  // where its axis stands
};

// Over the periodic box: a grid of probes 0.1 d apart, a pattern search from the widest ones, then
// the centre of the circle through the three nearest centres there (exact for equal grains, as a
// base's are). A base with no grain is one hole as wide as the box.
BaseHole largest_vertical_hole(const BumpyBase& base, const Box& box);

// Throws SceneError (base.slab_thickness) when the smallest flowing grain the scene can make,
// d (1 - p) / 2, fits through the base's widest hole.
void require_base_holds_grains(const Scene& scene, const BumpyBase& base);

}  // namespace vibrochute
