// Two-grain collisions against the closed form of the linear spring-dashpot:
//   m_eff x'' = -kn x - m_eff gamma_n x'  =>  t_c = pi / sqrt(kn/m_eff - gamma_n^2/4),
//   e = exp(-gamma_n t_c / 2). Against a rigid base grain the flowing grain of mass m feels
//   m x'' = -kn x - m_eff gamma_n x', so t_c = pi / sqrt(kn/m - (gamma_n m_eff/m)^2/4) and
//   e = exp(-gamma_n (m_eff/m) t_c / 2), with m_eff = m (frozen, LAMMPS fix freeze) or
//   m m_b/(m + m_b) (pair rule).
#include <gtest/gtest.h>

#include <stdexcept>

#include "two_grain.hpp"

using namespace vibrochute;
using namespace vibrochute::testing;

namespace {

struct Collision {
  double restitution, duration;
};

// Grain 0 (diameter d0) moves at +v along x towards grain 1 (diameter d1), flowing or base.
Collision collide(double d0, double d1, bool second_is_base, bool frozen, double v = 1.0, double dt = 5e-5) {
  Physics phys = paper_physics();
  phys.dt = dt;
  phys.frozen_base = frozen;
  Grains g;
  const double gap = 0.01;
  g.add(5.0, 5.0, 5.0, 0.5 * d0, sphere_mass(d0), 0);
  g.add(5.0 + 0.5 * (d0 + d1) + gap, 5.0, 5.0, 0.5 * d1, sphere_mass(d1), 1);
  g.n_flowing = second_is_base ? 1 : 2;
  g.vx[0] = second_is_base ? v : 0.5 * v;
  if (!second_is_base) g.vx[1] = -0.5 * v;
  Simulation sim(std::move(g), phys);
  sim.setup();
  const double radsum = 0.5 * (d0 + d1);
  auto distance = [&] { return sim.grains().x[1] - sim.grains().x[0]; };
  const double vrel0 = sim.grains().vx[1] - sim.grains().vx[0];
  double t_in = -1, t_out = -1, prev = distance(), prev_t = 0;
  for (int k = 0; k < 2000000 && t_out < 0; ++k) {
    sim.step();
    const double r = distance(), t = sim.time();
    // Contact begins and ends where r crosses r_i + r_j: interpolate between steps.
    if (t_in < 0 && r < radsum) t_in = prev_t + (prev - radsum) / (prev - r) * (t - prev_t);
    if (t_in >= 0 && r >= radsum) t_out = prev_t + (radsum - prev) / (r - prev) * (t - prev_t);
    prev = r;
    prev_t = t;
  }
  EXPECT_GT(t_out, 0) << "the grains never separated";
  const double vrel1 = sim.grains().vx[1] - sim.grains().vx[0];
  return {-vrel1 / vrel0, t_out - t_in};
}

double pair_meff(double d0, double d1) {
  const double m0 = sphere_mass(d0), m1 = sphere_mass(d1);
  return m0 * m1 / (m0 + m1);
}

}  // namespace

// At the paper's dt (t_c/100) the measured e differs from the closed form by O(dt/t_c): the
// damping force sees the half-step velocity of velocity Verlet (as in LAMMPS), and the contact
// starts and ends between steps. So the paper's dt is held to the issue's +-0.005 and t_c to 1 %,
// and dt/10 must bring the measurement ten times closer: a wrong formula would not converge.
constexpr double kPaperTol = 0.005, kFineDt = 5e-6, kFineTol = 5e-4;

TEST(Collision, PaperPairRestitutionAndDuration) {
  const double meff = pair_meff(1.0, 1.0);
  const double w = std::sqrt(2e5 / meff - 50.0 * 50.0 / 4);
  const double e_exact = std::exp(-25.0 * M_PI / w);
  const auto c = collide(1.0, 1.0, false, true);
  EXPECT_NEAR(c.restitution, 0.88, kPaperTol);  // the paper's e
  EXPECT_NEAR(c.restitution, e_exact, kPaperTol);
  EXPECT_NEAR(c.duration / (M_PI / w), 1.0, 0.01);
  const auto fine = collide(1.0, 1.0, false, true, 1.0, kFineDt);
  EXPECT_NEAR(fine.restitution, e_exact, kFineTol);
  EXPECT_NEAR(fine.duration / (M_PI / w), 1.0, 0.001);
  RecordProperty("e_paper_dt", std::to_string(c.restitution));
  RecordProperty("e_exact", std::to_string(e_exact));
}

