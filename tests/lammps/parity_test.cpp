// Parity with LAMMPS (pair gran/hooke/history, the engine the paper used) on the paper's own
// scene: (1) forces and torques, (2) trajectories (steady_flow_test.cpp: (3) statistics).
// tests/lammps/README.md derives every tolerance used here.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <numbers>
#include <tuple>

#include "app/export_lammps.hpp"
#include "cases.hpp"
#include "io/lammps_export.hpp"
#include "lammps_harness.hpp"
#include "scene/scene.hpp"
#include "scene/time_step.hpp"

using namespace vibrochute;
using namespace vibrochute::lammps_test;

namespace {

struct HistoryCensus {
  std::size_t contacts = 0, with_history = 0, near_cap = 0;
};
// How much tangential history the engine's open contacts hold: the force parity checks the history
// only if the compared state has springs, many of them at or near the Coulomb cap.
HistoryCensus census(const Simulation& sim) {
  HistoryCensus c;
  const Grains& g = sim.grains();
  const PairList& pl = sim.neighbors().pairs();
  const auto& k = sim.physics().contact;
  for (std::size_t p = 0; p < pl.size(); ++p) {
    const std::uint32_t i = pl.i[p], j = pl.j[p];
    const double dx = g.x[i] - g.x[j] + pl.sx[p], dy = g.y[i] - g.y[j] + pl.sy[p], dz = g.z[i] - g.z[j];
    const double overlap = g.radius[i] + g.radius[j] - std::sqrt(dx * dx + dy * dy + dz * dz);
    if (overlap <= 0) continue;
    ++c.contacts;
    const double h = std::sqrt(pl.hx[p] * pl.hx[p] + pl.hy[p] * pl.hy[p] + pl.hz[p] * pl.hz[p]);
    if (h > 0) ++c.with_history;
    // k_t |s| within 10 % of mu k_n delta (the elastic part of F_n): a census, not a check.
    if (h > 0 && k.kt * h >= 0.9 * k.mu * k.kn * overlap) ++c.near_cap;
  }
  return c;
}

// A text file's lines, comments and the data file's title line left out (they name the source).
std::vector<std::string> content_lines(const std::string& path) {
  std::ifstream in(path);
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);)
    if (!line.empty() && line[0] != '#' && line.rfind("LAMMPS data file", 0) != 0) lines.push_back(line);
  return lines;
}

void print_field(const char* what, const FieldError& e) {
  std::printf("    %-24s max|d| %.3e  max|ref| %.3e  max-rel %.3e  L2-rel %.3e  (worst ID %lld)\n", what, e.max_abs,
              e.max_ref, e.max_rel(), e.l2_rel, static_cast<long long>(e.worst_id));
}

