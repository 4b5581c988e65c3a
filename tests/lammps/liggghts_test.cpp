// LIGGGHTS 3.8 (Debian `liggghts`), the peer bench's second peer, on the scripts the exporter writes
// in its dialect (<stem>_liggghts.in): is it the same physics as the engine? tests/lammps/README.md
// ("LIGGGHTS") gives the design and the numbers.
//   (1) set-up forces on the exported fixed-base state: the normal law, its damping semantics
//       (absolute_damping off: F = -m_eff gamma_n v_n), the frozen base, gravity;
//   (2) 400 frictionless steps, fixed and vibrated base (both fix move routes): the integrator, the
//       base kinematics and the normal law along a trajectory;
//   (3) the tangential law on two grains: LIGGGHTS's two departures from LAMMPS and the engine,
//       measured where each acts alone;
//   (4) the flow: mean v_x and kinetic energy after 1 sqrt(d/g) against an engine ensemble.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <map>
#include <numbers>
#include <numeric>

#include "app/export_lammps.hpp"
#include "app/make_simulation.hpp"
#include "cases.hpp"
#include "io/lammps_export.hpp"
#include "lammps_harness.hpp"
#include "observe/time_series.hpp"
#include "scene/time_step.hpp"

using namespace vibrochute;
using namespace vibrochute::lammps_test;

