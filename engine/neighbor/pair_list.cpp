#include "neighbor/pair_list.hpp"

#include <atomic>
#include <stdexcept>
#include <string>

namespace vibrochute {

std::uint64_t PairList::next_generation() {
  static std::atomic<std::uint64_t> counter{0};
  return ++counter;
}

void PairList::require_springs_home(const char* who) const {
  if (springs_lent)
    throw std::logic_error(std::string(who) +
                           ": the pair list's springs are lent to the force loop (detail::return_springs first)");
}

void PairList::clear() {
  generation = next_generation();
  springs_lent = false;
  i.clear();
  j.clear();
  sx.clear();
  sy.clear();
  hx.clear();
  hy.clear();
  hz.clear();
}

void PairList::add(std::uint32_t a, std::uint32_t b, double shift_x, double shift_y) {
  i.push_back(a);
  j.push_back(b);
  sx.push_back(shift_x);
  sy.push_back(shift_y);
  hx.push_back(0.0);
  hy.push_back(0.0);
  hz.push_back(0.0);
}

void PairList::resize(std::size_t n) {
  // With headroom when it grows, as push_back would give: lists that creep up stop reallocating.
  const std::size_t room = i.capacity() < n ? n + n / 4 + 64 : 0;
  for (auto* v : {&i, &j}) {
    if (room) v->reserve(room);
    v->resize(n);
  }
  for (auto* v : {&sx, &sy, &hx, &hy, &hz}) {
    if (room) v->reserve(room);
    v->resize(n);
  }
}

}  // namespace vibrochute
