#pragma once
// Granular temperature in a bin, per component (g d):
//   T_a(z) = <c_a^2>_b - <c_a>_b^2,   a = x, y, z;   T = (T_x + T_y + T_z) / 3,
// where <.>_b averages over every grain-visit to the bin in the snapshots averaged (the pooled
// sums). It is the mean squared fluctuation about the bin's mean velocity over those snapshots
// (Silbert et al. 2001), so for a time average it includes the snapshot-to-snapshot wandering of the
// bin mean, and for a phase-resolved average it is the fluctuation about that phase's mean (the
// coherent oscillation a vibrated base drives is then left out).
// Vibro-fluidised beds: S = A^2 omega^2 / (g d) sets T (Bhateja et al. 2016; the paper's Sec. I).
#include <cmath>
#include <limits>

namespace vibrochute {

// From the pooled count n, sum c and sum c^2 of one component. NaN for an empty bin. Clamped at 0
// (round-off can make a zero variance slightly negative).
inline double granular_temperature(double n, double sum_c, double sum_c2) {
  if (!(n > 0)) return std::numeric_limits<double>::quiet_NaN();
  const double mean = sum_c / n;
  const double t = sum_c2 / n - mean * mean;
  return t > 0 ? t : 0.0;
}

}  // namespace vibrochute
