#include "app/reduce.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <map>
#include <sstream>
#include <stdexcept>

#include "core/hdf5_file.hpp"
#include "io/provenance.hpp"
#include "io/version.hpp"
#include "observe/batch_means.hpp"
#include "observe/samples_file.hpp"
#include "scene/fixed_partner.hpp"

namespace vibrochute {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::string num(double v) {
  if (std::isnan(v)) return "NaN";
  if (std::isinf(v)) return v > 0 ? "Inf" : "-Inf";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.10g", v);
  return buf;
}

std::string label_of(const std::string& path) {
  const std::filesystem::path p(path);
  const std::string stem = p.stem().string();
  if (stem == "run" && p.has_parent_path() && !p.parent_path().filename().empty())
    return p.parent_path().filename().string();
  return stem;
}

// A table writer: header with numbered, described columns, then rows.
class Table {
 public:
  Table(const std::string& path, const std::vector<std::string>& preamble) : path_(path), out_(path) {
    if (!out_) throw std::runtime_error(path + ": cannot write");
    for (const auto& l : preamble) out_ << "# " << l << "\n";
  }
  void column(const std::string& name, const std::string& unit, const std::string& meaning) {
    names_.push_back(name);
    out_ << "# " << names_.size() << " " << name << " [" << unit << "] " << meaning << "\n";
  }
  // 1-based number of a column already declared.
  std::size_t number(const std::string& name) const {
    for (std::size_t k = 0; k < names_.size(); ++k)
      if (names_[k] == name) return k + 1;
    throw std::logic_error("no column " + name);
  }
  void note(const std::string& text) { out_ << "# " << text << "\n"; }
  void begin_rows() {
    out_ << "#";
    for (const auto& n : names_) out_ << " " << n;
    out_ << "\n";
  }
  std::ofstream& stream() { return out_; }
  void row(const std::vector<std::string>& cells) {
    for (std::size_t k = 0; k < cells.size(); ++k) out_ << (k ? " " : "") << cells[k];
    out_ << "\n";
  }
  void close() {
    out_.close();
    if (!out_) throw std::runtime_error(path_ + ": write failed");
  }

