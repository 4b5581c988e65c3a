#include "steady_flow.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <future>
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
    kr += 0.5 * 0.4 * g.mass[k] * g.radius[k] * g.radius[k] * (g.wx[k] * g.wx[k] + g.wy[k] * g.wy[k] + g.wz[k] * g.wz[k]);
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
            {{"steps", std::to_string(total)}, {"series_every", std::to_string(every)}, {"dump_every", std::to_string(total)}});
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
    throw std::runtime_error("LAMMPS series holds " + std::to_string(theirs[0].size()) + " samples in the window, the engine " +
                             std::to_string(ours[0].size()));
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
  std::printf("  window %.4g sqrt(d/g) after %.4g of shared start, %zu samples every %.4g, %zu batch means; "
              "engine %.1f s, LAMMPS %.1f s (wall)\n",
              spec.window, spec.skip, res.samples, spec.sample_interval, spec.batches, res.engine_seconds,
              res.lammps_seconds);
  std::printf("  %-30s %12s %10s %12s %10s %10s %6s  %s\n", "quantity", "vibrochute", "+-", "LAMMPS", "+-",
              "combined", "z", "verdict");
  for (const auto& r : res.rows)
    std::printf("  %-30s %12.6g %10.3g %12.6g %10.3g %10.3g %6.2f  %s\n", r.quantity.c_str(), r.ours.mean, r.ours.se,
                r.theirs.mean, r.theirs.se, r.combined_se, r.z, r.agrees ? "agree" : "DISAGREE");
  std::printf("  verdict: |difference| <= %.3g combined standard errors\n", spec.z_max);
}

}  // namespace vibrochute::lammps_test
