// Depth binning, volume fraction and the flow rate on hand-built configurations with known answers.
#include "observe/depth_profile.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "core/rng.hpp"
#include "observe/flow_rate.hpp"

using namespace vibrochute;

namespace {
constexpr double kPi = std::numbers::pi;

// A simple cubic lattice of unit spheres, 10 x 10 per layer, layers at z0, z0 + 1, ...
Grains lattice(int layers, double z0, double d = 1.0) {
  Grains g;
  std::int64_t id = 0;
  for (int l = 0; l < layers; ++l)
    for (int i = 0; i < 10; ++i)
      for (int j = 0; j < 10; ++j) g.add(i + 0.5, j + 0.5, z0 + l, 0.5 * d, 1.0, id++);
  g.n_flowing = g.size();
  return g;
}

ProfileSamples samples_for(double z_top = 20.0, double width = 0.5) {
  ProfileSamples s;
  s.bins = DepthBins(0.0, width, z_top);
  s.area = 100.0;
  return s;
}
}  // namespace

TEST(DepthProfileBins, IndexIsLowerInclusiveAndOutsideIsFlagged) {
  const DepthBins b(0.0, 0.5, 20.0);
  EXPECT_EQ(b.count, 40u);
  EXPECT_EQ(b.index(0.0), 0);
  EXPECT_EQ(b.index(0.4999999), 0);
  EXPECT_EQ(b.index(0.5), 1);  // a centre on a bin edge belongs to the bin above it
  EXPECT_EQ(b.index(1.75), 3);
  EXPECT_DOUBLE_EQ(b.centre(3), 1.75);  // the paper's lowest flowing bin is bin 3
  EXPECT_EQ(b.index(-1e-12), -1);
  EXPECT_EQ(b.index(20.0), 40);
}

TEST(DepthProfileBins, SphereSlabsAddUpToTheSphere) {
  const double r = 0.55, zc = 3.3;
  double sum = 0;
  for (int k = 0; k < 20; ++k) sum += sphere_slab_volume(zc, r, 0.5 * k, 0.5 * (k + 1));
  EXPECT_NEAR(sum, 4.0 / 3.0 * kPi * r * r * r, 1e-14);
  EXPECT_NEAR(sphere_slab_volume(1.0, 0.5, 0.0, 1.0), 2.0 / 3.0 * kPi * 0.125, 1e-15);  // a hemisphere
  EXPECT_EQ(sphere_slab_volume(1.0, 0.5, 2.0, 3.0), 0.0);
}

TEST(DepthProfileBins, LatticeVolumeFractionCentreAndSplit) {
  // Layers centred at z = 2.25, 3.25, ...: every centre lies in the lower half-bin of each unit cell.
  const Grains g = lattice(4, 2.25);
  ProfileSamples s = samples_for();
  s.record(g, 0.0, 0, 0, 0.0, 0.0);
  const DepthProfile p = average_depth_profile(s, all_snapshots(s), 1, false);
  const double v = kPi / 6.0;
  for (int l = 0; l < 4; ++l) {
    const std::size_t full = static_cast<std::size_t>(4 + 2 * l), empty = full + 1;
    EXPECT_NEAR(p.n.value[full], 100.0, 0) << l;
    EXPECT_NEAR(p.phi.value[full], 100 * v / (100 * 0.5), 1e-14) << "whole grains in their centre's bin";
    EXPECT_EQ(p.phi.value[empty], 0.0);
  }
  double split_total = 0, centre_total = 0;
  for (std::size_t b = 0; b < p.z.size(); ++b) split_total += p.phi_split.value[b], centre_total += p.phi.value[b];
  EXPECT_NEAR(split_total, centre_total, 1e-12) << "both countings hold the same volume";
  EXPECT_NEAR(centre_total * 100 * 0.5, 400 * v, 1e-10);
  // Analytic split value in the bin [2.0, 2.5) of a layer at 2.25: the central slab |z - zc| < 0.25.
  const double slab = kPi * (0.25 * 0.5 - 2.0 * 0.25 * 0.25 * 0.25 / 3.0);  // pi (r^2 h - 2 (h/2)^3 / 3), h = 0.5
  EXPECT_NEAR(p.phi_split.value[4], 100 * slab / 50.0, 1e-13);
}