 private:
  std::string path_;
  std::ofstream out_;
  std::vector<std::string> names_;
};

std::vector<std::string> run_preamble(const ReducedRun& r, const std::string& what, const ReduceOptions& o) {
  std::ostringstream a, b, c;
  a << "vibrochute reduce (" << engine_version() << ", " << git_hash() << "): " << what << " of " << r.path;
  b << "theta = " << r.scene.gravity.angle << " deg, A = " << r.scene.vibration.amplitude
    << " d, f = " << r.scene.vibration.frequency << " f_g, N = " << r.scene.grains.count
    << ", L x W = " << r.scene.box.length << " x " << r.scene.box.width << " d^2; steady state: " << r.verdict;
  c << "snapshots " << r.flow.snapshots << (r.complete ? "" : " (INCOMPLETE)") << ", batch means: " << r.flow.batches
    << " batches of " << r.flow.batch_size << " snapshots; tau_int(Q) = " << num(r.flow.tau_Q)
    << ", tau_int(mean v_x) = " << num(r.flow.tau_mean_vx) << " snapshots"
    << (r.flow.tau_reliable ? "" : " (window criterion not met: tau_int unreliable)")
    << (r.flow.batches_long_enough ? "" : "; batches shorter than 10 tau_int: se may be underestimated");
  std::vector<std::string> out{a.str(), b.str(), c.str()};
  std::ostringstream d;
  d << "display rule: <q>_ok = 1 where se(q) <= " << o.se_rule << " |q| (paper Sec. III); rows from z = " << o.z_min
    << " d";
  out.push_back(d.str());
  out.push_back(
      "units: lengths d, velocity sqrt(g d), temperature g d, Q rho d^3 sqrt(g/d) (rho = 1: the paper's scaling)");
  return out;
}

// ---- per-run tables ----------------------------------------------------------------------------

void profile_columns(Table& t, const DepthProfile& p, bool with_ok) {
  for (const auto& c : p.columns()) {
    t.column(c.name, c.unit, c.meaning);
    t.column(std::string(c.name) + "_se", c.unit, "standard error (batch means)");
    if (with_ok) t.column(std::string(c.name) + "_ok", "1", "1 when the display rule keeps the point");
  }
}

std::vector<std::string> profile_cells(const DepthProfile& p, std::size_t b, double rule, bool with_ok) {
  std::vector<std::string> cells;
  for (const auto& c : p.columns()) {
    cells.push_back(num(c.est->value[b]));
    cells.push_back(num(c.est->se[b]));
    if (with_ok) cells.push_back(shown(c.est->value[b], c.est->se[b], rule) ? "1" : "0");
  }
  return cells;
}

// Bins from z_min up to the highest bin any grain visited.
std::pair<std::size_t, std::size_t> row_range(const DepthProfile& p, double z_min) {
  std::size_t lo = 0, hi = 0;
  while (lo < p.z.size() && p.z[lo] < z_min - 1e-9) ++lo;
  for (std::size_t b = 0; b < p.z.size(); ++b)
    if (p.n.value[b] > 0) hi = b + 1;
  return {lo, std::max(lo, hi)};
}

std::string gnuplot_hint(const Table& t) {
  std::ostringstream s;
  const std::size_t ok = t.number("vx_ok");
  s << "gnuplot, v_x(z) with the display rule: plot FILE using ($" << ok << " > 0 ? $" << t.number("vx")
    << " : NaN):" << t.number("z") << ":($" << ok << " > 0 ? $" << t.number("vx_se") << " : NaN) with xerrorbars";
  return s.str();
}

void write_profile_table(const ReducedRun& r, const std::string& path, const ReduceOptions& o) {
  Table t(path, run_preamble(r, "time-averaged depth profiles", o));
  t.column("z", "d", "bin centre, lab frame (z = 0: bottom of the resting base)");
  profile_columns(t, r.profile, true);
  t.column("tau_phi", "snapshots", "tau_int of the bin's phi series");
  t.column("tau_vx", "snapshots", "tau_int of the bin's v_x series (delta method)");
  t.note(gnuplot_hint(t));
  t.begin_rows();
  const auto [lo, hi] = row_range(r.profile, o.z_min);
  for (std::size_t b = lo; b < hi; ++b) {
    std::vector<std::string> cells{num(r.profile.z[b])};
    for (auto& c : profile_cells(r.profile, b, o.se_rule, true)) cells.push_back(c);
    cells.push_back(num(r.profile.tau_phi.empty() ? kNaN : r.profile.tau_phi[b]));
    cells.push_back(num(r.profile.tau_vx.empty() ? kNaN : r.profile.tau_vx[b]));
    t.row(cells);
  }
  t.close();
}

void write_phase_table(const ReducedRun& r, const std::string& path, const ReduceOptions& o) {
  auto pre = run_preamble(r, "phase-resolved depth profiles", o);
  pre.push_back("one block per phase, blocks separated by two blank lines: gnuplot 'index k' is phase k");
  pre.push_back("batch means over consecutive cycles; temperatures are fluctuations about each phase's mean");
  Table t(path, pre);
  t.column("phase", "cycle", "nominal phase k / phases (omega t / 2 pi mod 1)");
  t.column("z_b", "d", "base offset A sin(omega t) at this phase (mean over its snapshots)");
  t.column("z", "d", "bin centre, lab frame");
  profile_columns(t, r.phases.profile.empty() ? DepthProfile{} : r.phases.profile[0], true);
  t.note(gnuplot_hint(t) + "  index k");
  t.begin_rows();
  for (std::size_t j = 0; j < r.phases.phases; ++j) {
    const DepthProfile& p = r.phases.profile[j];
    if (j) t.stream() << "\n\n";
    t.stream() << "# phase " << j << " of " << r.phases.phases << ": " << p.snapshots << " snapshots, " << p.batches
               << " batches of " << p.batch_size << " cycles\n";
    const auto [lo, hi] = row_range(r.profile, o.z_min);
    for (std::size_t b = lo; b < hi; ++b) {
      std::vector<std::string> cells{num(r.phases.phase[j]), num(r.phases.base_offset[j]), num(p.z[b])};
      for (auto& c : profile_cells(p, b, o.se_rule, true)) cells.push_back(c);
      t.row(cells);
    }
  }
  t.close();
}

std::string fit_line(const char* name, const BagnoldFit& f) {
  std::ostringstream s;
  s << name << ": " << (f.ok ? "" : "FAILED ") << "v_x0 = " << num(f.v0) << " +- " << num(f.v0_se)
    << ", A_b = " << num(f.Ab) << " +- " << num(f.Ab_se) << ", H = " << num(f.H) << " +- " << num(f.H_se)
    << (f.height_at_bound ? " (at the search bound)" : "") << ", rms residual " << num(f.rms) << " over " << f.points
    << " points";
  return s.str();
}

void write_bagnold_table(const ReducedRun& r, const std::string& path, const ReduceOptions& o) {
  auto pre = run_preamble(r, "Bagnold fits of v_x(z)", o);
  pre.push_back("v(z') = v_x0 + A_b H^{3/2} [1 - ((H - z')/H)^{3/2}], z' = z - " + num(o.z_min) +
                " d (paper Eqs. B1, B2); fitted to the shown v_x points with z <= H, unweighted");
  pre.push_back(fit_line("plain, H measured", r.plain));
  pre.push_back(fit_line("generalised, H measured", r.general));
  pre.push_back(fit_line("plain, H fitted", r.plain_free));
  pre.push_back(fit_line("generalised, H fitted", r.general_free));
  Table t(path, pre);
  t.column("z", "d", "bin centre, lab frame");
  t.column("vx", "sqrt(g d)", "measured v_x");
  t.column("vx_se", "sqrt(g d)", "its standard error");
  t.column("plain", "sqrt(g d)", "plain Bagnold fit, H measured");
  t.column("general", "sqrt(g d)", "generalised (slip) fit, H measured");
  t.column("plain_free", "sqrt(g d)", "plain fit, H fitted");
  t.column("general_free", "sqrt(g d)", "generalised fit, H fitted");
  t.column("used", "1", "1 when the point entered the fits");
  t.begin_rows();
  const auto [lo, hi] = row_range(r.profile, o.z_min);
  for (std::size_t b = lo; b < hi; ++b) {
    const double z = r.profile.z[b], zr = z - o.z_min;
    const bool used = std::find(r.fit_z.begin(), r.fit_z.end(), z) != r.fit_z.end();
    auto curve = [&](const BagnoldFit& f) {
      return f.ok && zr <= f.H + 1e-9 ? num(bagnold_velocity(zr, f.v0, f.Ab, f.H)) : std::string("NaN");
    };
    t.row({num(z), num(r.profile.vx.value[b]), num(r.profile.vx.se[b]), curve(r.plain), curve(r.general),
           curve(r.plain_free), curve(r.general_free), used ? "1" : "0"});
  }
  t.close();
}

void write_timeseries_table(const ReducedRun& r, const H5File& f, const std::string& path, const ReduceOptions& o) {
  auto pre = run_preamble(r, "the mean velocity of all flowing grains v_x(t) (paper Fig. 2)", o);
  pre.resize(2);
  Table t(path, pre);
  t.column("t", "sqrt(d/g)", "time from release");
  t.column("mean_vx", "sqrt(g d)", "mean c_x of all flowing grains");
  t.column("kinetic_energy", "m_d g d", "translational kinetic energy of the flowing grains");
  t.column("base_offset", "d", "z_b(t)");
  t.begin_rows();
  const auto tt = f.read_doubles("/timeseries/t");
  const auto v = f.read_doubles("/timeseries/mean_vx");
  const auto ke = f.read_doubles("/timeseries/kinetic_energy");
  const auto zb = f.read_doubles("/timeseries/base_offset");
  for (std::size_t k = 0; k < tt.size(); ++k) t.row({num(tt[k]), num(v[k]), num(ke[k]), num(zb[k])});
  t.close();
}

// ---- summary -----------------------------------------------------------------------------------

struct SummaryColumn {
  const char* name;
  const char* unit;
  const char* meaning;
  std::function<std::string(const ReducedRun&)> get;
};

std::vector<SummaryColumn> summary_columns() {
  return {
      {"label", "-", "run label (file stem or case folder)", [](const ReducedRun& r) { return r.label; }},
      {"theta", "deg", "inclination", [](const ReducedRun& r) { return num(r.scene.gravity.angle); }},
      {"A", "d", "vibration amplitude",
       [](const ReducedRun& r) { return num(r.scene.vibrated() ? r.scene.vibration.amplitude : 0.0); }},
      {"f", "f_g", "vibration frequency",
       [](const ReducedRun& r) { return num(r.scene.vibrated() ? r.scene.vibration.frequency : 0.0); }},
      {"S", "1", "A^2 omega^2 / (g d)", [](const ReducedRun& r) { return num(r.scene.S()); }},
      {"Gamma", "1", "A omega^2 / g", [](const ReducedRun& r) { return num(r.scene.Gamma()); }},
      {"Q", "rho d^3 sqrt(g/d)", "depth-integrated mass flow rate sum_i V_i c_xi",
       [](const ReducedRun& r) { return num(r.flow.Q); }},
      {"Q_se", "rho d^3 sqrt(g/d)", "its standard error", [](const ReducedRun& r) { return num(r.flow.Q_se); }},
      {"Q_n", "1", "Q / Q of the fixed base at the same theta", [](const ReducedRun& r) { return num(r.Q_n); }},
      {"Q_n_se", "1", "its standard error (independent runs)", [](const ReducedRun& r) { return num(r.Q_n_se); }},
      {"Q_paper", "rho d^3 sqrt(g/d)", "sum A_b phi <c_x> dz with the number-mean v_x (paper Eq. 3)",
       [](const ReducedRun& r) { return num(r.flow.Q_paper); }},
      {"Q_paper_se", "rho d^3 sqrt(g/d)", "its standard error",
       [](const ReducedRun& r) { return num(r.flow.Q_paper_se); }},
      {"H", "d", "free surface: phi_split falls to half its maximum",
       [](const ReducedRun& r) { return num(r.flow.H); }},
      {"H_se", "d", "its standard error", [](const ReducedRun& r) { return num(r.flow.H_se); }},
      {"v_s", "sqrt(g d)", "slip velocity v_x at z = z_min", [](const ReducedRun& r) { return num(r.flow.slip); }},
      {"v_s_se", "sqrt(g d)", "its standard error", [](const ReducedRun& r) { return num(r.flow.slip_se); }},
      {"mean_vx", "sqrt(g d)", "mean c_x of all flowing grains over the snapshots",
       [](const ReducedRun& r) { return num(r.flow.mean_vx); }},
      {"mean_vx_se", "sqrt(g d)", "its standard error", [](const ReducedRun& r) { return num(r.flow.mean_vx_se); }},
      {"drift", "sqrt(g d)", "mean c_x: second half of the snapshots minus first",
       [](const ReducedRun& r) { return num(r.sampled_drift); }},
      {"drift_se", "sqrt(g d)", "its standard error", [](const ReducedRun& r) { return num(r.sampled_drift_se); }},
      {"phi_max", "1", "maximum of phi_split above z_min", [](const ReducedRun& r) { return num(r.flow.phi_bulk); }},
      {"snapshots", "1", "snapshots averaged", [](const ReducedRun& r) { return std::to_string(r.flow.snapshots); }},
      {"batch_size", "snapshots", "batch length of the batch means",
       [](const ReducedRun& r) { return std::to_string(r.flow.batch_size); }},
      {"batches", "1", "number of batches", [](const ReducedRun& r) { return std::to_string(r.flow.batches); }},
      {"tau_Q", "snapshots", "integrated autocorrelation time of Q",
       [](const ReducedRun& r) { return num(r.flow.tau_Q); }},
      {"tau_vx", "snapshots", "integrated autocorrelation time of mean c_x",
       [](const ReducedRun& r) { return num(r.flow.tau_mean_vx); }},
      {"Ab", "sqrt(g d)/d^1.5", "plain Bagnold A_b, H measured", [](const ReducedRun& r) { return num(r.plain.Ab); }},
      {"Ab_se", "sqrt(g d)/d^1.5", "its standard error", [](const ReducedRun& r) { return num(r.plain.Ab_se); }},
      {"Ab_rms", "sqrt(g d)", "rms residual of the plain fit", [](const ReducedRun& r) { return num(r.plain.rms); }},
      {"gen_v0", "sqrt(g d)", "generalised Bagnold v_x0, H measured",
       [](const ReducedRun& r) { return num(r.general.v0); }},
      {"gen_v0_se", "sqrt(g d)", "its standard error", [](const ReducedRun& r) { return num(r.general.v0_se); }},
      {"gen_Ab", "sqrt(g d)/d^1.5", "generalised Bagnold A_b, H measured",
       [](const ReducedRun& r) { return num(r.general.Ab); }},
      {"gen_Ab_se", "sqrt(g d)/d^1.5", "its standard error", [](const ReducedRun& r) { return num(r.general.Ab_se); }},
      {"gen_rms", "sqrt(g d)", "rms residual of the generalised fit",
       [](const ReducedRun& r) { return num(r.general.rms); }},
      {"fit_H", "d", "H - z_min used by the H-measured fits", [](const ReducedRun& r) { return num(r.plain.H); }},
      {"free_H", "d", "H (above z_min) of the generalised fit with H fitted",
       [](const ReducedRun& r) { return num(r.general_free.H); }},
      {"free_rms", "sqrt(g d)", "its rms residual", [](const ReducedRun& r) { return num(r.general_free.rms); }},
      {"se_ok", "1", "1 when batches span >= 10 tau_int and tau_int was estimated reliably",
       [](const ReducedRun& r) { return std::string(r.flow.batches_long_enough && r.flow.tau_reliable ? "1" : "0"); }},
      {"verdict", "-", "steady-state verdict of the run", [](const ReducedRun& r) { return r.verdict; }},
      {"verdict_time", "sqrt(d/g)", "when sampling began", [](const ReducedRun& r) { return num(r.verdict_time); }},
      {"above_top", "1",
       "mean fraction of the flowing grains above sampling.z_top: the profiles, H and Q_paper miss them, Q not",
       [](const ReducedRun& r) { return num(r.flow.above_top); }},
  };
}

void write_summary(const std::vector<ReducedRun>& runs, const std::string& path, const ReduceOptions& o) {
  std::ostringstream a;
  a << "vibrochute reduce (" << engine_version() << ", " << git_hash()
    << "): one row per run; rows from z = " << o.z_min << " d, display rule se <= " << o.se_rule << " |value|";
  Table t(path, {a.str(),
                 "Q convention: Q = sum_i V_i c_xi over every flowing grain (= sum over bins of A_b phi v_x dz when "
                 "none lies above z_top; rho = 1, the paper's "
                 "scaling); see docs/hdf5-layout.md"});
  const auto cols = summary_columns();
  for (const auto& c : cols) t.column(c.name, c.unit, c.meaning);
  t.begin_rows();
  for (const auto& r : runs) {
    std::vector<std::string> cells;
    for (const auto& c : cols) cells.push_back(c.get(r));
    t.row(cells);
  }
  t.close();
}

// ---- HDF5 --------------------------------------------------------------------------------------

void write_profile_group(H5File& f, const std::string& g, const DepthProfile& p, double rule) {
  const std::size_t nb = p.z.size();
  f.write(g + "/z", p.z, {nb}, "d");
  for (const auto& c : p.columns()) {
    f.write(g + "/" + c.name, c.est->value, {nb}, c.unit);
    f.attr(g + "/" + c.name, "meaning", std::string(c.meaning));
    f.write(g + "/" + c.name + "_se", c.est->se, {nb}, c.unit);
    std::vector<std::int64_t> ok(nb);
    for (std::size_t b = 0; b < nb; ++b) ok[b] = shown(c.est->value[b], c.est->se[b], rule) ? 1 : 0;
    f.write(g + "/" + c.name + "_ok", ok, {nb}, "1");
  }
  if (!p.tau_phi.empty()) f.write(g + "/tau_phi", p.tau_phi, {nb}, "snapshots");
  if (!p.tau_vx.empty()) f.write(g + "/tau_vx", p.tau_vx, {nb}, "snapshots");
  f.attr(g, "snapshots", static_cast<std::int64_t>(p.snapshots));
  f.attr(g, "batch_size", static_cast<std::int64_t>(p.batch_size));
  f.attr(g, "batches", static_cast<std::int64_t>(p.batches));
}

void write_fit_group(H5File& f, const std::string& g, const BagnoldFit& fit, const std::vector<double>& z) {
  f.group(g);
  f.attr(g, "ok", static_cast<std::int64_t>(fit.ok ? 1 : 0));
  f.attr(g, "v0", fit.v0);
  f.attr(g, "v0_se", fit.v0_se);
  f.attr(g, "Ab", fit.Ab);
  f.attr(g, "Ab_se", fit.Ab_se);
  f.attr(g, "H", fit.H);
  f.attr(g, "H_se", fit.H_se);
  f.attr(g, "height_at_bound", static_cast<std::int64_t>(fit.height_at_bound ? 1 : 0));
  f.attr(g, "rms", fit.rms);
  f.attr(g, "points", static_cast<std::int64_t>(fit.points));
  f.write(g + "/z", z, {z.size()}, "d");
  std::vector<double> res = fit.residual;
  res.resize(z.size(), kNaN);
  f.write(g + "/residual", res, {z.size()}, "sqrt(g d)");
}

void write_reduced(const ReducedRun& r, const ReduceOptions& o) {
  auto f = H5File::open_rw(r.path);
  f.remove("/reduced");
  f.group("/reduced");
  f.attr("/reduced", "engine_version", std::string(engine_version()));
  f.attr("/reduced", "git_hash", std::string(git_hash()));
  f.attr("/reduced", "created_utc", utc_now());
  f.attr("/reduced", "z_min", o.z_min);
  f.attr("/reduced", "se_rule", o.se_rule);
  f.attr("/reduced", "batch_size_option", static_cast<std::int64_t>(o.batch_size));
  const std::string s = "/reduced/summary";
  f.group(s);
  const auto cols = summary_columns();
  for (const auto& c : cols) {
    const std::string v = c.get(r);
    char* end = nullptr;
    const double x = std::strtod(v.c_str(), &end);
    if (end && *end == '\0' && !v.empty())
      f.attr(s, c.name, x);
    else
      f.attr(s, c.name, v);
  }
  f.attr(s, "fixed_base_partner", r.fixed_label);
  write_profile_group(f, "/reduced/profile", r.profile, o.se_rule);
  if (r.phases.phases > 1) {
    const std::size_t np = r.phases.phases, nb = r.profile.z.size();
    f.write("/reduced/phase/phase", r.phases.phase, {np}, "cycle");
    f.write("/reduced/phase/base_offset", r.phases.base_offset, {np}, "d");
    f.write("/reduced/phase/z", r.profile.z, {nb}, "d");
    const auto names = r.phases.profile[0].columns();
    for (std::size_t c = 0; c < names.size(); ++c) {
      std::vector<double> v(np * nb), e(np * nb);
      for (std::size_t j = 0; j < np; ++j) {
        const auto col = r.phases.profile[j].columns()[c];
        std::copy(col.est->value.begin(), col.est->value.end(), v.begin() + static_cast<std::ptrdiff_t>(j * nb));
        std::copy(col.est->se.begin(), col.est->se.end(), e.begin() + static_cast<std::ptrdiff_t>(j * nb));
      }
      f.write("/reduced/phase/" + std::string(names[c].name), v, {np, nb}, names[c].unit);
      f.write("/reduced/phase/" + std::string(names[c].name) + "_se", e, {np, nb}, names[c].unit);
    }
  }
  write_fit_group(f, "/reduced/bagnold/plain", r.plain, r.fit_z);
  write_fit_group(f, "/reduced/bagnold/generalised", r.general, r.fit_z);
  write_fit_group(f, "/reduced/bagnold/plain_free", r.plain_free, r.fit_z);
  write_fit_group(f, "/reduced/bagnold/generalised_free", r.general_free, r.fit_z);
}

}  // namespace

