// The paper's scene end to end: the bumpy base, base kinematics, the flowing layer's contact with
// the base, and bit-for-bit determinism of a run.
#include <gtest/gtest.h>

#include <filesystem>

#include "app/make_simulation.hpp"
#include "app/run.hpp"
#include "core/hdf5_file.hpp"
#include "io/base_file.hpp"
#include "scene/scene.hpp"
#include "setup/bumpy_base.hpp"
#include "setup/initial_packing.hpp"
#include "sim/simulation.hpp"

using namespace vibrochute;

namespace {

Scene paper(const std::vector<std::string>& sets = {}) {
  return load_scene(VIBROCHUTE_SOURCE_DIR "/campaigns/scenes/paper.toml", sets);
}

// One pour of the paper's bed, shared by the tests of this file.
const SettledBed& paper_bed() {
  static const SettledBed bed = pour_bed(paper());
  return bed;
}

BumpyBase paper_base() {
  const Scene s = paper();
  return slice_bed(paper_bed().x, paper_bed().y, paper_bed().z, paper_bed().radius, s.base.slab_thickness, s.base.keep);
}

std::string temp_path(const std::string& name) {
  return (std::filesystem::temp_directory_path() / ("vibrochute_test_" + name)).string();
}

std::string paper_base_file() {
  static const std::string path = [] {
    const std::string p = temp_path("base.h5");
    write_base_file(p, paper_base(), paper(), Provenance{"test", "base"});
    return p;
  }();
  return path;
}

}  // namespace

TEST(BumpyBase, PaperReadingIsTwoDiametersThickFromZeroWithoutOverlaps) {
  const BumpyBase b = paper_base();
  double bottom = 1e9, top = -1e9;
  for (std::size_t k = 0; k < b.size(); ++k) {
    bottom = std::min(bottom, b.z[k] - b.radius[k]);
    top = std::max(top, b.z[k] + b.radius[k]);
  }
  EXPECT_DOUBLE_EQ(bottom, 0.0);  // z = 0 is the plane tangent to the bottoms
  EXPECT_DOUBLE_EQ(top, b.thickness);
  EXPECT_GT(b.thickness, 1.8);
  EXPECT_LE(b.thickness, 2.0 + 1e-12);  // wholly inside a 2 d slab
  // About one random close layer over 100 d^2: between a sparse and a hexagonal layer (115).
  EXPECT_GT(b.size(), 80u);
  EXPECT_LT(b.size(), 140u);
  const Box box{10, 10};
  double closest = 1e9;
  for (std::size_t a = 0; a < b.size(); ++a)
    for (std::size_t c = a + 1; c < b.size(); ++c) {
      double dx = b.x[a] - b.x[c], dy = b.y[a] - b.y[c];
      dx -= box.length * std::round(dx / box.length);
      dy -= box.width * std::round(dy / box.width);
      const double dz = b.z[a] - b.z[c];
      closest = std::min(closest, std::sqrt(dx * dx + dy * dy + dz * dz));
    }
  EXPECT_GT(closest, 1.0 - 1e-3) << "base grains overlap by more than the settled load allows";
  RecordProperty("base_grains", static_cast<int>(b.size()));
}

TEST(BumpyBase, CentreRuleGivesTheThickerBase) {
  const BumpyBase whole = paper_base();
  const BumpyBase centre = slice_bed(paper_bed().x, paper_bed().y, paper_bed().z, 0.5, 2.0, "centre");
  EXPECT_GT(centre.thickness, 2.7);
  EXPECT_GT(centre.size(), 1.6 * whole.size());
}

TEST(BumpyBase, SameSeedSameBaseOtherSeedOther) {
  const Scene s = paper({"base.bed_count=250"});
  const auto a = build_bumpy_base(s), b = build_bumpy_base(s);
  EXPECT_EQ(a.x, b.x);
  EXPECT_EQ(a.z, b.z);
  const auto c = build_bumpy_base(paper({"base.bed_count=250", "base.seed=2"}));
  EXPECT_NE(a.x, c.x);
}

