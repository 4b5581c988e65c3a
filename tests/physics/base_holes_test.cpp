// The bumpy base holds the flowing grains: its widest vertical hole (setup/base_holes.hpp) against
// closed forms on lattices, the paper's base against its grains, and a tiled base (base.tiles).
#include "setup/base_holes.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "app/make_simulation.hpp"
#include "paper_runs.hpp"

using namespace vibrochute;
using namespace vibrochute::testing;

namespace {

// A lattice of spacings a x b over an n a x n b box, one grain of radius r per site, all at z = r,
// the sites offset from the probes' grid (0.1 d) so that no answer lies on a probe.
BumpyBase lattice(int n, double a, double b, double r, double offset = 0.25) {
  BumpyBase base;
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      base.x.push_back((i + offset) * a), base.y.push_back((j + offset) * b), base.z.push_back(r);
      base.radius.push_back(r);
    }
  return base;
}
BumpyBase square_lattice(int n, double a, double r) { return lattice(n, a, a, r); }

}  // namespace

TEST(BaseHoles, ASquareLatticesHoleIsAtTheCellCentre) {
  const BumpyBase b = square_lattice(10, 1.0, 0.5);
  const BaseHole h = largest_vertical_hole(b, Box{10.0, 10.0});
  EXPECT_NEAR(h.radius, std::sqrt(0.5) - 0.5, 1e-4);
  // The centre of a cell: half a spacing from a site in x and in y.
  EXPECT_NEAR(std::fmod(h.x - 0.25 + 10.0, 1.0), 0.5, 1e-3);
  EXPECT_NEAR(std::fmod(h.y - 0.25 + 10.0, 1.0), 0.5, 1e-3);
}

TEST(BaseHoles, TheWidestHoleIsExactOffTheProbeGrid) {
  // A 1 x 1.3 rectangle lattice offset by 0.287: the widest rod stands at a cell's centre, half the
  // diagonal from its four corners, at coordinates no probe holds.
  const BumpyBase b = lattice(10, 1.0, 1.3, 0.5, 0.287);
  const BaseHole h = largest_vertical_hole(b, Box{10.0, 13.0});
  EXPECT_NEAR(h.radius, 0.5 * std::hypot(1.0, 1.3) - 0.5, 1e-9);
  EXPECT_NEAR(std::fmod(h.x - 0.287 + 10.0, 1.0), 0.5, 1e-6);
  EXPECT_NEAR(std::fmod(h.y - 0.287 * 1.3 + 13.0, 1.3), 0.65, 1e-6);
}

TEST(BaseHoles, AVacancyIsFoundWhereverItIs) {
  BumpyBase b = square_lattice(12, 1.0, 0.5);
  const std::size_t gone = 12 * 7 + 3;  // site (3, 7)
  b.x.erase(b.x.begin() + gone), b.y.erase(b.y.begin() + gone), b.z.erase(b.z.begin() + gone);
  b.radius.erase(b.radius.begin() + gone);
  const BaseHole h = largest_vertical_hole(b, Box{12.0, 12.0});
  EXPECT_NEAR(h.radius, 0.5, 1e-4);  // a spacing to the four neighbours, less their radius
  EXPECT_NEAR(h.x, 3.25, 1e-3);
  EXPECT_NEAR(h.y, 7.25, 1e-3);
}

TEST(BaseHoles, ALeakingBaseIsRefusedNamingTheHoleAndTheKey) {
  Scene s = paper_scene();
  BumpyBase b = square_lattice(10, 1.0, 0.5);
  b.x.erase(b.x.begin() + 55), b.y.erase(b.y.begin() + 55), b.z.erase(b.z.begin() + 55);
  b.radius.erase(b.radius.begin() + 55);
  try {
    require_base_holds_grains(s, b);
    FAIL() << "a base with a 0.5 d hole holds grains of radius 0.45 d";
  } catch (const SceneError& e) {
    EXPECT_EQ(e.key, "base.slab_thickness");
    EXPECT_NE(e.reason.find("hole of radius 0.500 d at x = 5.25, y = 5.25"), std::string::npos) << e.reason;
    EXPECT_NE(e.reason.find("radius 0.450 d"), std::string::npos) << e.reason;
  }
  EXPECT_THROW(make_simulation(s, b), SceneError);  // before any grain is placed
  // The lattice without the vacancy holds them: its widest hole is 0.207 d.
  EXPECT_NO_THROW(require_base_holds_grains(s, square_lattice(10, 1.0, 0.5)));
}

TEST(BaseHoles, ThePapersBaseHoldsItsGrains) {
  const Scene s = paper_scene();
  const BumpyBase b = paper_base(s);
  const BaseHole h = largest_vertical_hole(b, s.box);
  EXPECT_LT(h.radius, 0.45);  // the smallest flowing grain: 0.5 (1 - 0.1) d
  EXPECT_GT(h.radius, 0.30);  // a random slab is not a lattice: its holes are wider than 0.207 d
  EXPECT_NO_THROW(require_base_holds_grains(s, b));
}

TEST(BaseHoles, ATiledBaseRepeatsTheTileAndItsHoles) {
  const Scene one = paper_scene();
  const Scene four = paper_scene({"box.length=20", "box.width=20", "base.tiles=2"});
  const BumpyBase tile = paper_base(one), tiled = build_bumpy_base(four);
  ASSERT_EQ(tiled.size(), 4 * tile.size());
  for (std::size_t k = 0; k < tile.size(); ++k) {  // tile (1, 1): the same grain, shifted by the tile's box
    const std::size_t q = 3 * tile.size() + k;
    EXPECT_EQ(tiled.x[q], tile.x[k] + 10.0);
    EXPECT_EQ(tiled.y[q], tile.y[k] + 10.0);
    EXPECT_EQ(tiled.z[q], tile.z[k]);
  }
  EXPECT_NEAR(largest_vertical_hole(tiled, four.box).radius, largest_vertical_hole(tile, one.box).radius, 1e-4);
  EXPECT_EQ(to_toml(one).find("tiles"), std::string::npos);  // absent unless set: the paper's case ids stay
  EXPECT_NE(to_toml(four).find("tiles = 2"), std::string::npos);
  EXPECT_THROW(paper_scene({"base.tiles=0"}), SceneError);
}
