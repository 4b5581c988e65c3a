// Conservation laws: with gamma_n = gamma_t = 0 and mu = 0 the total energy (kinetic + elastic)
// is conserved; linear momentum is conserved in a periodic box without gravity in any case.
#include <gtest/gtest.h>

#include "core/rng.hpp"
#include "setup/random_packing.hpp"
#include "two_grain.hpp"

using namespace vibrochute;
using namespace vibrochute::testing;

namespace {

Grains gas(std::size_t n, double box, std::uint64_t seed, double fraction) {
  Rng rng(seed);
  std::vector<double> d(n);
  for (double& di : d) di = rng.uniform(0.9, 1.1);
  Placement p;
  const Box b{box, box};
  if (!place_randomly(d, b, 0.0, column_height(d, b, fraction), rng, p)) throw std::runtime_error("gas: no room");
  Grains g;
  for (std::size_t k = 0; k < n; ++k) {
    g.add(p.x[k], p.y[k], p.z[k], 0.5 * d[k], sphere_mass(d[k]), static_cast<std::int64_t>(k));
    g.vx[k] = rng.uniform(-1, 1);
    g.vy[k] = rng.uniform(-1, 1);
    g.vz[k] = rng.uniform(-1, 1);
    g.wx[k] = rng.uniform(-1, 1);
  }
  g.n_flowing = n;
  return g;
}

double total_energy(const Simulation& sim) {
  const Grains& g = sim.grains();
  double e = 0;
  for (std::size_t k = 0; k < g.size(); ++k)
    e += 0.5 * g.mass[k] * (g.vx[k] * g.vx[k] + g.vy[k] * g.vy[k] + g.vz[k] * g.vz[k]);
  const auto& pl = sim.neighbors().pairs();
  for (std::size_t p = 0; p < pl.size(); ++p) {
    const auto i = pl.i[p], j = pl.j[p];
    const double dx = g.x[i] - g.x[j] + pl.sx[p], dy = g.y[i] - g.y[j] + pl.sy[p], dz = g.z[i] - g.z[j];
    const double overlap = g.radius[i] + g.radius[j] - std::sqrt(dx * dx + dy * dy + dz * dz);
    if (overlap > 0) e += 0.5 * sim.physics().contact.kn * overlap * overlap;
  }
  return e;
}

}  // namespace

namespace {
// Largest relative error of the total energy over `steps` steps of an elastic, frictionless gas.
double energy_error(double dt, std::int64_t steps, std::size_t* contacts_seen = nullptr) {
  Physics phys = paper_physics(10.0);
  phys.contact.gamma_n = 0;
  phys.contact.mu = 0;
  phys.tangential = "none";
  phys.dt = dt;
  Simulation sim(gas(300, 10.0, 42, 0.2), phys);
  sim.setup();
  const double e0 = total_energy(sim);
  double worst = 0;
  std::size_t seen = 0;
  const std::int64_t chunk = steps / 100;
  for (int c = 0; c < 100; ++c) {
    sim.run(chunk);
    seen += sim.stats().contacts;
    worst = std::max(worst, std::abs(total_energy(sim) - e0) / e0);
  }
  if (contacts_seen) *contacts_seen = seen;
  return worst;
}
}  // namespace

// Velocity Verlet is symplectic: the energy error stays bounded and scales as (omega0 dt)^2. At the
// paper's dt (omega0 dt = 0.032 for the smallest pair) a gas colliding through 1e5 steps keeps it at
// ~1e-4; 1e-6 relative over 1e5 steps needs dt = t_c/1000, which is what we assert, with the dt^2
// scaling that shows the error is the integrator's and not a force or bookkeeping mistake.
TEST(Conservation, ElasticFrictionlessEnergyOver1e5Steps) {
  std::size_t contacts = 0;
  const double fine = energy_error(5e-6, 100000, &contacts);
  EXPECT_GT(contacts, 100u) << "the gas must collide for this test to mean anything";
  EXPECT_LT(fine, 1e-6) << "largest relative energy error over 1e5 steps at dt = 5e-6";
  // Same simulated time at the paper's dt and at dt / sqrt(10): the error drops ~10x.
  const double coarse = energy_error(5e-5, 10000), mid = energy_error(5e-5 / std::sqrt(10.0), 31623);
  EXPECT_LT(coarse, 1e-5);
  EXPECT_GT(coarse / mid, 5.0);
  EXPECT_LT(coarse / mid, 20.0);
  RecordProperty("energy_error_dt_5e-6", std::to_string(fine));
  RecordProperty("energy_error_dt_5e-5", std::to_string(coarse));
  std::printf("relative energy error: dt=5e-5 %.3g, dt=1.58e-5 %.3g, dt=5e-6 %.3g\n", coarse, mid, fine);
}

TEST(Conservation, LinearMomentumWithDampingAndFriction) {
  Physics phys = paper_physics(10.0);
  Simulation sim(gas(300, 10.0, 7, 0.2), phys);
  sim.setup();
  auto momentum = [&] {
    const Grains& g = sim.grains();
    std::array<double, 3> p{0, 0, 0};
    for (std::size_t k = 0; k < g.size(); ++k) {
      p[0] += g.mass[k] * g.vx[k];
      p[1] += g.mass[k] * g.vy[k];
      p[2] += g.mass[k] * g.vz[k];
    }
    return p;
  };
  const auto p0 = momentum();
  double scale = 0;
  for (std::size_t k = 0; k < sim.grains().size(); ++k) scale += sim.grains().mass[k];
  sim.run(20000);
  const auto p1 = momentum();
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(p1[c], p0[c], 1e-10 * scale) << "component " << c;
}
