#pragma once
// Is the flow steady yet? A detector on the series v̄_x(t) (mean x-velocity of all flowing grains,
// the paper's Fig. 2), applied every check_interval once t >= start_time. Stated criterion:
//
//   stopping      the flow has ceased: |v̄_x| < stop_speed averaged over the last window
//                 (a flow at theta below the flow range stops).
//   accelerating  v̄_x rises without settling: on each of the last three windows the fitted slope
//                 dv̄_x/dt exceeds accel_threshold (g) by three standard errors, and the last slope
//                 is at least accel_persistence (0.7) of the first. Above the flow range the
//                 acceleration tends to a constant (ratio ~1); a relaxation towards a steady value
//                 has ratio exp(-2 window / tau) and passes only for tau > 2 window / ln(1/0.7)
//                 = 140 time units. (A vibrated base at 26 deg, A = 0.1 d, f = 3 f_g relaxes with
//                 ratios 0.3-0.6 over t = 40-175 and settles near t = 450; 0.5 would have called it
//                 accelerating at t = 115.)
//   steady        MSER-5 (White 1997; White, Cobb & Spratt 2000): batch the series in means of 5
//                 values, pick the truncation d* that minimises the marginal standard error
//                 MSER(d) = sum_{i>d} (y_i - ybar_d)^2 / (k - d)^2 over d <= k - (one window), and
//                 accept only if d* <= k / 2 (the standard rule: the series is then long enough to
//                 hold its transient twice); the record after d* spans at least two windows; and
//                 it shows no drift: its two halves' means differ by less than 3 standard errors
//                 (batch means) or by less than drift_tolerance of the mean, and so does the change
//                 over the record of a straight line fitted to it (slope se inflated by tau_int).
//   transient     none of the above yet.
// The bound (the longest transient a scene allows) is applied by the run loop, not here.
#include <cstddef>
#include <string>
#include <vector>

namespace vibrochute {

enum class FlowState { transient, steady, stopping, accelerating };
const char* flow_state_name(FlowState s);

struct SteadyCriteria {
  double start_time = 20.0;         // no verdict before (the loose column's fall takes ~7 time units)
  double check_interval = 5.0;      // sqrt(d/g)
  double window = 25.0;             // sqrt(d/g)
  double stop_speed = 0.01;         // sqrt(g d)
  double accel_threshold = 0.01;    // g
  double accel_persistence = 0.7;   // last / first slope of the three windows
  double drift_tolerance = 0.01;    // relative
  std::size_t mser_batch = 5;       // values per MSER batch
};

struct MserResult {
  std::size_t truncation = 0;  // index into the original series of the first kept value
  std::size_t batches = 0;     // k
  bool accepted = false;       // d* <= k / 2
  double statistic = 0;        // MSER(d*)
};
// MSER-m on x; min_tail_batches: the smallest record d may leave (never fewer than 5 batches).
MserResult mser(const std::vector<double>& x, std::size_t batch = 5, std::size_t min_tail_batches = 1);

struct SlopeFit {
  double slope = 0, se = 0;  // per unit of t
};
// Ordinary least squares slope of x(t), its standard error inflated by sqrt(tau_int) of the
// residuals (the noise is correlated).
SlopeFit fit_slope(const std::vector<double>& t, const std::vector<double>& x);

struct SteadyVerdict {
  FlowState state = FlowState::transient;
  double time = 0;              // when the verdict was reached
  double truncation_time = 0;   // MSER truncation point (steady)
  double mean = 0, se = 0;      // v̄_x over the kept record (steady) or the last window
  double tau = 0;               // tau_int of the kept record (sqrt(d/g))
  double drift = 0, drift_se = 0;
  double slope = 0, slope_se = 0;  // the last window's slope (g)
  std::string reason;
};

// Classifies the series (t ascending, spacing uniform) at time now = t.back().
SteadyVerdict classify_flow(const std::vector<double>& t, const std::vector<double>& v, const SteadyCriteria& c);

}  // namespace vibrochute
