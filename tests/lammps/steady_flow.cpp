#include "steady_flow.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <future>
#include <sstream>
#include <stdexcept>

#include "app/export_lammps.hpp"
#include "io/lammps_export.hpp"

namespace vibrochute::lammps_test {
namespace {

constexpr const char* kQuantities[] = {"mean v_x (sqrt(gd))", "transl. KE / grain (m_d g d)",
                                       "rot. KE / grain (m_d g d)", "mean height z (d)"};
constexpr std::size_t kNq = 4;

// The same averages the exported script computes (io/lammps_export.cpp): number averages over
// the flowing grains.
std::array<double, kNq> sample(const Grains& g) {
  double vx = 0, ke = 0, kr = 0, z = 0;
  for (std::size_t k = 0; k < g.n_flowing; ++k) {
    vx += g.vx[k];
    ke += 0.5 * g.mass[k] * (g.vx[k] * g.vx[k] + g.vy[k] * g.vy[k] + g.vz[k] * g.vz[k]);
    kr +=
        0.5 * 0.4 * g.mass[k] * g.radius[k] * g.radius[k] * (g.wx[k] * g.wx[k] + g.wy[k] * g.wy[k] + g.wz[k] * g.wz[k]);
    z += g.z[k];
  }
  const double n = static_cast<double>(g.n_flowing);
  return {vx / n, ke / n, kr / n, z / n};
}

}  // namespace

bool SteadyFlowResult::all_agree() const {
  for (const auto& r : rows)
    if (!r.agrees) return false;
  return !rows.empty();
}

SteadyFlowResult compare_steady_flow(const std::string& lmp, const Simulation& start, const SteadyFlowSpec& spec,
                                     const std::string& lammps_dir) {
  const double dt = start.physics().dt;
  const auto every = std::llround(spec.sample_interval / dt);
  const auto skip_steps = std::llround(spec.skip / dt);
  const auto total = skip_steps + std::llround(spec.window / dt);
  if (every < 1 || std::abs(every * dt - spec.sample_interval) > 1e-9 * spec.sample_interval)
    throw std::invalid_argument("sample_interval must be a whole number of steps");
  Simulation twin = without_history(start);
  const std::string dir = lammps_dir.empty() ? scratch_dir("steady_" + spec.name) : lammps_dir;
  if (lammps_dir.empty()) {
    LammpsExportOptions o;
    o.source = "steady-flow comparison (" + spec.name + ")";
    write_lammps_export(twin.grains(), twin.physics(), twin.steps(), dir, o);
  }

  SteadyFlowResult result;
  // Both engines at once: LAMMPS in its own process, the engine here.
  auto lammps = std::async(std::launch::async, [&] {
    const auto t0 = std::chrono::steady_clock::now();
    run_lmp(lmp, dir, "state",
            {{"steps", std::to_string(total)},
             {"series_every", std::to_string(every)},
             {"dump_every", std::to_string(total)}});
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  });
  std::array<std::vector<double>, kNq> ours;
  const auto t0 = std::chrono::steady_clock::now();
  for (std::int64_t s = every; s <= total; s += every) {
    twin.run(every);
    if (s <= skip_steps) continue;
    const auto q = sample(twin.grains());
    for (std::size_t i = 0; i < kNq; ++i) ours[i].push_back(q[i]);
  }
  result.engine_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  result.lammps_seconds = lammps.get();

  std::array<std::vector<double>, kNq> theirs;
  for (const auto& row : read_series(dir + "/state.series")) {
    if (row.step <= skip_steps || row.step > total) continue;
    if (row.values.size() != kNq) throw std::runtime_error(dir + "/state.series: expected 4 values per row");
    for (std::size_t i = 0; i < kNq; ++i) theirs[i].push_back(row.values[i]);
  }
  if (theirs[0].size() != ours[0].size())
    throw std::runtime_error("LAMMPS series holds " + std::to_string(theirs[0].size()) +
                             " samples in the window, the engine " + std::to_string(ours[0].size()));
  result.samples = ours[0].size();
  for (std::size_t i = 0; i < kNq; ++i) {
    QuantityRow r;
    r.quantity = kQuantities[i];
    r.ours = batch_mean(ours[i], spec.batches);
    r.theirs = batch_mean(theirs[i], spec.batches);
    r.combined_se = std::hypot(r.ours.se, r.theirs.se);
    r.z = std::abs(r.ours.mean - r.theirs.mean) / r.combined_se;
    r.agrees = std::isfinite(r.z) && r.z <= spec.z_max;
    result.rows.push_back(r);
  }
  return result;
}

void print_table(const std::string& title, const SteadyFlowSpec& spec, const SteadyFlowResult& res) {
  std::printf("\n%s\n", title.c_str());
  std::printf(
      "  window %.4g sqrt(d/g) after %.4g of shared start, %zu samples every %.4g, %zu batch means; "
      "engine %.1f s, LAMMPS %.1f s (wall)\n",
      spec.window, spec.skip, res.samples, spec.sample_interval, spec.batches, res.engine_seconds, res.lammps_seconds);
  std::printf("  %-30s %12s %10s %12s %10s %10s %6s  %s\n", "quantity", "vibrochute", "+-", "LAMMPS", "+-", "combined",
              "z", "verdict");
  for (const auto& r : res.rows)
    std::printf("  %-30s %12.6g %10.3g %12.6g %10.3g %10.3g %6.2f  %s\n", r.quantity.c_str(), r.ours.mean, r.ours.se,
                r.theirs.mean, r.theirs.se, r.combined_se, r.z, r.agrees ? "agree" : "DISAGREE");
  std::printf("  verdict: |difference| <= %.3g combined standard errors\n", spec.z_max);
}

namespace {

// Member m > 0 of an ensemble: every flowing grain displaced by 1e-6 d in a pseudo-random direction
// (splitmix64 seeded by m, so a member is the same in every run).
Grains displaced(const Grains& start, int member) {
  Grains g = start;
  if (member == 0) return g;
  std::uint64_t state = 0x9E3779B97F4A7C15ull * static_cast<std::uint64_t>(member);
  auto uniform = [&state] {  // in [-1, 1)
    state += 0x9E3779B97F4A7C15ull;
    std::uint64_t z = state;
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return static_cast<double>((z ^ (z >> 31)) >> 11) * 0x1.0p-52 - 1.0;
  };
  for (std::size_t k = 0; k < g.n_flowing; ++k) {
    double u[3], n2 = 0;
    do {
      for (double& c : u) c = uniform();
      n2 = u[0] * u[0] + u[1] * u[1] + u[2] * u[2];
    } while (n2 > 1 || n2 < 1e-6);
    const double s = 1e-6 / std::sqrt(n2);
    g.x[k] += s * u[0], g.y[k] += s * u[1], g.z[k] += s * u[2];
  }
  return g;
}

double mean_of(const std::vector<double>& x) {
  double s = 0;
  for (double v : x) s += v;
  return s / static_cast<double>(x.size());
}

double sd_of(const std::vector<double>& x) {
  const double m = mean_of(x);
  double s = 0;
  for (double v : x) s += (v - m) * (v - m);
  return std::sqrt(s / static_cast<double>(x.size() - 1));
}

}  // namespace

EnsembleFlowResult compare_flow_ensembles(const std::string& lmp, const Simulation& start, const EnsembleFlowSpec& spec,
                                          const std::pair<std::string, std::string>& lammps_mutation) {
  const double dt = start.physics().dt;
  const auto every = std::llround(spec.sample_interval / dt);
  const auto skip_steps = std::llround(spec.skip / dt);
  const auto total = skip_steps + std::llround(spec.window / dt);
  if (every < 1 || std::abs(every * dt - spec.sample_interval) > 1e-9 * spec.sample_interval)
    throw std::invalid_argument("sample_interval must be a whole number of steps");
  if (spec.members < 2) throw std::invalid_argument("an ensemble needs at least two members");
  const Simulation twin = without_history(start);
  std::vector<std::string> dirs;
  for (int m = 0; m < spec.members; ++m) {
    dirs.push_back(scratch_dir("ensemble_" + spec.name + "_" + std::to_string(m)));
    LammpsExportOptions o;
    o.source = "flow ensemble (" + spec.name + "), member " + std::to_string(m);
    write_lammps_export(displaced(twin.grains(), m), twin.physics(), twin.steps(), dirs.back(), o);
    if (!lammps_mutation.first.empty()) {
      std::ifstream in(dirs.back() + "/state.in");
      std::stringstream text;
      text << in.rdbuf();
      std::string script = text.str();
      const auto at = script.find(lammps_mutation.first);
      if (at == std::string::npos)
        throw std::runtime_error("mutation: '" + lammps_mutation.first + "' not in state.in");
      script.replace(at, lammps_mutation.first.size(), lammps_mutation.second);
      std::ofstream(dirs.back() + "/state.in") << script;
    }
  }
  // LAMMPS's members one after the other in their own processes while the engine's run here.
  auto lammps = std::async(std::launch::async, [&] {
    const auto t0 = std::chrono::steady_clock::now();
    for (const auto& dir : dirs)
      run_lmp(lmp, dir, "state",
              {{"steps", std::to_string(total)},
               {"series_every", std::to_string(every)},
               {"dump_every", std::to_string(total)}});
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  });
  std::array<std::vector<double>, kNq> ours, theirs;  // per quantity, one window mean per member
  const auto t0 = std::chrono::steady_clock::now();
  for (int m = 0; m < spec.members; ++m) {
    Simulation sim(displaced(twin.grains(), m), twin.physics());
    sim.set_steps(twin.steps());
    sim.setup();
    std::array<double, kNq> sum{};
    std::size_t n = 0;
    for (std::int64_t s = every; s <= total; s += every) {
      sim.run(every);
      if (s <= skip_steps) continue;
      const auto q = sample(sim.grains());
      for (std::size_t i = 0; i < kNq; ++i) sum[i] += q[i];
      ++n;
    }
    for (std::size_t i = 0; i < kNq; ++i) ours[i].push_back(sum[i] / static_cast<double>(n));
  }
  EnsembleFlowResult result;
  result.engine_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  result.lammps_seconds = lammps.get();
  for (const auto& dir : dirs) {
    std::array<double, kNq> sum{};
    std::size_t n = 0;
    for (const auto& row : read_series(dir + "/state.series")) {
      if (row.step <= skip_steps || row.step > total) continue;
      if (row.values.size() != kNq) throw std::runtime_error(dir + "/state.series: expected 4 values per row");
      for (std::size_t i = 0; i < kNq; ++i) sum[i] += row.values[i];
      ++n;
    }
    if (n == 0) throw std::runtime_error(dir + "/state.series: no sample in the window");
    for (std::size_t i = 0; i < kNq; ++i) theirs[i].push_back(sum[i] / static_cast<double>(n));
  }
  const double k = spec.members;
  for (std::size_t i = 0; i < kNq; ++i) {
    EnsembleRow r;
    r.quantity = kQuantities[i];
    r.ours = mean_of(ours[i]), r.ours_sd = sd_of(ours[i]);
    r.theirs = mean_of(theirs[i]), r.theirs_sd = sd_of(theirs[i]);
    const double se = std::sqrt((r.ours_sd * r.ours_sd + r.theirs_sd * r.theirs_sd) / 2 * (2 / k));
    r.t = (r.ours - r.theirs) / se;
    r.resolution = spec.t_max * se;
    r.agrees = std::isfinite(r.t) && std::abs(r.t) <= spec.t_max;
    result.rows.push_back(r);
  }
  return result;
}

void print_table(const std::string& title, const EnsembleFlowSpec& spec, const EnsembleFlowResult& res) {
  std::printf("\n%s\n", title.c_str());
  std::printf(
      "  %d members per engine, window %.4g sqrt(d/g) after %.4g of shared start, a sample every %.4g; "
      "engine %.1f s, LAMMPS %.1f s (wall)\n",
      spec.members, spec.window, spec.skip, spec.sample_interval, res.engine_seconds, res.lammps_seconds);
  std::printf("  %-30s %12s %10s %12s %10s %11s %6s  %s\n", "quantity", "vibrochute", "sd", "LAMMPS", "sd",
              "resolution", "t", "verdict");
  for (const auto& r : res.rows)
    std::printf("  %-30s %12.6g %10.3g %12.6g %10.3g %11.3g %6.2f  %s\n", r.quantity.c_str(), r.ours, r.ours_sd,
                r.theirs, r.theirs_sd, r.resolution, r.t, r.agrees ? "agree" : "DISAGREE");
  std::printf(
      "  verdict: |t| <= %.3g (two-sample t of the members' window means, pooled variance); resolution: the "
      "difference of means at |t| = %.3g\n",
      spec.t_max, spec.t_max);
}

}  // namespace vibrochute::lammps_test