// (1) Forces and torques on every grain: at the set-up evaluation of the exported state (springs
// zero in both engines) and `steps` steps later, when both engines have grown the same springs
// from zero. Norms: max_i |F_i - F_i^L| / max_i |F_i^L| and ||F - F^L||_2 / ||F^L||_2, each <= 1e-9,
// separately for flowing-grain forces, flowing-grain torques and base-grain forces.
void force_parity(const std::string& lmp, const std::string& name, const std::vector<std::string>& sets,
                  double advance_periods) {
  const double dt = 5e-5;  // the paper's time step
  const std::int64_t steps = 400;
  const double tolerance = 1e-9;
  const Scene scene = scene_with(sets, dt);
  Simulation mid = state_from_run_file(scene, spinup_file(name));
  // Off phase zero the script states z_b(t) itself (fix move variable) instead of fix move wiggle.
  if (advance_periods > 0) mid.run(std::llround(advance_periods / scene.vibration.frequency / dt));
  Simulation twin = without_history(mid);
  const Frame f0 = engine_frame(twin.grains());
  const std::string dir = scratch_dir("forces_" + name + (advance_periods > 0 ? "_off_phase" : ""));
  LammpsExportOptions o;
  o.source = "force parity (" + name + ")";
  write_lammps_export(twin.grains(), twin.physics(), twin.steps(), dir, o);
  run_lmp(lmp, dir, "state", {{"steps", std::to_string(steps)}, {"dump_every", std::to_string(steps)}});
  twin.run(steps);
  const Frame fN = engine_frame(twin.grains());
  const auto dump = read_dump(dir + "/state.dump");
  ASSERT_EQ(dump.count(0), 1u);
  ASSERT_EQ(dump.count(steps), 1u);

  const HistoryCensus c = census(twin);
  std::printf(
      "[%s] engine step %lld (base phase %.3f rad) + %lld steps at dt = %g: %zu contacts, %zu with a "
      "tangential spring, %zu near the Coulomb cap\n",
      name.c_str(), static_cast<long long>(mid.steps()), std::fmod(scene.omega() * mid.time(), 2 * std::numbers::pi),
      static_cast<long long>(steps), dt, c.contacts, c.with_history, c.near_cap);
  EXPECT_GT(c.contacts, 50u) << "the state is not a flowing bed in contact";
  EXPECT_GT(c.with_history, c.contacts / 2) << "too few springs for the check to test the history";
  EXPECT_GT(c.near_cap, 0u) << "no contact near the Coulomb cap: the sliding branch was not tested";

  for (const auto& [label, mine, theirs] :
       {std::tuple{"set-up (springs zero)", &f0, &dump.at(0)}, std::tuple{"after the steps", &fN, &dump.at(steps)}}) {
    std::printf("  %s\n", label);
    const auto ff = compare(*mine, *theirs, Field::f, 1, scene.box);
    const auto tf = compare(*mine, *theirs, Field::t, 1, scene.box);
    const auto fb = compare(*mine, *theirs, Field::f, 2, scene.box);
    print_field("force, flowing grains", ff);
    print_field("torque, flowing grains", tf);
    print_field("force, base grains", fb);
    for (const auto* e : {&ff, &tf, &fb}) {
      EXPECT_LE(e->max_rel(), tolerance) << label;
      EXPECT_LE(e->l2_rel, tolerance) << label;
    }
    EXPECT_GT(ff.max_ref, 0.0);
    EXPECT_GT(fb.max_ref, 0.0) << "no base contact: the base was not tested";
  }
  EXPECT_GT(compare(fN, dump.at(steps), Field::t, 1, scene.box).max_ref, 0.0) << "no torque: no tangential force";
}

