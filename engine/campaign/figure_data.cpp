#include "campaign/figure_data.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <stdexcept>

#include "campaign/status.hpp"
#include "io/hdf5_file.hpp"
#include "io/version.hpp"

namespace vibrochute {
namespace fs = std::filesystem;

namespace {

std::ofstream open_table(const std::string& path, const std::string& title, const Plan& plan) {
  std::ofstream out(path);
  if (!out) throw std::runtime_error(path + ": cannot write");
  out << "# " << title << "\n# figure " << plan.manifest.figure << ", tier " << plan.tier.name << ", vibrochute "
      << engine_version() << " (" << git_hash() << ")\n";
  out.precision(10);
  return out;
}

void write_timeseries(const H5File& f, const std::string& path, const Plan& plan, const ResolvedCase& c) {
  const auto t = f.read_doubles("/timeseries/t");
  const auto v = f.read_doubles("/timeseries/mean_vx");
  auto out = open_table(path, "mean velocity of the flowing grains: " + c.spec.label, plan);
  out << "# t[sqrt(d/g)] mean_vx[sqrt(gd)]\n";
  for (std::size_t k = 0; k < t.size(); ++k) out << t[k] << " " << v[k] << "\n";
}

void write_snapshot(const H5File& f, const std::string& path, const Plan& plan, const ResolvedCase& c) {
  const auto pos = f.read_doubles("/final/position");
  const auto rad = f.read_doubles("/final/radius");
  const auto base = f.read_doubles("/base/position");
  const auto brad = f.read_doubles("/base/radius");
  const double offset = f.read_double_attr("/final", "base_offset");
  auto out = open_table(path, "final state of " + c.spec.label, plan);
  out << "# x[d] y[d] z[d] radius[d] kind(0 flowing, 1 base)\n";
  for (std::size_t k = 0; k < rad.size(); ++k)
    out << pos[3 * k] << " " << pos[3 * k + 1] << " " << pos[3 * k + 2] << " " << rad[k] << " 0\n";
  for (std::size_t k = 0; k < brad.size(); ++k)
    out << base[3 * k] << " " << base[3 * k + 1] << " " << base[3 * k + 2] + offset << " " << brad[k] << " 1\n";
}

}  // namespace

void write_figure_data(const Plan& plan, const std::string& dir) {
  fs::create_directories(dir);
  std::map<std::string, int> index_in_series;
  auto cases = open_table(dir + "/cases.dat", plan.manifest.description, plan);
  cases << "# series k theta[deg] A[d] f[f_g] S Gamma file_stem case_id\n";
  bool first = true;
  for (const auto& c : plan.cases) {
    const int k = ++index_in_series[c.spec.series];
    const std::string stem = c.spec.series + "-" + std::to_string(k);
    if (case_state(c.dir) != CaseState::done)
      throw std::runtime_error(c.dir + ": run not finished (" + state_name(case_state(c.dir)) + ")");
    const auto f = H5File::open(run_file(c.dir));
    write_timeseries(f, dir + "/" + stem + ".ts.dat", plan, c);
    if (first) write_snapshot(f, dir + "/snapshot.dat", plan, c);
    first = false;
    const double A = c.scene.vibration.amplitude, w = c.scene.omega(), g = c.scene.gravity.magnitude;
    const double S = c.scene.vibrated() ? A * A * w * w / g : 0, Gamma = c.scene.vibrated() ? A * w * w / g : 0;
    cases << c.spec.series << " " << k << " " << c.scene.gravity.angle << " " << A << " " << c.scene.vibration.frequency
          << " " << S << " " << Gamma << " " << stem << " " << c.id << "\n";
  }
  std::ofstream gp(dir + "/figure.gp");
  gp << "# generated: variables for figures/" << plan.manifest.figure << ".gp\n";
  gp << "tier = '" << plan.tier.name << "'\n";
  gp << "version = '" << engine_version() << " " << std::string(git_hash()).substr(0, 8) << "'\n";
  for (const auto& [series, n] : index_in_series) gp << "n_" << series << " = " << n << "\n";
}

}  // namespace vibrochute