namespace {

#define REQUIRE_LIGGGHTS(var) \
  REQUIRE_PEER(var, find_liggghts, "liggghts", "LIGGGHTS", "`liggghts`", "VIBROCHUTE_LIGGGHTS")

constexpr double kDt = 5e-5;  // the paper's time step

// Exports `sim` (both dialects) into a fresh scratch directory, runs LIGGGHTS's script for `steps`
// steps with a dump every `every` (0: first and last), and returns its dump.
std::map<std::int64_t, Frame> run_liggghts(const std::string& liggghts, const Simulation& sim, const std::string& name,
                                           std::int64_t steps, std::int64_t every) {
  const std::string dir = scratch_dir("liggghts_" + name);
  LammpsExportOptions o;
  o.source = "LIGGGHTS parity (" + name + ")";
  const LammpsFiles files = write_lammps_export(sim.grains(), sim.physics(), sim.steps(), dir, o);
  if (files.liggghts_input.empty()) throw std::runtime_error("no LIGGGHTS script: " + files.liggghts_skipped);
  run_script(liggghts, dir, "state_liggghts.in", "state_liggghts.log",
             {{"steps", std::to_string(steps)}, {"dump_every", std::to_string(every)}});
  return read_dump(dir + "/state_liggghts.dump");
}

void print_field(const char* what, const FieldError& e) {
  std::printf("    %-24s max|d| %.3e  max|ref| %.3e  max-rel %.3e  L2-rel %.3e  (worst ID %lld)\n", what, e.max_abs,
              e.max_ref, e.max_rel(), e.l2_rel, static_cast<long long>(e.worst_id));
}

// Forces on flowing and on base grains within 1e-9 (max-rel and L2-rel), as the LAMMPS check (1).
void expect_forces_equal(const Frame& mine, const Frame& theirs, const Box& box, const char* label) {
  const auto ff = compare(mine, theirs, Field::f, 1, box);
  const auto fb = compare(mine, theirs, Field::f, 2, box);
  std::printf("  %s\n", label);
  print_field("force, flowing grains", ff);
  print_field("force, base grains", fb);
  for (const auto* e : {&ff, &fb}) {
    EXPECT_LE(e->max_rel(), 1e-9) << label;
    EXPECT_LE(e->l2_rel, 1e-9) << label;
  }
  EXPECT_GT(ff.max_ref, 0.0);
  EXPECT_GT(fb.max_ref, 0.0) << "no base contact: the base was not tested";
}

// (1) The exported mid-flow state with friction, at LIGGGHTS's set-up evaluation (springs zero):
// every normal force, its damping, the frozen base's m_eff, gravity.
TEST(LiggghtsParity, SetUpForcesFixedBase) {
  REQUIRE_LIGGGHTS(liggghts);
  const Scene scene = scene_with(kFixed, kDt);
  const Simulation twin = without_history(state_from_run_file(scene, spinup_file("fixed")));
  const auto dump = run_liggghts(liggghts, twin, "setup_fixed", 0, 0);
  ASSERT_EQ(dump.count(0), 1u);
  std::printf("[fixed] LIGGGHTS set-up against the engine's, engine step %lld\n", static_cast<long long>(twin.steps()));
  expect_forces_equal(engine_frame(twin.grains()), dump.at(0), scene.box, "set-up (springs zero)");
}

// (2) Frictionless, 400 steps: positions within the chaos envelope of the LAMMPS check (2), forces
// within 1e-9, at the set-up and at the end.
void frictionless(const std::string& liggghts, const std::string& name, std::vector<std::string> sets,
                  double advance_periods) {
  const std::int64_t steps = 400;
  sets.push_back("contact.friction=0");
  const Scene scene = scene_with(sets, kDt);
  Simulation mid = state_from_run_file(scene, spinup_file(name));
  if (advance_periods > 0) mid.run(std::llround(advance_periods / scene.vibration.frequency / kDt));
  Simulation twin = without_history(mid);
  const Frame f0 = engine_frame(twin.grains());
  const auto dump =
      run_liggghts(liggghts, twin, "frictionless_" + name + (advance_periods > 0 ? "_off_phase" : ""), steps, steps);
  twin.run(steps);
  ASSERT_EQ(dump.count(0), 1u);
  ASSERT_EQ(dump.count(steps), 1u);
  std::printf("[%s, frictionless] engine step %lld (base phase %.3f rad) + %lld steps at dt = %g\n", name.c_str(),
              static_cast<long long>(mid.steps()), std::fmod(scene.omega() * mid.time(), 2 * std::numbers::pi),
              static_cast<long long>(steps), kDt);
  expect_forces_equal(f0, dump.at(0), scene.box, "set-up");
  const Frame fN = engine_frame(twin.grains());
  expect_forces_equal(fN, dump.at(steps), scene.box, "after the steps");
  const auto advice = advise_time_step(scene);
  const double L = std::max(scene.box.length, scene.box.width);
  const double tol_x = 16 * (std::nextafter(L, INFINITY) - L) * std::exp(steps * kDt / advice.collision_time);
  const auto ex = compare(fN, dump.at(steps), Field::x, 1, scene.box);
  const auto ev = compare(fN, dump.at(steps), Field::v, 1, scene.box);
  print_field("position, flowing grains", ex);
  print_field("velocity, flowing grains", ev);
  EXPECT_LE(ex.max_abs, tol_x);
  EXPECT_LE(ev.max_abs, advice.omega0 * tol_x);
}

TEST(LiggghtsParity, FrictionlessFixedBase) {
  REQUIRE_LIGGGHTS(liggghts);
  frictionless(liggghts, "fixed", kFixed, 0);
}

TEST(LiggghtsParity, FrictionlessVibratedBase) {
  REQUIRE_LIGGGHTS(liggghts);
  frictionless(liggghts, "vibrated", kVibrated, 0);  // phase zero: fix move wiggle
}

TEST(LiggghtsParity, FrictionlessVibratedBaseOffPhase) {
  REQUIRE_LIGGGHTS(liggghts);
  frictionless(liggghts, "vibrated", kVibrated, 0.3);  // fix move variable + displace_atoms
}

// A few grains in the paper scene's box and physics, far from any base (the base group may be empty).
// Each grain: x, y, z, r.
Simulation few_grains(const Scene& scene, const std::vector<std::array<double, 4>>& flowing,
                      const std::vector<std::array<double, 4>>& base) {
  auto mass = [&scene](double r) { return scene.grain_mass(r); };
  Grains g;
  std::int64_t id = 0;
  for (const auto& [x, y, z, r] : flowing) g.add(x, y, z, r, mass(r), id++);
  g.n_flowing = g.size();
  for (const auto& [x, y, z, r] : base) g.add(x, y, z, r, mass(r), id++);
  return make_simulation(scene, std::move(g));
}

// (3a) Lever arm. Grain A (r = 0.5) touches grain B (r = 0.3) along x with overlap ~0.01 d; B spins
// about z. After one step the spring is the contact point's slip times dt: the engine (and LAMMPS)
// take the contact point at r_B from B's centre, LIGGGHTS at r_B - delta/2 (its "contactradius",
// gran_model_hooke_stiffness doc), and the torque arm likewise. Measured: F_t ratio and torque ratio
// equal the predicted (r - delta/2)/r factors to round-off.
TEST(LiggghtsParity, TangentialLeverArmTwoGrains) {
  REQUIRE_LIGGGHTS(liggghts);
  const Scene scene = scene_with(kFixed, kDt);
  const double ra = 0.5, rb = 0.3, overlap = 0.01;
  Simulation sim = few_grains(scene, {{5.0, 5.0, 20.0, ra}, {5.0 + ra + rb - overlap, 5.0, 20.0, rb}}, {});
  sim.grains().wz[1] = 1.0;
  sim.setup();
  const auto dump = run_liggghts(liggghts, sim, "lever_arm", 1, 1);
  sim.run(1);
  const Frame mine = engine_frame(sim.grains());
  const Frame& theirs = dump.at(1);
  const double delta = ra + rb - std::hypot(theirs[1].x[0] - theirs[0].x[0], theirs[1].x[1] - theirs[0].x[1]);
  const double ft_ratio = theirs[0].f[1] / mine[0].f[1];  // F_y on A: the tangential force
  const double ta_ratio = theirs[0].t[2] / mine[0].t[2], tb_ratio = theirs[1].t[2] / mine[1].t[2];
  const double want_f = (rb - delta / 2) / rb;
  std::printf(
      "  overlap %.6g: F_t LIGGGHTS/engine %.12f (predicted (r_B - delta/2)/r_B = %.12f); torque on A %.12f "
      "(predicted %.12f), on B %.12f (predicted %.12f)\n",
      delta, ft_ratio, want_f, ta_ratio, want_f * (ra - delta / 2) / ra, tb_ratio, want_f * (rb - delta / 2) / rb);
  EXPECT_NEAR(theirs[0].f[0], mine[0].f[0], 1e-9 * std::abs(mine[0].f[0])) << "normal force";
  EXPECT_NEAR(ft_ratio, want_f, 1e-9);
  EXPECT_NEAR(ta_ratio, want_f * (ra - delta / 2) / ra, 1e-9);
  EXPECT_NEAR(tb_ratio, want_f * (rb - delta / 2) / rb, 1e-9);
}

// (3b) A contact that parts and closes again. A flowing grain leaves a base grain (a small hop,
// sliding sideways at first contact), flies ~0.07 sqrt(d/g) while the tilted gravity turns its
// velocity, and lands on the same base grain. Up to the landing both engines agree to the
// lever-arm effect of (3a) (the overlaps are ~1e-6 d here); at the landing the engine (and LAMMPS)
// start a fresh spring, LIGGGHTS carries on from the spring of the first contact, so the directions
// of the tangential forces part by an angle of the order of the turn of the velocity.
TEST(LiggghtsParity, TangentialHistoryAtRecontact) {
  REQUIRE_LIGGGHTS(liggghts);
  REQUIRE_LMP(lmp);
  const Scene scene = scene_with(kFixed, kDt);
  const double r = 0.5, z0 = 5.0;
  Simulation sim = few_grains(scene, {{5.0, 5.0, z0 + 2 * r - 2e-6, r}}, {{5.0, 5.0, z0, r}});
  sim.grains().vy[0] = 0.3;
  sim.grains().vz[0] = 0.03;
  sim.setup();
  const std::int64_t steps = 1600, after = 100;  // the landing (step ~1479) and 100 steps of the new contact
  // One export, run by LIGGGHTS and by LAMMPS: LAMMPS zeroes a spring when its contact opens, as the
  // engine must, so the engine is held to LAMMPS through the landing; LIGGGHTS is measured against it.
  const std::string dir = scratch_dir("liggghts_recontact");
  const LammpsFiles files = write_lammps_export(sim.grains(), sim.physics(), sim.steps(), dir);
  ASSERT_FALSE(files.liggghts_input.empty()) << files.liggghts_skipped;
  const std::vector<std::pair<std::string, std::string>> vars{{"steps", std::to_string(steps)}, {"dump_every", "1"}};
  run_script(liggghts, dir, "state_liggghts.in", "state_liggghts.log", vars);
  run_lmp(lmp, dir, "state", vars);
  const auto ligg = read_dump(dir + "/state_liggghts.dump"), lamm = read_dump(dir + "/state.dump");
  const double th = scene.gravity.angle * std::numbers::pi / 180;
  std::int64_t parted = -1, landed = -1;
  double before = 0, at_landing = 0, lammps_before = 0, lammps_after = 0;
  for (std::int64_t k = 1; k <= steps && (landed < 0 || k <= landed + after); ++k) {
    sim.run(1);
    const Grains& g = sim.grains();
    const double gap = std::sqrt((g.x[0] - g.x[1]) * (g.x[0] - g.x[1]) + (g.y[0] - g.y[1]) * (g.y[0] - g.y[1]) +
                                 (g.z[0] - g.z[1]) * (g.z[0] - g.z[1])) -
                       2 * r;
    if (parted < 0 && gap > 0) parted = k;
    const Frame mine = engine_frame(g);
    const auto diff = [&](const Frame& theirs) {
      return std::hypot(mine[0].f[0] - theirs[0].f[0], mine[0].f[1] - theirs[0].f[1], mine[0].f[2] - theirs[0].f[2]);
    };
    // The contact force alone: the grain's force less its weight (zero in flight).
    const double fc =
        std::hypot(mine[0].f[0] - g.mass[0] * std::sin(th), mine[0].f[1], mine[0].f[2] + g.mass[0] * std::cos(th));
    if (fc == 0) continue;
    const double dl = diff(lamm.at(k)) / fc, dg = diff(ligg.at(k)) / fc;
    if (parted > 0 && landed < 0 && gap < 0) {
      landed = k;
      at_landing = dg;
    }
    if (landed < 0) {
      before = std::max(before, dg);
      lammps_before = std::max(lammps_before, dl);
    } else {
      lammps_after = std::max(lammps_after, dl);
    }
  }
  std::printf(
      "  first contact parts at step %lld, lands at step %lld; |F_peer - F_engine| / |F_contact|: LIGGGHTS up "
      "to %.3e before the landing, %.3e at it; LAMMPS up to %.3e before, %.3e over the %lld steps from it\n",
      static_cast<long long>(parted), static_cast<long long>(landed), before, at_landing, lammps_before, lammps_after,
      static_cast<long long>(after));
  ASSERT_GT(parted, 0) << "the grain never left the base grain";
  ASSERT_GT(landed, parted) << "the grain never landed";
  EXPECT_LT(lammps_before, 1e-9) << "the engine differs from LAMMPS before the re-contact";
  EXPECT_LT(lammps_after, 1e-9) << "the engine differs from LAMMPS at the re-contact: its spring is not a fresh one";
  EXPECT_LT(before, 1e-5) << "LIGGGHTS differs before the re-contact: not only the history";
  EXPECT_GT(at_landing, 1e-2) << "LIGGGHTS started a fresh spring at the re-contact: update README.md";
}

// (4) The flow. From the fixed-base state (friction on), LIGGGHTS and an engine ensemble run
// 1 sqrt(d/g) (20000 steps). The ensemble: the state itself and copies with every flowing grain
// displaced by 1e-6 d in a pseudo-random direction, which parts the trajectories as LIGGGHTS's
// tangential differences do (~1e-6 d after 400 steps). Verdict per quantity: |LIGGGHTS - mean| <=
// 4 sd of the ensemble (for K = 6 identical-physics members, |t| > 4 has a chance of ~1 %; each run
// is deterministic, so a build passes or fails every time).
TEST(LiggghtsParity, MeanFlowAfterOneTimeUnitFixedBase) {
  REQUIRE_LIGGGHTS(liggghts);
  const Scene scene = scene_with(kFixed, kDt);
  const Simulation start = without_history(state_from_run_file(scene, spinup_file("fixed")));
  const std::int64_t steps = 20000;
  const auto dump = run_liggghts(liggghts, start, "flow_fixed", steps, steps);
  ASSERT_EQ(dump.count(steps), 1u);
  const Grains& g0 = start.grains();
  std::map<std::int64_t, double> mass_of;  // by LAMMPS ID
  for (std::size_t k = 0; k < g0.size(); ++k) mass_of[g0.id[k] + 1] = g0.mass[k];
  // Number averages over the flowing grains, as the paper's mean v_x: v_x, translational KE.
  auto mean_vx_ke = [&](const Frame& f) {
    double vx = 0, ke = 0;
    std::size_t n = 0;
    for (std::size_t k = 0; k < f.size(); ++k) {
      if (f[k].type != 1) continue;
      const double m = mass_of.at(f[k].id);
      vx += f[k].v[0];
      ke += 0.5 * m * (f[k].v[0] * f[k].v[0] + f[k].v[1] * f[k].v[1] + f[k].v[2] * f[k].v[2]);
      ++n;
    }
    return std::pair<double, double>{vx / n, ke / n};
  };
  const auto [vx_l, ke_l] = mean_vx_ke(dump.at(steps));
  const auto [vx_0, ke_0] = mean_vx_ke(engine_frame(g0));
  const int members = 6;
  std::vector<double> vx_e, ke_e;
  std::uint64_t state = 0x9E3779B97F4A7C15ull;
  auto uniform = [&state] {  // splitmix64 in [-1, 1)
    state += 0x9E3779B97F4A7C15ull;
    std::uint64_t z = state;
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return static_cast<double>((z ^ (z >> 31)) >> 11) * 0x1.0p-52 - 1.0;
  };
  for (int m = 0; m < members; ++m) {
    Grains g = g0;
    if (m > 0)
      for (std::size_t k = 0; k < g.n_flowing; ++k) {
        double u[3];
        double n2 = 0;
        do {
          for (double& c : u) c = uniform();
          n2 = u[0] * u[0] + u[1] * u[1] + u[2] * u[2];
        } while (n2 > 1 || n2 < 1e-6);
        const double s = 1e-6 / std::sqrt(n2);
        g.x[k] += s * u[0], g.y[k] += s * u[1], g.z[k] += s * u[2];
      }
    Simulation s(std::move(g), start.physics());
    s.set_steps(start.steps());
    s.setup();
    s.run(steps);
    const auto [vx, ke] = mean_vx_ke(engine_frame(s.grains()));
    vx_e.push_back(vx);
    ke_e.push_back(ke);
  }
  auto stats = [](const std::vector<double>& v) {
    const double mean = std::accumulate(v.begin(), v.end(), 0.0) / static_cast<double>(v.size());
    double var = 0;
    for (double x : v) var += (x - mean) * (x - mean);
    return std::pair<double, double>{mean, std::sqrt(var / static_cast<double>(v.size() - 1))};
  };
  const auto [vx_m, vx_sd] = stats(vx_e);
  const auto [ke_m, ke_sd] = stats(ke_e);
  std::printf("[fixed] after %lld steps (t = 1) from mean v_x %.6f, KE %.6f:\n", static_cast<long long>(steps), vx_0,
              ke_0);
  std::printf("  engine ensemble (%d): v_x", members);
  for (double v : vx_e) std::printf(" %.6f", v);
  std::printf("; KE");
  for (double v : ke_e) std::printf(" %.6f", v);
  std::printf("\n  mean v_x: engine %.6f +- %.6f (sd), LIGGGHTS %.6f, t = %.2f\n", vx_m, vx_sd, vx_l,
              (vx_l - vx_m) / vx_sd);
  std::printf("  mean KE:  engine %.6f +- %.6f (sd), LIGGGHTS %.6f, t = %.2f\n", ke_m, ke_sd, ke_l,
              (ke_l - ke_m) / ke_sd);
  ASSERT_GT(vx_sd, 0.0);
  ASSERT_GT(ke_sd, 0.0);
  EXPECT_LE(std::abs(vx_l - vx_m), 4 * vx_sd);
  EXPECT_LE(std::abs(ke_l - ke_m), 4 * ke_sd);
}

}  // namespace

// As PeerRequirement.MissingLammpsFailsUnlessOptedOut, for `liggghts`.
TEST(PeerRequirement, MissingLiggghtsFailsUnlessOptedOut) {
  const char* check = "LiggghtsParity.TangentialLeverArmTwoGrains";
  const ChildRun absent = run_self(check, "PATH=/nonexistent");
  EXPECT_NE(absent.code, 0) << absent.output;
  EXPECT_NE(absent.output.find("LIGGGHTS parity check cannot run: no `liggghts` on PATH"), std::string::npos)
      << absent.output;
  const ChildRun off = run_self(check, "PATH=/nonexistent VIBROCHUTE_PEERS=off");
  EXPECT_EQ(off.code, 0) << off.output;
  EXPECT_NE(off.output.find("[  SKIPPED ]"), std::string::npos) << off.output;
  const ChildRun wrong = run_self(check, "VIBROCHUTE_LIGGGHTS=/nonexistent/liggghts");
  EXPECT_NE(wrong.code, 0) << wrong.output;
  EXPECT_NE(wrong.output.find("VIBROCHUTE_LIGGGHTS=/nonexistent/liggghts: no such file"), std::string::npos)
      << wrong.output;
}