TEST(DepthProfileBins, GrainsOnBinEdgesAndOutsideTheBins) {
  Grains g;
  g.add(1, 1, 2.0, 0.5, 1, 0);   // on the edge 2.0: bin [2.0, 2.5)
  g.add(2, 2, 2.5, 0.5, 1, 1);   // on the edge 2.5: bin [2.5, 3.0)
  g.add(3, 3, -0.1, 0.5, 1, 2);  // below z_lo
  g.add(4, 4, 25.0, 0.5, 1, 3);  // above z_top
  g.n_flowing = 4;
  ProfileSamples s = samples_for();
  s.record(g, 0.0, 0, 0, 0.0, 0.0);
  EXPECT_EQ(s.row(BinField::count, 0)[4], 1.0);
  EXPECT_EQ(s.row(BinField::count, 0)[5], 1.0);
  EXPECT_EQ(s.below[0], 1);
  EXPECT_EQ(s.above[0], 1);
  // Split: the grain on the edge 2.0 puts half its volume in [1.5, 2.0) and half in [2.0, 2.5).
  const double half = 2.0 / 3.0 * kPi * 0.125;
  EXPECT_NEAR(s.row(BinField::volume_split, 0)[3], half, 1e-15);
  EXPECT_NEAR(s.row(BinField::volume_split, 0)[4] + s.row(BinField::volume_split, 0)[5], 3 * half, 1e-14);
}

TEST(DepthProfileBins, VelocityMeansAndTemperaturePerComponent) {
  Grains g = lattice(1, 3.25);
  // Velocities alternating u +- a in x, +- b in z: mean (u, 0, 0), T_x = a^2, T_y = 0, T_z = b^2.
  const double u = 1.5, a = 0.2, b = 0.3;
  for (std::size_t i = 0; i < g.size(); ++i) {
    const double sgn = (i % 2) ? 1.0 : -1.0;
    g.vx[i] = u + sgn * a;
    g.vz[i] = -sgn * b;
  }
  ProfileSamples s = samples_for();
  s.record(g, 0.0, 0, 0, 0.0, 0.0);
  const DepthProfile p = average_depth_profile(s, all_snapshots(s), 1, false);
  EXPECT_NEAR(p.vx.value[6], u, 1e-14);
  EXPECT_NEAR(p.vz.value[6], 0.0, 1e-14);
  EXPECT_NEAR(p.Tx.value[6], a * a, 1e-13);
  EXPECT_NEAR(p.Ty.value[6], 0.0, 1e-15);
  EXPECT_NEAR(p.Tz.value[6], b * b, 1e-13);
  EXPECT_NEAR(p.T.value[6], (a * a + b * b) / 3, 1e-13);
  EXPECT_TRUE(std::isnan(p.vx.value[7])) << "an empty bin has no mean velocity";
}

