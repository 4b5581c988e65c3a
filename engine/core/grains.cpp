#include "core/grains.hpp"

#include <algorithm>
#include <numeric>
#include <stdexcept>

namespace vibrochute {

std::array<Column*, 21> Grains::columns() {
  return {&x,
          &y,
          &z,
          &vx,
          &vy,
          &vz,
          &wx,
          &wy,
          &wz,
          &fx,
          &fy,
          &fz,
          &tx,
          &ty,
          &tz,
          &radius,
          &mass,
          &inv_mass,
          &pair_inv_mass,
          &inv_inertia,
          &z_rest};
}

void Grains::resize(std::size_t n) {
  for (auto* v : columns()) v->resize(n, 0.0);
  id.resize(n, 0);
}

std::size_t Grains::add(double px, double py, double pz, double r, double m, std::int64_t grain_id) {
  const std::size_t i = size();
  resize(i + 1);
  x[i] = px;
  y[i] = py;
  z[i] = pz;
  z_rest[i] = pz;
  radius[i] = r;
  mass[i] = m;
  inv_mass[i] = 1.0 / m;
  pair_inv_mass[i] = 1.0 / m;
  inv_inertia[i] = 1.0 / (0.4 * m * r * r);
  id[i] = grain_id;
  return i;
}

void Grains::permute(const std::vector<std::uint32_t>& from) {
  Column scratch;
  std::vector<std::int64_t> id_scratch;
  permute(from, scratch, id_scratch);
}

void Grains::permute(const std::vector<std::uint32_t>& from, Column& scratch, std::vector<std::int64_t>& id_scratch) {
  const std::size_t n = size();
  if (from.size() != n) throw std::invalid_argument("Grains::permute: a permutation of another size");
  scratch.resize(n);
  id_scratch.resize(n);
  for (auto* v : columns()) {
    for (std::size_t q = 0; q < n; ++q) scratch[q] = (*v)[from[q]];
    v->swap(scratch);
  }
  for (std::size_t q = 0; q < n; ++q) id_scratch[q] = id[from[q]];
  id.swap(id_scratch);
}

std::vector<std::uint32_t> slots_by_id(const Grains& g) {
  if (std::is_sorted(g.id.begin(), g.id.end())) return {};
  std::vector<std::uint32_t> order(g.size());
  std::iota(order.begin(), order.end(), 0u);
  std::sort(order.begin(), order.end(), [&](std::uint32_t a, std::uint32_t b) { return g.id[a] < g.id[b]; });
  return order;
}

const Grains& in_id_order(const Grains& g, Grains& copy) { return in_id_order(g, slots_by_id(g), copy); }

const Grains& in_id_order(const Grains& g, const std::vector<std::uint32_t>& by_id, Grains& copy) {
  if (by_id.empty()) return g;
  copy = g;
  copy.permute(by_id);
  return copy;
}

void Grains::zero_forces(std::size_t begin, std::size_t end) {
  end = std::min(end, size());
  if (begin >= end) return;
  for (auto* v : {&fx, &fy, &fz, &tx, &ty, &tz})
    std::fill(v->begin() + static_cast<std::ptrdiff_t>(begin), v->begin() + static_cast<std::ptrdiff_t>(end), 0.0);
}

}  // namespace vibrochute
