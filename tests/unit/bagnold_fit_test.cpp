// The Bagnold fits recover known parameters from synthetic profiles.
#include "observe/bagnold_fit.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "core/rng.hpp"

using namespace vibrochute;

namespace {
struct Profile {
  std::vector<double> z, v;
};
Profile synthetic(double v0, double Ab, double H, double noise, std::uint64_t seed) {
  Rng rng(seed);
  Profile p;
  for (double z = 0.0; z <= 0.85 * H; z += 0.5) {
    p.z.push_back(z);
    p.v.push_back(bagnold_velocity(z, v0, Ab, H) + noise * (rng.uniform() - 0.5) * std::sqrt(12.0));
  }
  return p;
}
}  // namespace

TEST(BagnoldFit, ProfileShape) {
  EXPECT_DOUBLE_EQ(bagnold_velocity(0.0, 0.3, 1.0, 9.0), 0.3);
  EXPECT_NEAR(bagnold_velocity(9.0, 0.0, 0.1, 9.0), 0.1 * 27.0, 1e-12);  // A_b H^{3/2} at the top
}

TEST(BagnoldFit, PlainFitWithGivenHeightIsExact) {
  const auto p = synthetic(0.0, 0.12, 10.0, 0.0, 1);
  BagnoldOptions o;
  o.fit_height = false;
  o.height = 10.0;
  const auto f = fit_bagnold(p.z, p.v, o);
  ASSERT_TRUE(f.ok);
  EXPECT_NEAR(f.Ab, 0.12, 1e-12);
  EXPECT_LT(f.rms, 1e-12);
  EXPECT_EQ(f.v0, 0.0);
}

TEST(BagnoldFit, GeneralisedFitRecoversSlipAmplitudeAndHeight) {
  const auto p = synthetic(0.8, 0.07, 12.0, 0.0, 1);
  BagnoldOptions o;
  o.slip = true;
  o.fit_height = true;
  o.height_min = p.z.back();
  o.height_max = 40;
  const auto f = fit_bagnold(p.z, p.v, o);
  ASSERT_TRUE(f.ok);
  EXPECT_NEAR(f.v0, 0.8, 1e-6);
  EXPECT_NEAR(f.Ab, 0.07, 1e-6);
  EXPECT_NEAR(f.H, 12.0, 1e-4);
  EXPECT_FALSE(f.height_at_bound);
}

TEST(BagnoldFit, NoisyProfileWithinItsErrorBars) {
  // Noise of 0.01 on v ~ 1-3: parameters within 4 standard errors, and the errors are not absurd.
  const double v0 = 0.5, Ab = 0.09, H = 11.0;
  int inside = 0;
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    const auto p = synthetic(v0, Ab, H, 0.01, seed);
    BagnoldOptions o;
    o.slip = true;
    o.fit_height = false;
    o.height = H;
    const auto f = fit_bagnold(p.z, p.v, o);
    ASSERT_TRUE(f.ok);
    EXPECT_LT(std::abs(f.v0 - v0), 4 * f.v0_se);
    EXPECT_LT(std::abs(f.Ab - Ab), 4 * f.Ab_se);
    EXPECT_LT(f.Ab_se, 0.05 * Ab);
    if (std::abs(f.Ab - Ab) < 2 * f.Ab_se) ++inside;
    EXPECT_NEAR(f.rms, 0.01, 0.006);
    ASSERT_EQ(f.residual.size(), p.z.size());
  }
  EXPECT_GE(inside, 15);  // ~95 % expected within 2 se
}

// The four fits of a profile use only the points between z_min and the surface that pass the display
// rule: an exact Bagnold profile with one noisy point and points above the surface is fitted exactly.
TEST(BagnoldFit, ProfileFitsUseTheShownPointsBetweenZMinAndTheSurface) {
  const double z_min = 1.75, surface = 11.75, Ab = 0.8;
  std::vector<double> z, v, se;
  for (double zz = 0.25; zz < 15; zz += 0.5) {
    z.push_back(zz);
    v.push_back(zz < z_min ? 0.01 : bagnold_velocity(zz - z_min, 0.0, Ab, surface - z_min));
    se.push_back(0.001 * std::abs(v.back()));
  }
  se[10] = 0.5 * v[10];  // not shown: left out, or the exact fit would not be exact
  v[10] *= 1.5;
  const BagnoldFits f = fit_bagnold_profile(z, v, se, z_min, surface, 0.02);
  ASSERT_TRUE(f.plain.ok);
  EXPECT_NEAR(f.plain.Ab, Ab, 1e-9);
  EXPECT_NEAR(f.general.v0, 0.0, 1e-9);
  for (double zz : f.z) EXPECT_TRUE(zz >= z_min && zz <= surface && zz != z[10]) << zz;
  EXPECT_FALSE(fit_bagnold_profile(z, v, se, z_min, z_min, 0.02).plain.ok);  // no layer above z_min
}
