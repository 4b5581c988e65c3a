#pragma once
// The periodic box: periodic in x (flow, length L) and y (width W), open in z (no lid).
#include <cmath>

namespace vibrochute {

struct Box {
  double length = 10.0;  // L along x, units of d
  double width = 10.0;   // W along y

  double wrap_x(double x) const { return x - length * std::floor(x / length); }
  double wrap_y(double y) const { return y - width * std::floor(y / width); }
  double area() const { return length * width; }
};

}  // namespace vibrochute
