#include "io/frame_export.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <memory>
#include <stdexcept>

#include "io/frames.hpp"
#include "io/xdmf.hpp"
#include "scene/scene.hpp"

namespace vibrochute {
namespace fs = std::filesystem;

namespace {

// Round-trip exact.
std::string num(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}
// Enough for a picture.
std::string short_num(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.7g", v);
  return buf;
}

// One grain of a frame, flowing slots first, then the base.
struct Grain {
  std::int64_t id;
  int type;                 // 1 flowing, 2 base
  const double *x, *v, *w;  // w: nullptr for base grains (they never rotate)
  double radius;
};

template <class F>
void for_each_grain(const FrameReader& r, const Frame& fr, F&& f) {
  for (std::size_t k = 0; k < r.n_flowing; ++k)
    f(Grain{r.flowing_id[k], 1, &fr.flowing_position[3 * k], &fr.flowing_velocity[3 * k], &fr.flowing_spin[3 * k],
            r.flowing_radius[k]});
  for (std::size_t k = 0; k < r.n_base; ++k)
    f(Grain{r.base_id[k], 2, &fr.base_position[3 * k], &fr.base_velocity[3 * k], nullptr, r.base_radius[k]});
}

// The z extent of a frame's grains, spheres whole.
std::pair<double, double> z_extent(const FrameReader& r, const Frame& fr) {
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for_each_grain(r, fr, [&](const Grain& g) {
    lo = std::min(lo, g.x[2] - g.radius);
    hi = std::max(hi, g.x[2] + g.radius);
  });
  return {lo, hi};
}

std::ofstream open_or_throw(const std::string& path) {
  std::ofstream o(path);
  if (!o) throw std::runtime_error(path + ": cannot write");
  return o;
}

void close_or_throw(std::ofstream& o, const std::string& path) {
  o.flush();
  if (!o) throw std::runtime_error(path + ": write failed (disk full?)");
}

void lammps_frame(std::ostream& o, const FrameReader& r, const Frame& fr) {
  const auto [zlo, zhi] = z_extent(r, fr);
  // TIME before TIMESTEP, as LAMMPS's `dump_modify time yes` writes it and its reader skips it.
  o << "ITEM: TIME\n"
    << num(fr.t) << "\nITEM: TIMESTEP\n"
    << fr.step << "\nITEM: NUMBER OF ATOMS\n"
    << r.n_flowing + r.n_base << "\nITEM: BOX BOUNDS pp pp ff\n0 " << num(r.box.length) << "\n0 " << num(r.box.width)
    << "\n"
    << num(zlo) << " " << num(zhi) << "\n"
    << "ITEM: ATOMS id type x y z vx vy vz omegax omegay omegaz radius\n";
  for_each_grain(r, fr, [&](const Grain& g) {
    o << g.id + 1 << " " << g.type;
    for (int c = 0; c < 3; ++c) o << " " << num(g.x[c]);
    for (int c = 0; c < 3; ++c) o << " " << num(g.v[c]);
    for (int c = 0; c < 3; ++c) o << " " << (g.w ? num(g.w[c]) : "0");
    o << " " << num(g.radius) << "\n";
  });
}

void extxyz_frame(std::ostream& o, const FrameReader& r, const Frame& fr) {
  const auto [zlo, zhi] = z_extent(r, fr);
  o << r.n_flowing + r.n_base << "\n"
    << "Lattice=\"" << num(r.box.length) << " 0 0 0 " << num(r.box.width) << " 0 0 0 " << num(zhi - zlo)
    << "\" Origin=\"0 0 " << num(zlo) << "\" pbc=\"T T F\" "
    << "Properties=type:I:1:id:I:1:pos:R:3:velo:R:3:omega:R:3:radius:R:1 Time=" << num(fr.t) << " Step=" << fr.step
    << " base_offset=" << num(fr.base_offset) << "\n";
  for_each_grain(r, fr, [&](const Grain& g) {
    o << g.type << " " << g.id + 1;
    for (int c = 0; c < 3; ++c) o << " " << num(g.x[c]);
    for (int c = 0; c < 3; ++c) o << " " << num(g.v[c]);
    for (int c = 0; c < 3; ++c) o << " " << (g.w ? num(g.w[c]) : "0");
    o << " " << num(g.radius) << "\n";
  });
}

double phase_of(const FrameReader& r, double t) {
  if (r.frequency <= 0) return std::numeric_limits<double>::quiet_NaN();
  const double p = t * r.frequency;
  return p - std::floor(p);
}

// Frames per vibration cycle when the interval divides the period, else 0.
long frames_per_cycle(const FrameReader& r, std::size_t every) {
  if (r.frequency <= 0) return 0;
  const double p = 1.0 / (r.frequency * r.interval * static_cast<double>(every));
  const double n = std::round(p);
  return n >= 1 && std::abs(p - n) < 1e-6 * n ? static_cast<long>(n) : 0;
}

std::size_t write_table(const FrameReader& r, const std::vector<std::size_t>& picked, std::size_t every,
                        const std::string& dir) {
  const std::string partial = dir + ".partial";
  fs::remove_all(partial);
  fs::create_directories(partial);
  {
    const std::string index = partial + "/frames.dat";
    auto o = open_or_throw(index);
    o << "# frames of " << r.path << " (vibrochute export-frames --format table): one file frame-NNNNN.dat each\n"
      << "# k[1] frame[1] t[sqrt(d/g)] step[1] base_offset[d] phase[cycle, NaN on a fixed base]\n";
    for (std::size_t n = 0; n < picked.size(); ++n) {
      const std::size_t k = picked[n];
      o << n << " " << k << " " << num(r.t[k]) << " " << r.step[k] << " " << num(r.base_offset[k]) << " "
        << num(phase_of(r, r.t[k])) << "\n";
    }
    close_or_throw(o, index);
  }
  {
    const std::string gp = partial + "/frames.gp";
    auto o = open_or_throw(gp);
    o << "# generated by vibrochute export-frames: variables for figures/movie.gp and figures/phases.gp\n"
      << "n_frames = " << picked.size() << "\nbox_length = " << num(r.box.length)
      << "\nbox_width = " << num(r.box.width) << "\namplitude = " << num(r.amplitude)
      << "\nfrequency = " << num(r.frequency) << "\ngravity_angle = " << num(r.gravity_angle)
      << "\nframe_interval = " << num(r.interval * static_cast<double>(every))
      << "\nframes_per_cycle = " << frames_per_cycle(r, every) << "\nfirst_time = " << num(r.t[picked.front()])
      << "\nlast_time = " << num(r.t[picked.back()]) << "\n";
    close_or_throw(o, gp);
  }
  for (std::size_t n = 0; n < picked.size(); ++n) {
    char name[32];
    std::snprintf(name, sizeof name, "/frame-%05zu.dat", n);
    const std::string path = partial + name;
    auto o = open_or_throw(path);
    const Frame fr = r.read(picked[n]);
    o << "# frame " << picked[n] << " t = " << num(fr.t) << " step " << fr.step << " base_offset "
      << num(fr.base_offset) << "\n# x[d] y[d] z[d] radius[d] vx vy vz[sqrt(gd)] kind(0 flowing, 1 base) id\n";
    for_each_grain(r, fr, [&](const Grain& g) {
      o << short_num(g.x[0]) << " " << short_num(g.x[1]) << " " << short_num(g.x[2]) << " " << short_num(g.radius)
        << " " << short_num(g.v[0]) << " " << short_num(g.v[1]) << " " << short_num(g.v[2]) << " " << g.type - 1 << " "
        << g.id + 1 << "\n";
    });
    close_or_throw(o, path);
  }
  fs::remove_all(dir);
  fs::rename(partial, dir);
  return picked.size();
}

}  // namespace

std::string default_frame_output(const std::string& run_file, const std::string& format) {
  fs::path p(run_file);
  if (format == "lammps-dump") return p.replace_extension(".lammpstrj").string();
  if (format == "extxyz") return p.replace_extension(".extxyz").string();
  if (format == "xdmf") return xdmf_path(run_file);
  return p.replace_extension(".frames").string();
}

std::size_t export_frames(const std::string& run_file, const FrameExportOptions& o) {
  if (o.format != "lammps-dump" && o.format != "extxyz" && o.format != "xdmf" && o.format != "table")
    throw SceneError("--format", "", "unknown format '" + o.format + "': use " + kFrameFormats);
  if (o.every < 1) throw SceneError("--every", "", "must be at least 1");
  if (!fs::is_regular_file(run_file)) throw SceneError(run_file, "", "no such run file");
  std::unique_ptr<FrameReader> reader;
  try {
    reader = std::make_unique<FrameReader>(run_file);
  } catch (const SceneError&) {
    throw;
  } catch (const std::runtime_error& e) {
    throw SceneError(run_file, "", std::string("not a vibrochute run file (") + e.what() + ")");
  }
  const FrameReader& r = *reader;
  const std::string out = o.out.empty() ? default_frame_output(run_file, o.format) : o.out;
  std::vector<std::size_t> picked;
  for (std::size_t k = 0; k < r.count(); k += o.every) picked.push_back(k);
  if (o.format == "xdmf") {
    if (o.every != 1) throw SceneError("--every", "", "the XDMF sidecar lists every frame of the run file");
    // The sidecar names the run file relative to its own folder.
    const fs::path rel = fs::relative(fs::absolute(run_file), fs::absolute(out).parent_path());
    write_xdmf(r, rel.string(), out);
    return r.count();
  }
  if (o.format == "table") return write_table(r, picked, o.every, out);
  const std::string partial = out + ".partial";
  {
    auto f = open_or_throw(partial);
    for (std::size_t k : picked) {
      const Frame fr = r.read(k);
      if (o.format == "lammps-dump")
        lammps_frame(f, r, fr);
      else
        extxyz_frame(f, r, fr);
    }
    close_or_throw(f, partial);
  }
  fs::rename(partial, out);
  return picked.size();
}

}  // namespace vibrochute
