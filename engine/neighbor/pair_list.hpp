#pragma once
// Candidate contact pairs (i < j by slot) with their periodic image shift and, next to them, the
// tangential spring of the contact history, so the force loop streams through one structure.
#include <cstddef>
#include <cstdint>
#include <vector>

namespace vibrochute {

struct PairList {
  std::vector<std::uint32_t> i, j;
  std::vector<double> sx, sy;      // added to x_i - x_j: the periodic image of j nearest to i
  std::vector<double> hx, hy, hz;  // tangential spring displacement of i relative to j (contact history)
  // A number no other list state had: drawn anew by clear() and by edit_history(), so scratch
  // indexed by pair (the force loop's contact list) knows when it no longer describes the list.
  std::uint64_t generation = next_generation();
  // While set, the open contacts' springs live in the force loop's workspace (ContactSprings,
  // contact_selection.hpp) and hx, hy, hz hold zero for them: detail::return_springs brings them
  // back. What reads or rebuilds the springs requires them home.
  bool springs_lent = false;
  void require_springs_home(const char* who) const;

  std::size_t size() const { return i.size(); }
  void clear();
  void add(std::uint32_t a, std::uint32_t b, double shift_x, double shift_y);
  // n pairs, every field zero: a builder's room, written by index, then cut to size.
  void resize(std::size_t n);
  // Call after setting springs from outside the force loop (restarts, tests).
  void edit_history() { generation = next_generation(); }
  static std::uint64_t next_generation();
};

}  // namespace vibrochute