TEST(DepthProfileFlowRate, QFromProfilesEqualsQFromGrainVelocities) {
  // Random polydisperse grains with random velocities over several snapshots: the depth integral of
  // Q_x equals sum_i V_i c_xi = sum_i m_i c_xi / rho (rho = 6/pi in m_d / d^3) to round-off.
  Rng rng(7);
  ProfileSamples s = samples_for(30.0);
  const double rho = 6.0 / kPi;
  std::vector<double> direct;
  for (int snap = 0; snap < 5; ++snap) {
    Grains g;
    for (int i = 0; i < 700; ++i) {
      const double r = 0.5 * rng.uniform(0.9, 1.1);
      g.add(rng.uniform(0, 10), rng.uniform(0, 10), rng.uniform(1.5, 15), r, rho * 4.0 / 3.0 * kPi * r * r * r, i);
      g.vx.back() = rng.uniform(-1, 6);
      g.vy.back() = rng.uniform(-1, 1);
    }
    g.n_flowing = g.size();
    double momentum = 0;
    for (std::size_t i = 0; i < g.size(); ++i) momentum += g.mass[i] * g.vx[i];
    direct.push_back(momentum / rho);
    s.record(g, snap, snap, 0, 0.0, 0.0);
  }
  const DepthProfile p = average_depth_profile(s, all_snapshots(s), 1, false);
  double q = 0, q_split = 0;
  for (std::size_t b = 0; b < p.z.size(); ++b)
    q += p.Qx.value[b] * s.bins.width, q_split += p.Qx_split.value[b] * s.bins.width;
  double mean_direct = 0;
  for (double d : direct) mean_direct += d / direct.size();
  EXPECT_NEAR(q, mean_direct, 1e-12 * std::abs(mean_direct));
  EXPECT_NEAR(q_split, mean_direct, 1e-12 * std::abs(mean_direct));
  const FlowSummary f = summarise_flow(s, all_snapshots(s), 1);
  EXPECT_NEAR(f.Q, mean_direct, 1e-12 * std::abs(mean_direct));
  for (std::size_t k = 0; k < direct.size(); ++k) EXPECT_NEAR(s.flux[k], direct[k], 1e-12 * std::abs(direct[k]));
  // The paper's literal product phi <c_x> A_b (number-mean v_x) differs only through polydispersity.
  EXPECT_NEAR(f.Q_paper, mean_direct, 0.02 * std::abs(mean_direct));
}

TEST(DepthProfileFlowRate, QCountsGrainsAboveTheHighestBinAndSaysHowMany) {
  // A layer rising above sampling.z_top (29 deg, A = 0.5 d, f = 5 f_g: a quarter of the grains above
  // 40 d): Q is still every flowing grain's momentum; above_top is the fraction the bins miss.
  Rng rng(11);
  ProfileSamples s = samples_for(10.0);
  const double rho = 6.0 / kPi;
  Grains g;
  double momentum = 0;
  for (int i = 0; i < 400; ++i) {
    const double r = 0.5 * rng.uniform(0.9, 1.1);
    g.add(rng.uniform(0, 10), rng.uniform(0, 10), i % 4 == 0 ? rng.uniform(10.5, 20) : rng.uniform(1.5, 9.5), r,
          rho * 4.0 / 3.0 * kPi * r * r * r, i);
    g.vx.back() = rng.uniform(0, 6);
    momentum += g.mass.back() * g.vx.back();
  }
  g.n_flowing = g.size();
  s.record(g, 0, 0, 0, 0.0, 0.0);
  s.record(g, 1, 1, 0, 0.0, 0.0);
  const FlowSummary f = summarise_flow(s, all_snapshots(s), 1);
  EXPECT_NEAR(f.Q, momentum / rho, 1e-12 * momentum / rho);
  EXPECT_DOUBLE_EQ(f.above_top, 0.25);
  EXPECT_LT(binned_flux(s, {0})[0], 0.9 * f.Q);  // what the bins alone would give
}

TEST(DepthProfileFlowRate, MonodisperseGrainsGiveThePapersProductExactly) {
  Rng rng(3);
  Grains g;
  for (int i = 0; i < 300; ++i) {
    g.add(rng.uniform(0, 10), rng.uniform(0, 10), rng.uniform(2, 8), 0.5, 1.0, i);
    g.vx.back() = rng.uniform(0, 3);
  }
  g.n_flowing = g.size();
  ProfileSamples s = samples_for();
  s.record(g, 0, 0, 0, 0, 0);
  const FlowSummary f = summarise_flow(s, all_snapshots(s), 1);
  EXPECT_NEAR(f.Q_paper, f.Q, 1e-12 * f.Q);
}

TEST(DepthProfileFlowRate, FreeSurfaceAtHalfMaximum) {
  std::vector<double> z{1.75, 2.25, 2.75, 3.25, 3.75, 4.25};
  std::vector<double> phi{0.3, 0.6, 0.6, 0.5, 0.2, 0.0};
  // The maximum 0.6, half 0.3: crossed between 3.25 (0.5) and 3.75 (0.2) at 3.25 + 0.5 * 2/3.
  EXPECT_NEAR(free_surface_height(z, phi, 1.75), 3.25 + 0.5 * 2.0 / 3.0, 1e-12);
}
