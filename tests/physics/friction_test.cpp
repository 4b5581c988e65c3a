// The Coulomb cap of the tangential spring: an oblique impact sticks or slides according to the
// ratio of tangential to normal impact speed, and a sphere on a rough incline rolls without slip
// below tan(theta) = 7/2 mu and slides above it (a solid sphere free to rotate needs a friction
// force of only 2/7 m g sin(theta) to roll, so the Coulomb threshold sits at 7/2 mu, not mu).
#include <gtest/gtest.h>

#include "two_grain.hpp"

using namespace vibrochute;
using namespace vibrochute::testing;

namespace {

struct Impact {
  double max_ratio = 0;      // max |F_t| / |F_n| over the contact
  double sliding_steps = 0;  // fraction of contact steps with |F_t| = mu |F_n|
  double tangential_impulse = 0, normal_impulse = 0;
};

// Grain hits a frozen base grain head-on along -z with normal speed vn and tangential speed vt (x).
Impact oblique(double vn, double vt) {
  Physics phys = paper_physics();
  Grains g;
  g.add(5.0, 5.0, 6.01, 0.5, sphere_mass(1.0), 0);
  g.add(5.0, 5.0, 5.0, 0.5, sphere_mass(1.0), 1);
  g.n_flowing = 1;
  g.vz[0] = -vn;
  g.vx[0] = vt;
  Simulation sim(std::move(g), phys);
  sim.setup();
  Impact out;
  int steps_in_contact = 0, sliding = 0;
  bool touched = false;
  for (int k = 0; k < 100000; ++k) {
    sim.step();
    const Grains& s = sim.grains();
    const double dx = s.x[0] - s.x[1], dy = s.y[0] - s.y[1], dz = s.z[0] - s.z[1];
    const double r = std::sqrt(dx * dx + dy * dy + dz * dz);
    if (r >= 1.0) {
      if (touched) break;
      continue;
    }
    touched = true;
    const double nx = dx / r, ny = dy / r, nz = dz / r;
    const double fn = s.fx[0] * nx + s.fy[0] * ny + s.fz[0] * nz;
    const double tx = s.fx[0] - fn * nx, ty = s.fy[0] - fn * ny, tz = s.fz[0] - fn * nz;
    const double ft = std::sqrt(tx * tx + ty * ty + tz * tz);
    ++steps_in_contact;
    if (std::abs(fn) > 0) {
      out.max_ratio = std::max(out.max_ratio, ft / std::abs(fn));
      if (std::abs(ft - 0.5 * std::abs(fn)) <= 1e-9 * std::abs(fn)) ++sliding;
    }
    out.tangential_impulse += ft * phys.dt;
    out.normal_impulse += fn * phys.dt;
  }
  out.sliding_steps = steps_in_contact ? static_cast<double>(sliding) / steps_in_contact : 0;
  return out;
}

}  // namespace

TEST(Friction, GrazingImpactSlidesAtTheCoulombLimit) {
  const auto i = oblique(1.0, 5.0);
  EXPECT_LE(i.max_ratio, 0.5 * (1 + 1e-12));  // never above mu
  EXPECT_GT(i.sliding_steps, 0.9);            // at the cap through most of the contact
  // Sliding throughout: tangential impulse = mu x normal impulse (up to the short attractive tail).
  EXPECT_NEAR(i.tangential_impulse / i.normal_impulse, 0.5, 0.02);
}

TEST(Friction, NearNormalImpactSticks) {
  const auto i = oblique(1.0, 0.05);
  EXPECT_LE(i.max_ratio, 0.5 * (1 + 1e-12));
  EXPECT_LT(i.sliding_steps, 0.2);  // the spring holds: below the cap most of the time
  EXPECT_LT(i.tangential_impulse / i.normal_impulse, 0.5 * 0.9);
}

namespace {

struct Rolling {
  double acceleration;  // along the incline
  double slip;          // contact-point speed v_x - R w_y at the end (undamped spring: oscillates ~2e-3)
};

// A grain on a huge frozen base grain (a plane, locally) under gravity tilted by theta.
Rolling incline(double theta_deg, double duration = 1.0) {
  const double big = 400.0;  // radius of the base "plane"
  Physics phys = paper_physics(3.2 * (2 * big + 0.3));
  phys.gravity = 1.0;
  phys.gravity_angle = theta_deg;
  const double m = sphere_mass(1.0);
  const double theta = theta_deg * M_PI / 180;
  const double sag = m * std::cos(theta) / phys.contact.kn;  // static overlap
  Grains g;
  const double cx = phys.box.length / 2;
  g.add(cx, cx, 0.5 - sag, 0.5, m, 0);
  g.add(cx, cx, -big, big, sphere_mass(2 * big), 1);
  g.n_flowing = 1;
  Simulation sim(std::move(g), phys);
  sim.setup();
  const double x0 = sim.grains().x[0];
  const auto steps = static_cast<std::int64_t>(duration / phys.dt);
  sim.run(steps);
  const double t = sim.time();
  const Grains& s = sim.grains();
  // Contact point velocity along x: v_x + (w x (-R z))_x = v_x - R w_y.
  return {2 * (s.x[0] - x0) / (t * t), s.vx[0] - 0.5 * s.wy[0]};
}

}  // namespace

TEST(Friction, SphereRollsWithoutSlipBelowTheThreshold) {
  for (double theta : {10.0, 30.0, 50.0}) {
    const auto r = incline(theta);
    const double expect = 5.0 / 7.0 * std::sin(theta * M_PI / 180);
    EXPECT_NEAR(r.acceleration / expect, 1.0, 0.01) << "theta = " << theta;
    EXPECT_LT(std::abs(r.slip), 5e-3) << "theta = " << theta;
  }
}

TEST(Friction, SphereSlidesAboveTheThreshold) {
  for (double theta : {65.0, 75.0}) {  // threshold atan(3.5 mu) = 60.3 degrees
    const auto r = incline(theta);
    const double th = theta * M_PI / 180;
    const double expect = std::sin(th) - 0.5 * std::cos(th);
    EXPECT_NEAR(r.acceleration / expect, 1.0, 0.01) << "theta = " << theta;
    EXPECT_GT(r.slip, 0.1) << "theta = " << theta;
  }
}
