// Sampling inside a run and `reduce` on the run file: the snapshots sit at the paper's intervals and
// phases, Q from the profiles equals Q from the grains' velocities, the tables are gnuplot-ready,
// and Q_n pairs a vibrated run with its fixed-base partner.
#include <gtest/gtest.h>

#include <cctype>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>

#include "app/reduce.hpp"
#include "app/run.hpp"
#include "core/hdf5_file.hpp"
#include "scene/scene.hpp"

using namespace vibrochute;

namespace {

std::string temp(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() / "vibrochute_reduce_test";
  std::filesystem::create_directories(dir);
  return (dir / name).string();
}

// A short, small run sampled from a fixed time (not yet steady: this tests the bookkeeping).
std::string small_run(const std::string& name, const std::vector<std::string>& extra) {
  std::vector<std::string> sets{"box.length=5",       "box.width=5",         "grains.count=250",
                                "base.bed_count=150", "run.dt=8e-5",         "run.duration=40",
                                "steady.mode=fixed",  "steady.start_time=6", "run.progress=off"};
  sets.insert(sets.end(), extra.begin(), extra.end());
  const std::string out = temp(name + ".h5");
  run_scene(load_scene(VIBROCHUTE_SOURCE_DIR "/campaigns/scenes/paper.toml", sets), RunOptions{out, "test"});
  return out;
}

// The numeric rows of a .dat table (comment lines skipped), each split into cells.
std::vector<std::vector<std::string>> rows_of(const std::string& path) {
  std::ifstream in(path);
  EXPECT_TRUE(in.good()) << path;
  std::vector<std::vector<std::string>> rows;
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream s(line);
    std::vector<std::string> cells;
    for (std::string c; s >> c;) cells.push_back(c);
    rows.push_back(cells);
  }
  return rows;
}

}  // namespace

TEST(ReduceRun, FixedBaseSnapshotsProfilesAndTables) {
  const std::string path = small_run("fixed", {"sampling.snapshots=200", "sampling.interval_steps=250"});
  {
    auto f = H5File::open(path);
    const auto step = f.read_ints("/samples/step");
    ASSERT_EQ(step.size(), 200u);
    for (std::size_t k = 1; k < step.size(); ++k) EXPECT_EQ(step[k] - step[k - 1], 250);
    EXPECT_EQ(f.read_int_attr("/samples", "complete"), 1);
    EXPECT_EQ(f.read_string_attr("/steady", "verdict"), "fixed");
  }
  ReduceOptions o;
  o.to = temp("fixed_out");
  o.quiet = true;
  const auto runs = reduce_runs({path}, o);
  ASSERT_EQ(runs.size(), 1u);
  const ReducedRun& r = runs[0];
  auto f = H5File::open(path);
  // Q from the profiles (the bins) equals the grains' own sum_i V_i c_xi = sum m c_x / rho, per
  // snapshot and on average, to round-off: no grain left the bins.
  const auto flux = f.read_doubles("/samples/flux");
  double mean_flux = 0;
  for (double q : flux) mean_flux += q / static_cast<double>(flux.size());
  EXPECT_NEAR(r.flow.Q, mean_flux, 1e-12 * std::abs(mean_flux));
  double q_profile = 0;
  for (double q : r.profile.Qx.value) q_profile += std::isfinite(q) ? q * 0.5 : 0.0;
  EXPECT_NEAR(q_profile, mean_flux, 1e-11 * std::abs(mean_flux));
  EXPECT_NEAR(f.read_double_attr("/reduced/summary", "Q"), r.flow.Q, 1e-9 * std::abs(r.flow.Q));
  EXPECT_GT(r.flow.Q, 0);
  // A 10 d layer: the free surface lies a little above 2 d (base) + 10 d / phi-ish, phi near 0.55.
  EXPECT_GT(r.flow.H, 8.0);
  EXPECT_LT(r.flow.H, 16.0);
  EXPECT_GT(r.flow.phi_bulk, 0.45);
  EXPECT_LT(r.flow.phi_bulk, 0.7);
  EXPECT_EQ(r.flow.snapshots, 200u);
  EXPECT_GE(r.flow.batches, 10u);

  // Tables: every row of a table has as many cells as its header names columns; z starts at 1.75.
  const auto profile = rows_of(o.to + "/fixed.profile.dat");
  ASSERT_FALSE(profile.empty());
  EXPECT_EQ(profile[0][0], "1.75");
  for (const auto& row : profile) EXPECT_EQ(row.size(), profile[0].size());
  EXPECT_EQ(profile[0].size(), 1 + 3 * 14 + 2u);
  const auto summary = rows_of(o.to + "/summary.dat");
  ASSERT_EQ(summary.size(), 1u);
  EXPECT_EQ(summary[0][0], "fixed");
  EXPECT_NEAR(std::stod(summary[0][6]), r.flow.Q, 1e-8 * r.flow.Q);  // column 7: Q
  EXPECT_FALSE(rows_of(o.to + "/fixed.timeseries.dat").empty());
  EXPECT_FALSE(rows_of(o.to + "/fixed.bagnold.dat").empty());
  EXPECT_TRUE(f.exists("/reduced/profile/vx_se"));
  EXPECT_TRUE(f.exists("/reduced/bagnold/generalised/residual"));
}

