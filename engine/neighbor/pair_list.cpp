#include "neighbor/pair_list.hpp"

namespace vibrochute {

void PairList::clear() {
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

}  // namespace vibrochute
