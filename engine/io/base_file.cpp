#include "io/base_file.hpp"

#include <cstdio>
#include <filesystem>

namespace vibrochute {

void write_base_group(H5File& f, const BumpyBase& base) {
  const std::size_t n = base.size();
  std::vector<double> pos(3 * n);
  for (std::size_t k = 0; k < n; ++k) {
    pos[3 * k] = base.x[k];
    pos[3 * k + 1] = base.y[k];
    pos[3 * k + 2] = base.z[k];
  }
  f.write("/base/position", pos, {n, 3}, "d");
  f.write("/base/radius", base.radius, {n}, "d");
  f.attr("/base", "count", static_cast<std::int64_t>(n));
  f.attr("/base", "thickness", base.thickness);
  f.attr("/base", "bed_count", base.bed_count);
  f.attr("/base", "pour_time", base.pour_time);
  f.attr("/base", "max_speed_at_rest", base.max_speed_at_rest);
  f.attr("/base", "slab_mid_in_bed", base.slab_mid);
  f.attr("/base", "keep", base.keep);
}

void write_base_file(const std::string& path, const BumpyBase& base, const Scene& scene, const Provenance& p) {
  const std::string partial = path + ".partial";
  {
    auto f = H5File::create(partial);
    write_provenance(f, scene, p);
    write_base_group(f, base);
  }
  std::filesystem::rename(partial, path);
}

BumpyBase read_base_file(const std::string& path) {
  if (!std::filesystem::exists(path)) throw SceneError("scene", "base.file", "no such file: " + path);
  try {
    auto f = H5File::open(path);
    BumpyBase b;
    std::vector<std::size_t> dims;
    const auto pos = f.read_doubles("/base/position", &dims);
    if (dims.size() != 2 || dims[1] != 3) throw std::runtime_error("/base/position is not N x 3");
    b.radius = f.read_doubles("/base/radius");
    if (b.radius.size() != dims[0]) throw std::runtime_error("/base/radius does not match /base/position");
    for (std::size_t k = 0; k < dims[0]; ++k) {
      b.x.push_back(pos[3 * k]);
      b.y.push_back(pos[3 * k + 1]);
      b.z.push_back(pos[3 * k + 2]);
    }
    b.thickness = f.read_double_attr("/base", "thickness");
    b.keep = f.read_string_attr("/base", "keep");
    return b;
  } catch (const std::runtime_error& e) {
    throw SceneError("scene", "base.file", std::string("not a vibrochute base file: ") + e.what());
  }
}

}  // namespace vibrochute