// (2) Trajectories from the same state for 2000 steps. Round-off (different summation orders,
// periodic images formed differently) starts the two apart by a few ulp and chaos amplifies it.
// Tolerance on the flowing grains, every 50 steps (README.md derives it):
//   |dx| <= eps0 exp(lambda t),  |dv| <= omega0 eps0 exp(lambda t),  |dw| <= omega0 eps0 exp(lambda t) / r_min,
// eps0 = 32 ulp(L), t = n dt, omega0 the stiffest contact's frequency, and lambda = 80 per sqrt(d/g):
// 1.5 times the growth rate measured on both states (54 and 53, the flow's largest Lyapunov exponent),
// which leaves a margin of 6.6-140 at every dump. The measured rate itself must stay below 100 (twice
// the measured one). The older bound, one e-fold per collision time (1/t_c = 236), allowed 4.9e-4 d at
// step 2000, 10^8 times the measured 1.4e-12: gamma_n x (1 + 1e-9) in LAMMPS passed it, where this
// envelope fails gamma_n x (1 + 1e-10).
constexpr double kEnvelopeRate = 80;  // per sqrt(d/g)
constexpr double kGrowthBound = 100;  // per sqrt(d/g)
void trajectory_parity(const std::string& lmp, const std::string& name, const std::vector<std::string>& sets) {
  const double dt = 5e-5;
  const std::int64_t steps = 2000, every = 50;
  const Scene scene = scene_with(sets, dt);
  const auto advice = advise_time_step(scene);
  const double L = std::max(scene.box.length, scene.box.width);
  const double eps0 = 32 * (std::nextafter(L, INFINITY) - L);
  const double r_min = 0.5 * scene.grains.diameter * (1 - scene.grains.polydispersity);
  const double t_c = advice.collision_time, omega0 = advice.omega0;

  Simulation twin = without_history(state_from_run_file(scene, spinup_file(name)));
  const std::string dir = scratch_dir("trajectory_" + name);
  write_lammps_export(twin.grains(), twin.physics(), twin.steps(), dir);
  run_lmp(lmp, dir, "state", {{"steps", std::to_string(steps)}, {"dump_every", std::to_string(every)}});
  const auto dump = read_dump(dir + "/state.dump");

  std::printf("[%s] trajectories: t_c = %.4g, omega0 = %.4g, eps0 = %.3g d\n", name.c_str(), t_c, omega0, eps0);
  std::printf("[%s]  step   max|dx| (d)  tol       max|dv|     tol       max|dw|     tol       force L2-rel\n",
              name.c_str());
  std::vector<std::pair<double, double>> growth;  // (t, phase-space error)
  for (std::int64_t k = 0; k <= steps; k += every) {
    if (k > 0) twin.run(every);
    ASSERT_EQ(dump.count(k), 1u) << "no LAMMPS frame at step " << k;
    const Frame mine = engine_frame(twin.grains());
    const auto& theirs = dump.at(k);
    const auto ex = compare(mine, theirs, Field::x, 1, scene.box);
    const auto ev = compare(mine, theirs, Field::v, 1, scene.box);
    const auto ew = compare(mine, theirs, Field::w, 1, scene.box);
    const auto ef = compare(mine, theirs, Field::f, 1, scene.box);
    const double t = static_cast<double>(k) * dt;
    const double tol_x = eps0 * std::exp(kEnvelopeRate * t), tol_v = omega0 * tol_x, tol_w = tol_v / r_min;
    std::printf("[%s] %5lld   %.3e   %.2e  %.3e   %.2e  %.3e   %.2e  %.3e\n", name.c_str(), static_cast<long long>(k),
                ex.max_abs, tol_x, ev.max_abs, tol_v, ew.max_abs, tol_w, ef.l2_rel);
    EXPECT_LE(ex.max_abs, tol_x) << "positions at step " << k;
    EXPECT_LE(ev.max_abs, tol_v) << "velocities at step " << k;
    EXPECT_LE(ew.max_abs, tol_w) << "angular velocities at step " << k;
    const double err = std::max({ex.max_abs, ev.max_abs / omega0, ew.max_abs * r_min / omega0});
    if (k >= 10 * every && err > 0) growth.emplace_back(t, std::log(err));
  }
  // Least-squares growth rate of log(error) over the second half of the interval and more.
  ASSERT_GE(growth.size(), 3u);
  double st = 0, se = 0, stt = 0, ste = 0;
  for (const auto& [t, e] : growth) st += t, se += e, stt += t * t, ste += t * e;
  const double n = static_cast<double>(growth.size());
  const double rate = (n * ste - st * se) / (n * stt - st * st);
  std::printf(
      "[%s] measured error growth rate %.4g per sqrt(d/g) (e-folding time %.3g = %.2f t_c); bound %.4g "
      "(envelope %.4g; one e-fold per t_c would be %.4g)\n",
      name.c_str(), rate, 1 / rate, 1 / rate / t_c, kGrowthBound, kEnvelopeRate, 1 / t_c);
  EXPECT_LT(rate, kGrowthBound);
}

