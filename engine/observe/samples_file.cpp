#include "observe/samples_file.hpp"

#include <stdexcept>

namespace vibrochute {

void write_samples(H5File& f, const ProfileSamples& s, const std::string& g) {
  const std::size_t n = s.size(), nb = s.bins.count;
  f.group(g);
  f.attr(g, "snapshots", static_cast<std::int64_t>(n));
  f.attr(g, "bins", static_cast<std::int64_t>(nb));
  f.attr(g, "bin_width", s.bins.width);
  f.attr(g, "z_lo", s.bins.z_lo);
  f.attr(g, "z_top", s.bins.top());
  f.attr(g, "area", s.area);
  f.attr(g, "phases", static_cast<std::int64_t>(s.phases));
  f.write(g + "/t", s.t, {n}, "sqrt(d/g)");
  f.write(g + "/step", s.step, {n}, "1");
  f.write(g + "/phase_index", s.phase_index, {n}, "1");
  f.write(g + "/phase", s.phase, {n}, "cycle");
  f.write(g + "/base_offset", s.base_offset, {n}, "d");
  f.write(g + "/mean_vx", s.mean_vx, {n}, "sqrt(g d)");
  f.write(g + "/flux", s.flux, {n}, "d^3 sqrt(g d)");
  f.write(g + "/below", s.below, {n}, "1");
  f.write(g + "/above", s.above, {n}, "1");
  std::vector<double> zc(nb);
  for (std::size_t b = 0; b < nb; ++b) zc[b] = s.bins.centre(b);
  f.write(g + "/bins/z", zc, {nb}, "d");
  const auto& info = bin_field_info();
  for (std::size_t k = 0; k < kBinFields; ++k) {
    const std::string name = g + "/bins/" + info[k].name;
    f.write(name, s.fields[k], {n, nb}, info[k].unit);
    f.attr(name, "meaning", std::string(info[k].meaning));
  }
}

ProfileSamples read_samples(const H5File& f, const std::string& g) {
  if (!f.exists(g)) throw std::runtime_error(f.path() + ": no " + g + " group (a run without sampling)");
  ProfileSamples s;
  const auto nb = static_cast<std::size_t>(f.read_int_attr(g, "bins"));
  const double width = f.read_double_attr(g, "bin_width");
  const double lo = f.read_double_attr(g, "z_lo");
  s.bins = DepthBins(lo, width, lo + static_cast<double>(nb) * width);
  if (s.bins.count != nb) throw std::runtime_error(f.path() + ": " + g + " bins do not match bin_width");
  s.area = f.read_double_attr(g, "area");
  s.phases = static_cast<std::size_t>(f.read_int_attr(g, "phases"));
  s.t = f.read_doubles(g + "/t");
  s.step = f.read_ints(g + "/step");
  s.phase_index = f.read_ints(g + "/phase_index");
  s.phase = f.read_doubles(g + "/phase");
  s.base_offset = f.read_doubles(g + "/base_offset");
  s.mean_vx = f.read_doubles(g + "/mean_vx");
  s.flux = f.read_doubles(g + "/flux");
  s.below = f.read_ints(g + "/below");
  s.above = f.read_ints(g + "/above");
  const auto& info = bin_field_info();
  for (std::size_t k = 0; k < kBinFields; ++k) {
    std::vector<std::size_t> dims;
    s.fields[k] = f.read_doubles(g + "/bins/" + info[k].name, &dims);
    if (s.fields[k].size() != s.size() * nb)
      throw std::runtime_error(f.path() + ": " + g + "/bins/" + info[k].name + " is not snapshots x bins");
  }
  return s;
}

}  // namespace vibrochute