ReducedRun reduce_run(const std::string& path, const ReduceOptions& o) {
  ReducedRun r;
  r.path = path;
  r.label = label_of(path);
  r.Q_n = r.Q_n_se = kNaN;
  const auto f = H5File::open(path);
  r.scene = parse_scene(f.read_string_attr("/", "scene"), path + " (its /@scene)");
  r.verdict = f.has_attr("/steady", "verdict") ? f.read_string_attr("/steady", "verdict") : "none";
  r.verdict_time = f.has_attr("/steady", "verdict_time") ? f.read_double_attr("/steady", "verdict_time") : kNaN;
  r.has_samples = f.exists("/samples");
  if (!r.has_samples) {
    r.flow = summarise_flow(ProfileSamples{}, {}, 0, o.z_min);
    return r;
  }
  const ProfileSamples s = read_samples(f);
  r.complete = !f.has_attr("/samples", "complete") || f.read_int_attr("/samples", "complete") == 1;
  const auto all = all_snapshots(s);
  r.flow = summarise_flow(s, all, o.batch_size, o.z_min);
  r.profile = average_depth_profile(s, all, std::max<std::size_t>(1, r.flow.batch_size), true);
  if (s.phases > 1) r.phases = phase_resolved_profiles(s, all, std::max<std::size_t>(1, r.flow.batch_size / s.phases));

  // Drift of the sampled record: a check that it was steady while it was sampled.
  const HalvesDrift drift = drift_between_halves(s.mean_vx, r.flow.batch_size);
  r.sampled_drift = drift.value;
  r.sampled_drift_se = drift.se;
  // Bagnold fits on the shown v_x points between z_min and the free surface.
  BagnoldFits fits =
      fit_bagnold_profile(r.profile.z, r.profile.vx.value, r.profile.vx.se, o.z_min, r.flow.H, o.se_rule);
  r.plain = std::move(fits.plain);
  r.general = std::move(fits.general);
  r.plain_free = std::move(fits.plain_free);
  r.general_free = std::move(fits.general_free);
  r.fit_z = std::move(fits.z);
  return r;
}

