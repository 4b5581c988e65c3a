#pragma once
// Grains in structure-of-arrays form. Flowing grains occupy slots [0, n_flowing), base grains
// [n_flowing, size()). Base grains are rigid: never integrated, moved by the base kinematics.
#include <cstddef>
#include <cstdint>
#include <vector>

namespace vibrochute {

struct Grains {
  std::vector<double> x, y, z;        // centre position, units of d
  std::vector<double> vx, vy, vz;     // velocity, sqrt(g d)
  std::vector<double> wx, wy, wz;     // angular velocity, sqrt(g/d)
  std::vector<double> fx, fy, fz;     // force, m_d g
  std::vector<double> tx, ty, tz;     // torque, m_d g d
  std::vector<double> radius;         // d
  std::vector<double> mass;           // m_d (mass of a grain of diameter d)
  std::vector<double> inv_mass;       // 1/m for integration (0 for base grains)
  std::vector<double> pair_inv_mass;  // 1/m entering m_eff = 1/(1/m_i + 1/m_j): 0 for a frozen base grain
  std::vector<double> inv_inertia;    // 1/I, I = 0.4 m r^2 = m d^2 / 10 (0 for base grains)
  std::vector<double> z_rest;         // base grains: z at rest (z_b = 0); unused for flowing grains
  std::vector<std::int64_t> id;       // stable identity: survives re-sorting and restarts
  std::size_t n_flowing = 0;

  std::size_t size() const { return x.size(); }
  std::size_t n_base() const { return size() - n_flowing; }
  bool is_base(std::size_t i) const { return i >= n_flowing; }

  void resize(std::size_t n);
  // Appends one grain at rest; returns its slot.
  std::size_t add(double px, double py, double pz, double r, double m, std::int64_t grain_id);
  // Forces and torques of slots [begin, end) to zero (a team member zeroes its own share).
  void zero_forces(std::size_t begin = 0, std::size_t end = SIZE_MAX);
};

}  // namespace vibrochute