TEST(Collision, PolydisperseExtremesFollowTheirOwnEffectiveMass) {
  for (double d : {0.9, 1.1}) {
    const double w = std::sqrt(2e5 / pair_meff(d, d) - 625.0);
    const double e_exact = std::exp(-25.0 * M_PI / w);
    const auto c = collide(d, d, false, true);
    EXPECT_NEAR(c.restitution, e_exact, kPaperTol) << "d = " << d;
    EXPECT_NEAR(c.duration / (M_PI / w), 1.0, 0.01) << "d = " << d;
    EXPECT_NEAR(collide(d, d, false, true, 1.0, kFineDt).restitution, e_exact, kFineTol) << "d = " << d;
  }
  // e depends on size: smaller grains are lighter, so their contact is shorter and less damped.
  EXPECT_GT(collide(0.9, 0.9, false, true).restitution, collide(1.1, 1.1, false, true).restitution + 0.02);
  const double w = std::sqrt(2e5 / pair_meff(0.9, 1.1) - 625.0);
  EXPECT_NEAR(collide(0.9, 1.1, false, true, 1.0, kFineDt).restitution, std::exp(-25.0 * M_PI / w), kFineTol);
}

TEST(Collision, AgainstBaseGrainUnderBothEffectiveMassRules) {
  const double m = sphere_mass(1.0);
  for (bool frozen : {true, false}) {
    const double meff = frozen ? m : pair_meff(1.0, 1.0);
    const double damp = 50.0 * meff / m;
    const double w = std::sqrt(2e5 / m - damp * damp / 4);
    const double e_exact = std::exp(-0.5 * damp * M_PI / w);
    const auto c = collide(1.0, 1.0, true, frozen);
    EXPECT_NEAR(c.restitution, e_exact, kPaperTol) << (frozen ? "frozen" : "pair");
    EXPECT_NEAR(c.duration / (M_PI / w), 1.0, 0.01);
    EXPECT_NEAR(collide(1.0, 1.0, true, frozen, 1.0, kFineDt).restitution, e_exact, kFineTol);
  }
  EXPECT_NEAR(collide(1.0, 1.0, true, true).restitution, 0.84, kPaperTol);   // LAMMPS fix freeze
  EXPECT_NEAR(collide(1.0, 1.0, true, false).restitution, 0.92, kPaperTol);  // fix move alone
}

TEST(Collision, RestitutionDoesNotDependOnImpactSpeed) {
  // Linear spring-dashpot: e and t_c are independent of v (unlike Hertz).
  EXPECT_NEAR(collide(1.0, 1.0, false, true, 0.1, kFineDt).restitution,
              collide(1.0, 1.0, false, true, 10.0, kFineDt).restitution, kFineTol);
}

TEST(Collision, HertzRestitutionDependsOnImpactSpeed) {
  // The second normal law composes through the same loop; its e falls with impact speed.
  auto hertz = [](double v) {
    Physics phys = paper_physics();
    phys.normal = "hertz";
    Grains g;
    g.add(5.0, 5.0, 5.0, 0.5, sphere_mass(1.0), 0);
    g.add(6.01, 5.0, 5.0, 0.5, sphere_mass(1.0), 1);
    g.n_flowing = 2;
    g.vx[0] = 0.5 * v;
    g.vx[1] = -0.5 * v;
    Simulation sim(std::move(g), phys);
    sim.setup();
    EXPECT_EQ(sim.kernel_name(), "hertz+history+fixed");
    for (int k = 0; k < 400000; ++k) {
      sim.step();
      if (sim.grains().x[1] - sim.grains().x[0] > 1.0 && sim.grains().vx[1] > sim.grains().vx[0]) break;
    }
    return (sim.grains().vx[1] - sim.grains().vx[0]) / v;
  };
  const double slow = hertz(0.1), fast = hertz(5.0);
  EXPECT_GT(slow, 0.0);
  EXPECT_LT(fast, 1.0);
  EXPECT_GT(std::abs(slow - fast), 0.01);
}

// Physics holds no defaults of its own (they are the scene's): a Physics never given a scene's values
// is refused, not run with NaN forces; one from physics_from_scene is accepted.
TEST(Simulation, RefusesPhysicsNotMadeFromAScene) {
  Grains g;
  g.add(5.0, 5.0, 5.0, 0.5, sphere_mass(1.0), 0);
  g.n_flowing = 1;
  EXPECT_THROW(Simulation(g, Physics{}), std::invalid_argument);
  Physics no_laws = paper_physics();
  no_laws.normal.clear();
  EXPECT_THROW(Simulation(g, no_laws), std::invalid_argument);
  Physics no_kn = paper_physics();
  no_kn.contact.kn = ContactParams::unset;
  EXPECT_THROW(Simulation(g, no_kn), std::invalid_argument);
  EXPECT_NO_THROW(Simulation(g, paper_physics()));
}