void pair_with_fixed_base(std::vector<ReducedRun>& runs) {
  std::map<std::string, const ReducedRun*> fixed;
  for (const auto& r : runs)
    if (!r.scene.vibrated() && r.has_samples) fixed.emplace(fixed_partner_identity(r.scene), &r);  // the first one
  for (auto& r : runs) {
    auto it = fixed.find(fixed_partner_identity(r.scene));
    if (it == fixed.end() || !r.has_samples) continue;
    const ReducedRun& base = *it->second;
    r.fixed_label = base.label;
    r.Q_n = r.flow.Q / base.flow.Q;
    const double a = r.flow.Q_se / r.flow.Q, b = base.flow.Q_se / base.flow.Q;
    r.Q_n_se = &base == &r ? 0.0 : std::abs(r.Q_n) * std::sqrt(a * a + b * b);
  }
}

std::vector<ReducedRun> reduce_runs(const std::vector<std::string>& paths, const ReduceOptions& o) {
  std::vector<ReducedRun> runs;
  std::map<std::string, int> seen;
  for (const auto& p : paths) {
    runs.push_back(reduce_run(p, o));
    auto& r = runs.back();
    const int k = seen[r.label]++;
    if (k) r.label.append("-").append(std::to_string(k));
  }
  pair_with_fixed_base(runs);
  std::filesystem::create_directories(o.to);
  // The run files first, then the tables: a table is never older than its run file.
  if (o.write_h5)
    for (const auto& r : runs) write_reduced(r, o);
  for (const auto& r : runs) {
    const std::string stem = o.to + "/" + r.label;
    {
      const auto f = H5File::open(r.path);
      write_timeseries_table(r, f, stem + ".timeseries.dat", o);
    }
    if (!r.has_samples) {
      if (!o.quiet) std::fprintf(stderr, "%s: no /samples (steady.mode = off?): time series only\n", r.path.c_str());
      continue;
    }
    write_profile_table(r, stem + ".profile.dat", o);
    if (r.phases.phases > 1) write_phase_table(r, stem + ".phase.dat", o);
    write_bagnold_table(r, stem + ".bagnold.dat", o);
    if (!o.quiet)
      std::fprintf(stderr, "%s: %s, Q = %.5g +- %.2g, H = %.3g d, v_s = %.4g, %zu snapshots (%zu batches of %zu%s)\n",
                   r.label.c_str(), r.verdict.c_str(), r.flow.Q, r.flow.Q_se, r.flow.H, r.flow.slip, r.flow.snapshots,
                   r.flow.batches, r.flow.batch_size,
                   r.flow.batches_long_enough ? "" : "; shorter than 10 tau_int: se may be low");
    if (!o.quiet && r.flow.above_top > 1e-3)
      std::fprintf(stderr,
                   "%s: warning: %.1f %% of the flowing grains lie above sampling.z_top = %g d: the profiles, H and "
                   "Q_paper miss them (Q counts them); raise sampling.z_top\n",
                   r.label.c_str(), 100 * r.flow.above_top, r.scene.sampling.z_top);
  }
  write_summary(runs, o.to + "/summary.dat", o);
  return runs;
}

}  // namespace vibrochute