// The CLI's own files: `vibrochute export-lammps --time T --save-state S` in the fixture wrote the
// LAMMPS files of the state it saved; they equal what the library writes for S reloaded (the
// round trip --save-state -> --from is exact), and LAMMPS runs them to the engine's forces.
void cli_export_parity(const std::string& lmp, const std::string& name, const std::vector<std::string>& sets) {
  const Scene scene = scene_with(sets, 2e-4);  // the fixture's time step
  Simulation twin = without_history(state_from_run_file(scene, spinup_file(name)));
  const std::string cli_dir = std::string(VIBROCHUTE_LAMMPS_WORK) + "/spinup_" + name;
  const std::string mine = scratch_dir("export_" + name);
  write_lammps_export(twin.grains(), twin.physics(), twin.steps(), mine);
  for (const char* file : {"state.data", "state.mass", "state.in"})
    EXPECT_EQ(content_lines(mine + "/" + file), content_lines(cli_dir + "/" + file)) << file << " differs";
  const std::int64_t steps = 100;
  run_lmp(lmp, cli_dir, "state", {{"steps", std::to_string(steps)}});
  twin.run(steps);
  const auto dump = read_dump(cli_dir + "/state.dump");
  ASSERT_EQ(dump.count(steps), 1u);
  const auto e = compare(engine_frame(twin.grains()), dump.at(steps), Field::f, 0, scene.box);
  print_field("force, all grains", e);
  EXPECT_LE(e.l2_rel, 1e-9);
}

}  // namespace

TEST(LammpsParity, ForcesAndTorquesFixedBase) {
  REQUIRE_LMP(lmp);
  force_parity(lmp, "fixed", kFixed, 0);
}

TEST(LammpsParity, ForcesAndTorquesVibratedBase) {
  REQUIRE_LMP(lmp);
  force_parity(lmp, "vibrated", kVibrated, 0);
}

TEST(LammpsParity, ForcesAndTorquesVibratedBaseOffPhase) {
  REQUIRE_LMP(lmp);
  force_parity(lmp, "vibrated", kVibrated, 0.3);
}

TEST(LammpsParity, TrajectoriesFixedBase) {
  REQUIRE_LMP(lmp);
  trajectory_parity(lmp, "fixed", kFixed);
}

TEST(LammpsParity, TrajectoriesVibratedBase) {
  REQUIRE_LMP(lmp);
  trajectory_parity(lmp, "vibrated", kVibrated);
}

TEST(LammpsParity, CliExportFixedBase) {
  REQUIRE_LMP(lmp);
  cli_export_parity(lmp, "fixed", kFixed);
}

TEST(LammpsParity, CliExportVibratedBase) {
  REQUIRE_LMP(lmp);
  cli_export_parity(lmp, "vibrated", kVibrated);
}

// Without `lmp` a parity check fails (a missing peer must not pass `make test`), unless the user opts
// out with VIBROCHUTE_PEERS=off; VIBROCHUTE_LMP naming no file is an error, never a skip.
TEST(PeerRequirement, MissingLammpsFailsUnlessOptedOut) {
  const char* check = "LammpsParity.CliExportFixedBase";
  const ChildRun absent = run_self(check, "PATH=/nonexistent");
  EXPECT_NE(absent.code, 0) << absent.output;
  EXPECT_NE(absent.output.find("LAMMPS parity check cannot run: no `lmp` on PATH"), std::string::npos) << absent.output;
  const ChildRun off = run_self(check, "PATH=/nonexistent VIBROCHUTE_PEERS=off");
  EXPECT_EQ(off.code, 0) << off.output;
  EXPECT_NE(off.output.find("[  SKIPPED ]"), std::string::npos) << off.output;
  const ChildRun wrong = run_self(check, "VIBROCHUTE_LMP=/nonexistent/lmp");
  EXPECT_NE(wrong.code, 0) << wrong.output;
  EXPECT_NE(wrong.output.find("VIBROCHUTE_LMP=/nonexistent/lmp: no such file"), std::string::npos) << wrong.output;
  const ChildRun wrong_off = run_self(check, "VIBROCHUTE_LMP=/nonexistent/lmp VIBROCHUTE_PEERS=off");
  EXPECT_NE(wrong_off.code, 0) << "a mistyped VIBROCHUTE_LMP is an error even when opted out: " << wrong_off.output;
}
