#include "campaign/figure_data.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <stdexcept>
#include <tuple>

#include "app/reduce.hpp"
#include "campaign/cost_study.hpp"
#include "campaign/status.hpp"
#include "core/hdf5_file.hpp"
#include "io/frames.hpp"
#include "io/version.hpp"
#include "sim/physics_version.hpp"

namespace vibrochute {
namespace fs = std::filesystem;

namespace {

// Non-finite values as NaN, as every other table of the project writes them.
struct Num {
  double v;
};
std::ostream& operator<<(std::ostream& o, Num n) {
  if (std::isfinite(n.v)) return o << n.v;
  return o << (std::isnan(n.v) ? "NaN" : (n.v > 0 ? "Inf" : "-Inf"));
}

std::ofstream open_table(const std::string& path, const std::string& title, const Plan& plan) {
  std::ofstream out(path);
  if (!out) throw std::runtime_error(path + ": cannot write");
  out << "# " << title << "\n# figure " << plan.manifest.figure << ", tier " << plan.tier.name << ", vibrochute "
      << engine_version() << " (" << git_hash() << "), physics " << kPhysicsVersion << "\n";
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

// The cycle-averaged v̄_x the detector read, and the verdict: where the figure marks it.
void write_verdict(const H5File& f, const std::string& path, const Plan& plan, const ResolvedCase& c,
                   const ReducedRun& r) {
  auto out = open_table(path, "steady-state verdict of " + c.spec.label, plan);
  out << "# verdict: " << r.verdict << "; sampled from t = " << Num{r.verdict_time} << "\n";
  if (f.exists("/steady") && f.has_attr("/steady", "reason"))
    out << "# last check: " << f.read_string_attr("/steady", "reason") << "\n";
  // The value of v̄_x at the verdict time, from the cycle-averaged blocks (the last block before it).
  double v = std::numeric_limits<double>::quiet_NaN();
  if (f.exists("/steady/blocks/t")) {
    const auto t = f.read_doubles("/steady/blocks/t"), m = f.read_doubles("/steady/blocks/mean_vx");
    for (std::size_t k = 0; k < t.size(); ++k)
      if (t[k] <= r.verdict_time) v = m[k];
  }
  out << "# verdict_time[sqrt(d/g)] mean_vx_there[sqrt(gd)] steady(1/0)\n"
      << Num{r.verdict_time} << " " << Num{v} << " " << (r.verdict == "steady" ? 1 : 0) << "\n";
}

// Fig. 1's picture: the run's last frame (io/frames.hpp) when it has frames, else its final state
// (the same grains at the run's last step).
void write_snapshot(const H5File& f, const std::string& path, const Plan& plan, const ResolvedCase& c) {
  auto out = open_table(path, "final state of " + c.spec.label, plan);
  out << "# x[d] y[d] z[d] radius[d] kind(0 flowing, 1 base)\n";
  if (f.exists("/frames") && f.read_int_attr("/frames", "count") > 0) {
    const FrameReader frames(f.path());
    const Frame last = frames.read(frames.count() - 1);
    for (std::size_t k = 0; k < frames.n_flowing; ++k)
      out << last.flowing_position[3 * k] << " " << last.flowing_position[3 * k + 1] << " "
          << last.flowing_position[3 * k + 2] << " " << frames.flowing_radius[k] << " 0\n";
    for (std::size_t k = 0; k < frames.n_base; ++k)
      out << last.base_position[3 * k] << " " << last.base_position[3 * k + 1] << " " << last.base_position[3 * k + 2]
          << " " << frames.base_radius[k] << " 1\n";
    return;
  }
  const auto pos = f.read_doubles("/final/position");
  const auto rad = f.read_doubles("/final/radius");
  const auto base = f.read_doubles("/base/position");
  const auto brad = f.read_doubles("/base/radius");
  const double offset = f.read_double_attr("/final", "base_offset");
  const Box box = c.scene.box;  // in the periodic cell, as frames are
  for (std::size_t k = 0; k < rad.size(); ++k)
    out << box.wrap_x(pos[3 * k]) << " " << box.wrap_y(pos[3 * k + 1]) << " " << pos[3 * k + 2] << " " << rad[k]
        << " 0\n";
  for (std::size_t k = 0; k < brad.size(); ++k)
    out << base[3 * k] << " " << base[3 * k + 1] << " " << base[3 * k + 2] + offset << " " << brad[k] << " 1\n";
}

// The accuracy-cost table: every case of a [study] against its scene's reference.
void write_cost_tables(const Plan& plan, const std::vector<ReducedRun>& reduced, const std::vector<std::string>& stems,
                       const std::string& dir) {
  std::map<std::string, std::size_t> reference;
  for (std::size_t n = 0; n < plan.cases.size(); ++n)
    if (plan.cases[n].spec.study_knob == "reference") reference[plan.cases[n].spec.study_scene] = n;
  std::vector<CostRow> rows;
  std::map<std::string, double> ref_wall;
  for (std::size_t n = 0; n < plan.cases.size(); ++n) {
    const auto& spec = plan.cases[n].spec;
    const auto it = reference.find(spec.study_scene);
    if (it == reference.end())
      throw std::runtime_error(plan.manifest.path + ": scene '" + spec.study_scene + "' has no reference case");
    CostRow row = compare_with_reference(reduced[n], reduced[it->second]);
    row.scene = spec.study_scene;
    row.knob = spec.study_knob;
    row.value = spec.study_value.empty() ? "-" : spec.study_value;
    row.stem = stems[n];
    {
      const auto f = H5File::open(run_file(plan.cases[n].dir));
      row.wall_seconds = f.read_double_attr("/", "wall_seconds");
      row.cpu_seconds = f.has_attr("/", "cpu_seconds") ? f.read_double_attr("/", "cpu_seconds") : 0.0;
    }
    if (spec.study_knob == "reference") ref_wall[spec.study_scene] = row.wall_seconds;
    rows.push_back(row);
  }
  // Curves are drawn in file order: by scene, knob, then cost.
  std::stable_sort(rows.begin(), rows.end(), [](const CostRow& a, const CostRow& b) {
    return std::tie(a.scene, a.knob, a.wall_seconds) < std::tie(b.scene, b.knob, b.wall_seconds);
  });
  auto out = open_table(dir + "/cost.dat", "accuracy against cost: every case against its scene's reference", plan);
  out << "# wall: the case's wall time on this machine (s, the base pour not counted); err: |case - reference| / "
         "|reference| (Q, v_s), or the L2 norm of the difference of the profile over the bins from z = 1.75 d to the "
         "reference's free surface over that of the reference (vx, phi); noise: the standard error of that difference "
         "(case and reference together); floor: the reference's own standard error on the same scale; cpu: the "
         "case's CPU time (s, all its threads; not inflated by other jobs on the machine; 0: not recorded)\n"
      << "# scene knob value wall Q_err Q_noise Q_floor vs_err vs_noise vs_floor vx_err vx_noise vx_floor phi_err "
         "phi_noise phi_floor stem cpu\n";
  for (const auto& r : rows) {
    out << r.scene << " " << r.knob << " " << r.value << " " << Num{r.wall_seconds};
    for (const auto* c : {&r.Q, &r.v_s, &r.vx, &r.phi})
      out << " " << Num{c->err} << " " << Num{c->noise} << " " << Num{c->floor};
    out << " " << r.stem << " " << Num{r.cpu_seconds} << "\n";
  }
}

}  // namespace

void write_figure_data(const Plan& plan, const std::string& dir) {
  fs::create_directories(dir);
  std::vector<std::string> paths;
  for (const auto& c : plan.cases) {
    if (case_state(c.dir) != CaseState::done)
      throw std::runtime_error(c.dir + ": run not finished (" + state_name(case_state(c.dir)) + ")");
    paths.push_back(run_file(c.dir));
  }
  // Reduce every run of the figure in one call (so vibrated runs find their fixed-base partner for
  // Q_n), into a scratch folder named by case id; run files stay untouched (they are Make targets).
  ReduceOptions ro;
  ro.to = dir + "/by-id";
  ro.write_h5 = false;
  ro.quiet = true;
  const auto reduced = reduce_runs(paths, ro);

  // Per series, the manifest's count (a part selected by --where numbers its rows as the whole does).
  std::map<std::string, int> series_size;
  for (const auto& spec : plan.manifest.cases)
    series_size[spec.series] = std::max(series_size[spec.series], spec.index);
  auto cases = open_table(dir + "/cases.dat", plan.manifest.description, plan);
  cases
      << "# one row per case; file stems <series>-<k>.{ts,profile,phase,bagnold}.dat\n"
      << "# units: theta deg, A d, f f_g, Q and Q_se rho d^3 sqrt(g/d), v_s sqrt(gd), H d\n"
      << "# steady: 1 when sampled after a steady verdict; 0 marks a row sampled without one (bound, fixed, "
         "accelerating, stopping: its values are not the steady flow's)\n"
      << "# physics: the physics version of the engine that made the run (engine/sim/physics_version.hpp; 0: "
         "made before versions); cpu_seconds: the run's CPU time, every thread, resumed attempts included; above_top: "
         "the mean fraction of the flowing grains above sampling.z_top (Q counts them, the profiles and H miss them)\n"
      << "# series k theta A f S Gamma Q Q_se Q_n Q_n_se v_s v_s_se H H_se mean_vx mean_vx_se verdict stem case_id "
         "verdict_time steady physics cpu_seconds above_top\n";
  bool first = true;
  std::vector<std::string> stems;
  for (std::size_t n = 0; n < plan.cases.size(); ++n) {
    const auto& c = plan.cases[n];
    const auto& r = reduced[n];
    const int k = c.spec.index;
    const std::string stem = c.spec.series + "-" + std::to_string(k);
    stems.push_back(stem);
    const auto f = H5File::open(run_file(c.dir));
    write_timeseries(f, dir + "/" + stem + ".ts.dat", plan, c);
    write_verdict(f, dir + "/" + stem + ".verdict.dat", plan, c, r);
    if (first) write_snapshot(f, dir + "/snapshot.dat", plan, c);
    first = false;
    for (const char* ext : {"profile", "phase", "bagnold"}) {
      const std::string from = ro.to + "/" + r.label + "." + ext + ".dat";
      if (fs::exists(from))
        fs::copy_file(from, dir + "/" + stem + "." + ext + ".dat", fs::copy_options::overwrite_existing);
    }
    const double S = c.scene.S(), Gamma = c.scene.Gamma();
    const auto& q = r.flow;
    cases << c.spec.series << " " << k << " " << c.scene.gravity.angle << " " << c.scene.vibration.amplitude << " "
          << c.scene.vibration.frequency << " " << Num{S} << " " << Num{Gamma} << " " << Num{q.Q} << " " << Num{q.Q_se}
          << " " << Num{r.Q_n} << " " << Num{r.Q_n_se} << " " << Num{q.slip} << " " << Num{q.slip_se} << " " << Num{q.H}
          << " " << Num{q.H_se} << " " << Num{q.mean_vx} << " " << Num{q.mean_vx_se} << " "
          << (r.verdict.empty() ? "none" : r.verdict) << " " << stem << " " << c.id << " " << Num{r.verdict_time} << " "
          << (r.verdict == "steady" ? 1 : 0) << " "
          << (f.has_attr("/", "physics_version") ? f.read_int_attr("/", "physics_version") : 0) << " "
          << Num{f.has_attr("/", "cpu_seconds") ? f.read_double_attr("/", "cpu_seconds")
                                                : std::numeric_limits<double>::quiet_NaN()}
          << " " << Num{q.above_top} << "\n";
  }
  if (plan.manifest.has_study) write_cost_tables(plan, reduced, stems, dir);
  std::ofstream gp(dir + "/figure.gp");
  gp << "# generated: variables for figures/" << plan.manifest.figure << ".gp\n";
  gp << "tier = '" << plan.tier.name << "'\n";
  gp << "version = '" << engine_version() << " " << std::string(git_hash()).substr(0, 8) << "'\n";
  for (const auto& [series, n] : series_size) {
    std::string var = "n_" + series;  // a gnuplot name: letters, digits, '_'
    for (auto& ch : var)
      if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
    gp << var << " = " << n << "\n";
  }
}

}  // namespace vibrochute