TEST(ReduceRun, VibratedSnapshotsSitAtEqualPhasesAndPairWithTheFixedBase) {
  const double A = 0.1, freq = 3.0;
  const std::string vib = small_run(
      "vibrated", {"vibration.amplitude=0.1", "vibration.frequency=3", "sampling.snapshots=400", "sampling.phases=40"});
  const std::string fixed = small_run("partner", {"sampling.snapshots=200", "sampling.interval_steps=250"});
  {
    auto f = H5File::open(vib);
    const auto phase = f.read_doubles("/samples/phase");
    const auto index = f.read_ints("/samples/phase_index");
    const auto zb = f.read_doubles("/samples/base_offset");
    ASSERT_EQ(phase.size(), 400u);
    for (std::size_t k = 0; k < phase.size(); ++k) {
      EXPECT_EQ(index[k], static_cast<std::int64_t>(k % 40));
      // Within half a step of the nominal phase k / 40 (f dt / 2 = 1.2e-4 cycles).
      double d = phase[k] - static_cast<double>(index[k]) / 40.0;
      d -= std::round(d);
      EXPECT_LE(std::abs(d), 0.5 * freq * 8e-5 + 1e-9) << k;
      EXPECT_NEAR(zb[k], A * std::sin(2 * std::numbers::pi * phase[k]), 1e-9);
    }
  }
  ReduceOptions o;
  o.to = temp("vib_out");
  o.quiet = true;
  const auto runs = reduce_runs({fixed, vib}, o);
  ASSERT_EQ(runs.size(), 2u);
  const ReducedRun& v = runs[1];
  EXPECT_EQ(v.fixed_label, "partner");
  EXPECT_NEAR(v.Q_n, v.flow.Q / runs[0].flow.Q, 1e-12 * v.Q_n);
  EXPECT_NEAR(v.scene.S(), A * A * std::pow(2 * std::numbers::pi * freq, 2), 1e-12);
  EXPECT_NEAR(v.scene.Gamma(), A * std::pow(2 * std::numbers::pi * freq, 2), 1e-12);
  ASSERT_EQ(v.phases.phases, 40u);
  for (const auto& p : v.phases.profile) EXPECT_EQ(p.snapshots, 10u);
  // The phase table: 40 blocks (gnuplot indices), one row per bin from 1.75 d in each.
  std::ifstream in(o.to + "/vibrated.phase.dat");
  std::string line;
  int blocks = 0;
  while (std::getline(in, line))
    if (line.rfind("# phase ", 0) == 0 && std::isdigit(static_cast<unsigned char>(line[8]))) ++blocks;
  EXPECT_EQ(blocks, 40);
  auto f = H5File::open(vib);
  std::vector<std::size_t> dims;
  f.read_doubles("/reduced/phase/vx", &dims);
  ASSERT_EQ(dims.size(), 2u);
  EXPECT_EQ(dims[0], 40u);
}

TEST(ReduceRun, RunWithoutSamplingGivesTheTimeSeriesOnly) {
  const std::string path = small_run("off", {"steady.mode=off", "run.duration=2"});
  ReduceOptions o;
  o.to = temp("off_out");
  o.quiet = true;
  const auto runs = reduce_runs({path}, o);
  ASSERT_EQ(runs.size(), 1u);
  EXPECT_FALSE(runs[0].has_samples);
  EXPECT_EQ(runs[0].verdict, "off");
  EXPECT_EQ(rows_of(o.to + "/off.timeseries.dat").size(), 21u);  // t = 0, 0.1, ..., 2
  EXPECT_FALSE(std::filesystem::exists(o.to + "/off.profile.dat"));
  EXPECT_EQ(rows_of(o.to + "/summary.dat").size(), 1u);
}
