#include "lammps_harness.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "app/executable_on_path.hpp"

namespace vibrochute::lammps_test {

namespace {

// $<env> if set (an error when that file does not exist: a mistyped path must not skip the check),
// else the first `name` on PATH; empty when there is none.
std::string find_binary(const char* env_name, const char* name) {
  if (const char* env = std::getenv(env_name); env && *env) {
    std::error_code ec;
    if (!std::filesystem::is_regular_file(env, ec))
      throw std::runtime_error(std::string(env_name) + "=" + env + ": no such file (unset it to use `" + name +
                               "` on PATH)");
    return env;
  }
  return executable_on_path(name);
}

}  // namespace

std::string find_lmp() { return find_binary("VIBROCHUTE_LMP", "lmp"); }
std::string find_liggghts() { return find_binary("VIBROCHUTE_LIGGGHTS", "liggghts"); }

bool peers_opted_out() {
  const char* v = std::getenv("VIBROCHUTE_PEERS");
  return v && std::string(v) == "off";
}

void record_peer_check(const std::string& check, const std::string& peer) {
  const auto dir = std::filesystem::path(VIBROCHUTE_LAMMPS_WORK) / "peer_checks";
  std::filesystem::create_directories(dir);
  std::ofstream(dir / (check + "." + peer)) << peer << "\n";
}

void run_script(const std::string& binary, const std::string& dir, const std::string& script, const std::string& log,
                const std::vector<std::pair<std::string, std::string>>& vars) {
  std::string cmd =
      "cd '" + dir + "' && OMP_NUM_THREADS=1 '" + binary + "' -in " + script + " -log " + log + " -screen none -nocite";
  for (const auto& [k, v] : vars) cmd += " -var " + k + " " + v;
  const int rc = std::system(cmd.c_str());
  if (rc != 0)
    throw std::runtime_error(binary + " failed (" + std::to_string(rc) + "): " + cmd + "; see " + dir + "/" + log);
}

void run_lmp(const std::string& lmp, const std::string& dir, const std::string& stem,
             const std::vector<std::pair<std::string, std::string>>& vars) {
  run_script(lmp, dir, stem + ".in", stem + ".log", vars);
}

std::map<std::int64_t, Frame> read_dump(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot open the dump");
  std::map<std::int64_t, Frame> frames;
  std::string line;
  std::int64_t step = -1, natoms = 0;
  while (std::getline(in, line)) {
    if (line.rfind("ITEM: TIMESTEP", 0) == 0) {
      std::getline(in, line);
      step = std::stoll(line);
    } else if (line.rfind("ITEM: NUMBER OF ATOMS", 0) == 0) {
      std::getline(in, line);
      natoms = std::stoll(line);
    } else if (line.rfind("ITEM: ATOMS", 0) == 0) {
      std::istringstream head(line.substr(11));
      std::vector<std::string> cols;
      for (std::string c; head >> c;) cols.push_back(c);
      auto col = [&](const std::string& name) {
        auto it = std::find(cols.begin(), cols.end(), name);
        if (it == cols.end()) throw std::runtime_error(path + ": no column " + name);
        return static_cast<std::size_t>(it - cols.begin());
      };
      const std::size_t cid = col("id"), ctype = col("type");
      const std::array<std::size_t, 3> cx{col("x"), col("y"), col("z")}, cv{col("vx"), col("vy"), col("vz")},
          cw{col("omegax"), col("omegay"), col("omegaz")}, cf{col("fx"), col("fy"), col("fz")},
          ct{col("tqx"), col("tqy"), col("tqz")},
          cb{col("f_base_force[1]"), col("f_base_force[2]"), col("f_base_force[3]")};
      Frame frame(static_cast<std::size_t>(natoms));
      std::vector<double> vals(cols.size());
      for (auto& row : frame) {
        if (!std::getline(in, line)) throw std::runtime_error(path + ": truncated frame");
        std::istringstream s(line);
        for (auto& v : vals) s >> v;
        if (!s) throw std::runtime_error(path + ": bad row: " + line);
        row.id = static_cast<std::int64_t>(vals[cid]);
        row.type = static_cast<int>(vals[ctype]);
        for (int d = 0; d < 3; ++d) {
          row.x[d] = vals[cx[d]];
          row.v[d] = vals[cv[d]];
          row.w[d] = vals[cw[d]];
          row.f[d] = row.type == 2 ? vals[cb[d]] : vals[cf[d]];
          row.t[d] = vals[ct[d]];
        }
      }
      std::sort(frame.begin(), frame.end(), [](const GrainRow& a, const GrainRow& b) { return a.id < b.id; });
      frames[step] = std::move(frame);
    }
  }
  return frames;
}

std::vector<SeriesRow> read_series(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot open the series");
  std::vector<SeriesRow> rows;
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream s(line);
    SeriesRow row;
    if (!(s >> row.step)) continue;
    for (double v; s >> v;) row.values.push_back(v);
    rows.push_back(std::move(row));
  }
  return rows;
}

