#pragma once
// Grains in structure-of-arrays form. Flowing grains occupy slots [0, n_flowing), base grains
// [n_flowing, size()). Base grains are rigid: never integrated, moved by the base kinematics.
#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "core/cache_aligned.hpp"

namespace vibrochute {

struct Grains {
  Column x, y, z;                // centre position, units of d
  Column vx, vy, vz;             // velocity, sqrt(g d)
  Column wx, wy, wz;             // angular velocity, sqrt(g/d)
  Column fx, fy, fz;             // force, m_d g
  Column tx, ty, tz;             // torque, m_d g d
  Column radius;                 // d
  Column mass;                   // m_d (mass of a grain of diameter d)
  Column inv_mass;               // 1/m for integration (0 for base grains)
  Column pair_inv_mass;          // 1/m entering m_eff = 1/(1/m_i + 1/m_j): 0 for a frozen base grain
  Column inv_inertia;            // 1/I, I = 0.4 m r^2 = m d^2 / 10 (0 for base grains)
  Column z_rest;                 // base grains: z at rest (z_b = 0); unused for flowing grains
  std::vector<std::int64_t> id;  // stable identity: survives re-sorting and restarts
  std::size_t n_flowing = 0;

  std::size_t size() const { return x.size(); }
  std::size_t n_base() const { return size() - n_flowing; }
  bool is_base(std::size_t i) const { return i >= n_flowing; }

  // Every per-grain column of doubles (id aside), for what is done to them all alike.
  std::array<Column*, 21> columns();
  void resize(std::size_t n);
  // Appends one grain at rest; returns its slot.
  std::size_t add(double px, double py, double pz, double r, double m, std::int64_t grain_id);
  // Renumbers the slots: slot q takes what slot from[q] held (every column, ids included). `from` is
  // a permutation that keeps flowing grains in [0, n_flowing).
  void permute(const std::vector<std::uint32_t>& from);
  // The same with the caller's scratch, so that a renumbering rebuild allocates nothing once grown.
  void permute(const std::vector<std::uint32_t>& from, Column& scratch, std::vector<std::int64_t>& id_scratch);
  // Forces and torques of slots [begin, end) to zero (a team member zeroes its own share).
  void zero_forces(std::size_t begin = 0, std::size_t end = SIZE_MAX);
};

// The slots in ascending grain id: outputs write grains in this order, so a file lists them alike
// whether or not the run renumbered its slots (run.reorder). Empty when slot k holds the k-th
// smallest id already (every run without renumbering).
std::vector<std::uint32_t> slots_by_id(const Grains& g);
// The slot of the q-th grain in id order, from slots_by_id's answer.
inline std::size_t slot_at(const std::vector<std::uint32_t>& by_id, std::size_t q) {
  return by_id.empty() ? q : by_id[q];
}
// The grains in id order: `g` itself when already so, else a renumbered copy kept in `copy`.
const Grains& in_id_order(const Grains& g, Grains& copy);
// The same from slots_by_id's answer, when the caller needs it too.
const Grains& in_id_order(const Grains& g, const std::vector<std::uint32_t>& by_id, Grains& copy);

}  // namespace vibrochute
