#include "io/frames.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <stdexcept>

namespace vibrochute {
namespace fs = std::filesystem;

FrameRecorder::FrameRecorder(const Scene& s, const std::string& run_file, std::size_t segment_bytes)
    : interval_(s.frames.interval),
      start_time_(s.frames.start),
      clock_(s.start_dt()),
      box_(s.box),
      amplitude_(s.vibrated() ? s.vibration.amplitude : 0.0),
      frequency_(s.vibrated() ? s.vibration.frequency : 0.0),
      gravity_angle_(s.gravity.angle),
      dir_(run_file + ".frames"),
      segment_bytes_(segment_bytes) {
  if (on()) next_step_ = step_of(0);
}

std::int64_t FrameRecorder::step_of(std::size_t k) const {
  return clock_.step_at(start_time_ + static_cast<double>(k) * interval_);
}

void FrameRecorder::set_clock(const StepClock& clock) {
  clock_ = clock;
  if (on()) next_step_ = step_of(count());
}

std::string FrameRecorder::segment_path(std::size_t first) const {
  char name[40];
  std::snprintf(name, sizeof name, "segment-%010zu.h5", first);
  return (fs::path(dir_) / name).string();
}

std::vector<std::size_t> FrameRecorder::segment_starts() const {
  std::vector<std::size_t> out;
  if (!fs::is_directory(dir_)) return out;
  for (const auto& e : fs::directory_iterator(dir_)) {
    const std::string name = e.path().filename().string();
    std::size_t first = 0;
    if (name.size() == 21 && name.rfind("segment-", 0) == 0 && name.substr(18) == ".h5" &&
        std::sscanf(name.c_str() + 8, "%zu", &first) == 1)
      out.push_back(first);
  }
  std::sort(out.begin(), out.end());
  return out;
}

void FrameRecorder::start() {
  if (!on()) return;
  remove_segments();
  committed_ = 0;
  next_step_ = step_of(0);
}

void FrameRecorder::record(const Simulation& sim) {
  const Grains& g = sim.grains();
  if (count() == 0 && t_.empty()) {
    n_flowing_ = g.n_flowing;
    n_base_ = g.n_base();
  }
  if (g.n_flowing != n_flowing_ || g.n_base() != n_base_)
    throw std::logic_error("frames: the number of grains changed during the run");
  t_.push_back(sim.time());
  step_.push_back(sim.steps());
  offset_.push_back(sim.physics().motion.offset(sim.time()));
  const auto by_id = slots_by_id(g);  // grain by grain in id order, whatever the slots (run.reorder)
  for (std::size_t q = 0; q < g.size(); ++q) {
    const std::size_t k = slot_at(by_id, q);
    if (k < g.n_flowing) {
      flowing_position_.insert(flowing_position_.end(), {box_.wrap_x(g.x[k]), box_.wrap_y(g.y[k]), g.z[k]});
      flowing_velocity_.insert(flowing_velocity_.end(), {g.vx[k], g.vy[k], g.vz[k]});
      flowing_spin_.insert(flowing_spin_.end(), {g.wx[k], g.wy[k], g.wz[k]});
    } else {
      base_position_.insert(base_position_.end(), {box_.wrap_x(g.x[k]), box_.wrap_y(g.y[k]), g.z[k]});
      base_velocity_.insert(base_velocity_.end(), {g.vx[k], g.vy[k], g.vz[k]});
    }
  }
  next_step_ = step_of(count());
  // A frame of the same step is never taken twice (frames.interval >= run.dt).
  if (next_step_ <= sim.steps()) next_step_ = sim.steps() + 1;
  // Three flowing and two base arrays of doubles.
  if (8 * (3 * flowing_position_.size() + 2 * base_position_.size()) >= segment_bytes_) commit();
}

void FrameRecorder::commit() {
  if (t_.empty()) return;
  fs::create_directories(dir_);
  const std::string path = segment_path(committed_), partial = path + ".partial";
  const std::size_t n = t_.size();
  {
    auto f = H5File::create(partial);
    f.attr("/", "first", static_cast<std::int64_t>(committed_));
    f.attr("/", "n_flowing", static_cast<std::int64_t>(n_flowing_));
    f.attr("/", "n_base", static_cast<std::int64_t>(n_base_));
    f.write("/t", t_, {n});
    f.write("/step", step_, {n});
    f.write("/base_offset", offset_, {n});
    f.write("/flowing/position", flowing_position_, {n, n_flowing_, 3});
    f.write("/flowing/velocity", flowing_velocity_, {n, n_flowing_, 3});
    f.write("/flowing/angular_velocity", flowing_spin_, {n, n_flowing_, 3});
    f.write("/base/position", base_position_, {n, n_base_, 3});
    f.write("/base/velocity", base_velocity_, {n, n_base_, 3});
  }
  fs::rename(partial, path);
  committed_ += n;
  for (auto* v :
       {&t_, &offset_, &flowing_position_, &flowing_velocity_, &flowing_spin_, &base_position_, &base_velocity_})
    v->clear();
  step_.clear();
}

void FrameRecorder::save(H5File& f, const std::string& group) {
  if (!on()) return;
  commit();
  f.group(group);
  f.attr(group, "committed", static_cast<std::int64_t>(committed_));
  f.attr(group, "n_flowing", static_cast<std::int64_t>(n_flowing_));
  f.attr(group, "n_base", static_cast<std::int64_t>(n_base_));
}

void FrameRecorder::load(const H5File& f, const std::string& group) {
  if (!on()) return;
  if (!f.exists(group)) throw std::runtime_error(f.path() + ": the checkpoint holds no frame count");
  committed_ = static_cast<std::size_t>(f.read_int_attr(group, "committed"));
  n_flowing_ = static_cast<std::size_t>(f.read_int_attr(group, "n_flowing"));
  n_base_ = static_cast<std::size_t>(f.read_int_attr(group, "n_base"));
  // Segments written after the checkpoint hold frames the resumed run takes again.
  std::size_t covered = 0;
  for (std::size_t first : segment_starts()) {
    if (first >= committed_) {
      fs::remove(segment_path(first));
      continue;
    }
    if (first != covered) break;
    covered += static_cast<std::size_t>(H5File::open(segment_path(first)).shape("/t").at(0));
  }
  if (covered != committed_)
    throw std::runtime_error(dir_ + ": frame segments cover " + std::to_string(covered) + " of the " +
                             std::to_string(committed_) + " frames the checkpoint counts");
  next_step_ = step_of(committed_);
}

void FrameRecorder::write(H5File& f, const Grains& slots) {
  if (!on()) return;
  Grains copy;
  const Grains& g = in_id_order(slots, copy);  // as the frames list them
  const std::size_t n = count();
  const std::string G = "/frames";
  f.group(G);
  f.attr(G, "count", static_cast<std::int64_t>(n));
  f.attr(G, "interval", interval_);
  f.attr(G, "start", start_time_);
  f.attr(G, "n_flowing", static_cast<std::int64_t>(g.n_flowing));
  f.attr(G, "n_base", static_cast<std::int64_t>(g.n_base()));
  f.attr(G, "box_length", box_.length);
  f.attr(G, "box_width", box_.width);
  f.attr(G, "amplitude", amplitude_);
  f.attr(G, "frequency", frequency_);
  f.attr(G, "gravity_angle", gravity_angle_);
  const std::size_t nf = g.n_flowing, nb = g.n_base();
  f.write(G + "/flowing/radius", std::vector<double>(g.radius.begin(), g.radius.begin() + nf), {nf}, "d");
  f.write(G + "/flowing/id", std::vector<std::int64_t>(g.id.begin(), g.id.begin() + nf), {nf}, "1");
  f.write(G + "/base/radius", std::vector<double>(g.radius.begin() + nf, g.radius.end()), {nb}, "d");
  f.write(G + "/base/id", std::vector<std::int64_t>(g.id.begin() + nf, g.id.end()), {nb}, "1");
  // 0 .. n-1: the point list of each set's Polyvertex topology in the XDMF sidecar (io/xdmf.hpp),
  // which ParaView's Xdmf3 reader needs spelled out.
  for (const auto& [set, n_set] : {std::pair<std::string, std::size_t>{"flowing", nf}, {"base", nb}}) {
    std::vector<std::int64_t> vertex(n_set);
    for (std::size_t k = 0; k < n_set; ++k) vertex[k] = static_cast<std::int64_t>(k);
    f.write(G + "/" + set + "/vertex", vertex, {n_set}, "1");
  }
  if (n == 0) return;
  struct Array {
    std::string name;
    std::size_t grains;
    const char* unit;
    std::vector<double>* buffer;
  };
  const Array arrays[] = {{"/flowing/position", nf, "d", &flowing_position_},
                          {"/flowing/velocity", nf, "sqrt(g d)", &flowing_velocity_},
                          {"/flowing/angular_velocity", nf, "sqrt(g/d)", &flowing_spin_},
                          {"/base/position", nb, "d", &base_position_},
                          {"/base/velocity", nb, "sqrt(g d)", &base_velocity_}};
  for (const auto& a : arrays)
    if (a.grains > 0) f.create_chunked(G + a.name, {n, a.grains, 3}, {1, a.grains, 3}, a.unit);
  std::vector<double> t, offset;
  std::vector<std::int64_t> step;
  std::size_t at = 0;
  for (std::size_t first : segment_starts()) {
    if (first >= committed_) break;
    if (first != at)
      throw std::runtime_error(dir_ + ": the frame segments do not follow each other: the one after frame " +
                               std::to_string(at) + " starts at frame " + std::to_string(first));
    const auto s = H5File::open(segment_path(first));
    for (const auto& a : arrays)
      if (a.grains > 0) f.write_rows(G + a.name, first, s.read_doubles(a.name));
    const auto st = s.read_doubles("/t");
    t.insert(t.end(), st.begin(), st.end());
    const auto so = s.read_doubles("/base_offset");
    offset.insert(offset.end(), so.begin(), so.end());
    const auto ss = s.read_ints("/step");
    step.insert(step.end(), ss.begin(), ss.end());
    at += st.size();
  }
  if (at != committed_)
    throw std::runtime_error(dir_ + ": frame segments hold " + std::to_string(at) + " of " +
                             std::to_string(committed_) + " frames");
  for (const auto& a : arrays)
    if (a.grains > 0) f.write_rows(G + a.name, committed_, *a.buffer);
  t.insert(t.end(), t_.begin(), t_.end());
  offset.insert(offset.end(), offset_.begin(), offset_.end());
  step.insert(step.end(), step_.begin(), step_.end());
  f.write(G + "/t", t, {n}, "sqrt(d/g)");
  f.write(G + "/step", step, {n}, "1");
  f.write(G + "/base_offset", offset, {n}, "d");
}

void FrameRecorder::remove_segments() const {
  std::error_code ec;
  fs::remove_all(dir_, ec);
}

FrameReader::FrameReader(const std::string& run_file) : path(run_file), file_(H5File::open(run_file)) {
  if (!file_.exists("/frames") || file_.read_int_attr("/frames", "count") == 0)
    throw SceneError(run_file, "frames.interval",
                     "the run holds no frames: run its scene with --set frames.interval=T (T the time between "
                     "frames, sqrt(d/g))");
  const std::string G = "/frames";
  box.length = file_.read_double_attr(G, "box_length");
  box.width = file_.read_double_attr(G, "box_width");
  interval = file_.read_double_attr(G, "interval");
  start = file_.read_double_attr(G, "start");
  amplitude = file_.read_double_attr(G, "amplitude");
  frequency = file_.read_double_attr(G, "frequency");
  gravity_angle = file_.read_double_attr(G, "gravity_angle");
  n_flowing = static_cast<std::size_t>(file_.read_int_attr(G, "n_flowing"));
  n_base = static_cast<std::size_t>(file_.read_int_attr(G, "n_base"));
  t = file_.read_doubles(G + "/t");
  base_offset = file_.read_doubles(G + "/base_offset");
  step = file_.read_ints(G + "/step");
  flowing_radius = file_.read_doubles(G + "/flowing/radius");
  base_radius = file_.read_doubles(G + "/base/radius");
  flowing_id = file_.read_ints(G + "/flowing/id");
  base_id = file_.read_ints(G + "/base/id");
}

Frame FrameReader::read(std::size_t k) const {
  if (k >= count()) throw std::out_of_range(path + ": no frame " + std::to_string(k));
  Frame fr;
  fr.t = t[k];
  fr.step = step[k];
  fr.base_offset = base_offset[k];
  fr.flowing_position = file_.read_rows("/frames/flowing/position", k, 1);
  fr.flowing_velocity = file_.read_rows("/frames/flowing/velocity", k, 1);
  fr.flowing_spin = file_.read_rows("/frames/flowing/angular_velocity", k, 1);
  fr.base_position = file_.read_rows("/frames/base/position", k, 1);
  fr.base_velocity = file_.read_rows("/frames/base/velocity", k, 1);
  return fr;
}

}  // namespace vibrochute