TEST(BaseKinematics, BaseGrainsFollowTheSineExactlyAtEveryStep) {
  const Scene s = paper({"grains.count=200", "vibration.amplitude=0.3", "vibration.frequency=3"});
  Simulation sim = make_simulation(s, paper_base());
  sim.setup();
  const double A = 0.3, w = 2 * M_PI * 3;
  const std::vector<double> x0(sim.grains().x.begin() + 200, sim.grains().x.end());
  for (int k = 0; k < 3000; ++k) {
    sim.step();
    const Grains& g = sim.grains();
    const double t = sim.time();
    for (std::size_t b = g.n_flowing; b < g.size(); ++b) {
      ASSERT_EQ(g.z[b], g.z_rest[b] + A * std::sin(w * t)) << "step " << k;
      ASSERT_EQ(g.vz[b], A * w * std::cos(w * t)) << "step " << k;
      ASSERT_EQ(g.x[b], x0[b - g.n_flowing]);
      ASSERT_EQ(g.vx[b], 0.0);
    }
  }
}

// The paper's Fig. 3: the flowing grains' profile starts in the bin [1.5, 2.0) centred at 1.75 d, on a
// base 2 d thick. Counted over 20 snapshots of the flow: the bin [1.5, 2.0) holds tens of centres
// (measured 48.5 per snapshot); below it only the few grains lodged in pockets of the base (4.0 per
// snapshot in [1.0, 1.5), none below 1.44 d). A base 0.25 d thinner puts tens of centres a bin lower,
// one 0.5 d thicker empties the 1.75 d bin.
TEST(FlowOnBase, LowestFlowingGrainsSitInTheBinCentredAt1p75) {
  const Scene s = paper();
  Simulation sim = make_simulation(s, paper_base());
  sim.setup();
  sim.run(static_cast<std::int64_t>(10.0 / s.run.dt));  // the column has fallen onto the base
  const int snapshots = 20;
  double lowest = 1e9, below = 0, pocket = 0, first = 0;  // centres in z < 1, [1, 1.5), [1.5, 2)
  for (int sample = 0; sample < snapshots; ++sample) {
    sim.run(1000);
    const Grains& g = sim.grains();
    for (std::size_t k = 0; k < g.n_flowing; ++k) {
      const double z = g.z[k];
      lowest = std::min(lowest, z);
      if (z < 1.0)
        below += 1;
      else if (z < 1.5)
        pocket += 1;
      else if (z < 2.0)
        first += 1;
    }
  }
  below /= snapshots, pocket /= snapshots, first /= snapshots;
  std::printf("flowing centres per snapshot: %.2f below 1 d, %.2f in [1, 1.5), %.2f in [1.5, 2); lowest %.4f d\n",
              below, pocket, first, lowest);
  EXPECT_EQ(below, 0.0) << "a flowing grain sank into the base";
  EXPECT_GE(lowest, 1.25) << "a flowing grain sank into the base";
  EXPECT_LT(pocket, 10.0) << "the bin [1, 1.5) below the 1.75 d bin fills: the base is too thin or too low";
  EXPECT_GT(first, 30.0) << "the bin [1.5, 2.0) centred at 1.75 d is not the profile's first: the base is too thick";
  RecordProperty("lowest_flowing_centre", std::to_string(lowest));
}

TEST(Determinism, SameSceneAndSeedBitForBitOtherSeedDiffers) {
  auto run = [](const std::string& name, const std::string& seed) {
    const std::string out = temp_path(name);
    const Scene s = paper({"base.file=" + paper_base_file(), "grains.count=300", "run.duration=1.0", "run.progress=off",
                           "seed=" + seed, "vibration.amplitude=0.2", "vibration.frequency=2"});
    run_scene(s, RunOptions{out, "test"});
    auto f = H5File::open(out);
    auto v = f.read_doubles("/final/position");
    auto u = f.read_doubles("/final/velocity");
    v.insert(v.end(), u.begin(), u.end());
    auto ts = f.read_doubles("/timeseries/mean_vx");
    v.insert(v.end(), ts.begin(), ts.end());
    return v;
  };
  const auto a = run("det_a.h5", "5"), b = run("det_b.h5", "5"), c = run("det_c.h5", "6");
  ASSERT_EQ(a.size(), b.size());
  EXPECT_TRUE(a == b) << "same scene and seed must give the same trajectory bit for bit";
  EXPECT_FALSE(a == c) << "a different seed must give a different trajectory";
}