Frame engine_frame(const Grains& g) {
  Frame frame(g.size());
  for (std::size_t k = 0; k < g.size(); ++k) {
    auto& r = frame[k];
    r.id = g.id[k] + 1;
    r.type = g.is_base(k) ? 2 : 1;
    r.x = {g.x[k], g.y[k], g.z[k]};
    r.v = {g.vx[k], g.vy[k], g.vz[k]};
    r.w = {g.wx[k], g.wy[k], g.wz[k]};
    r.f = {g.fx[k], g.fy[k], g.fz[k]};
    r.t = {g.tx[k], g.ty[k], g.tz[k]};
  }
  std::sort(frame.begin(), frame.end(), [](const GrainRow& a, const GrainRow& b) { return a.id < b.id; });
  return frame;
}

FieldError compare(const Frame& a, const Frame& b, Field field, int type, const Box& box) {
  if (a.size() != b.size()) throw std::runtime_error("compare: frames differ in size");
  FieldError e;
  double sum_diff2 = 0, sum_ref2 = 0;
  std::size_t n = 0;
  for (std::size_t k = 0; k < a.size(); ++k) {
    if (a[k].id != b[k].id) throw std::runtime_error("compare: frames hold different grains");
    if (type != 0 && b[k].type != type) continue;
    const auto pick = [field](const GrainRow& r) -> const std::array<double, 3>& {
      switch (field) {
        case Field::x:
          return r.x;
        case Field::v:
          return r.v;
        case Field::w:
          return r.w;
        case Field::f:
          return r.f;
        default:
          return r.t;
      }
    };
    const auto& va = pick(a[k]);
    const auto& vb = pick(b[k]);
    std::array<double, 3> d{va[0] - vb[0], va[1] - vb[1], va[2] - vb[2]};
    if (field == Field::x) {
      d[0] -= box.length * std::round(d[0] / box.length);
      d[1] -= box.width * std::round(d[1] / box.width);
    }
    const double diff2 = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
    const double ref2 = vb[0] * vb[0] + vb[1] * vb[1] + vb[2] * vb[2];
    sum_diff2 += diff2;
    sum_ref2 += ref2;
    ++n;
    if (std::sqrt(diff2) > e.max_abs || !std::isfinite(diff2)) {
      e.max_abs = std::isfinite(diff2) ? std::sqrt(diff2) : INFINITY;
      e.worst_id = b[k].id;
    }
    e.max_ref = std::max(e.max_ref, std::sqrt(ref2));
  }
  e.rms_ref = n ? std::sqrt(sum_ref2 / static_cast<double>(n)) : 0;
  e.l2_rel = sum_ref2 > 0 ? std::sqrt(sum_diff2 / sum_ref2) : std::sqrt(sum_diff2);
  return e;
}

BatchMean batch_mean(const std::vector<double>& x, std::size_t batches) {
  BatchMean b;
  b.batches = batches;
  b.batch_size = batches ? x.size() / batches : 0;
  if (batches < 2 || b.batch_size == 0) throw std::invalid_argument("batch_mean: need >= 2 non-empty batches");
  std::vector<double> means(batches, 0.0);
  for (std::size_t k = 0; k < batches; ++k) {
    for (std::size_t j = 0; j < b.batch_size; ++j) means[k] += x[k * b.batch_size + j];
    means[k] /= static_cast<double>(b.batch_size);
  }
  for (double m : means) b.mean += m;
  b.mean /= static_cast<double>(batches);
  double var = 0;
  for (double m : means) var += (m - b.mean) * (m - b.mean);
  var /= static_cast<double>(batches - 1);
  b.se = std::sqrt(var / static_cast<double>(batches));
  return b;
}

std::string scratch_dir(const std::string& name) {
  const auto dir = std::filesystem::path(VIBROCHUTE_LAMMPS_WORK) / name;
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir.string();
}

}  // namespace vibrochute::lammps_test
