#pragma once
// Is the flow steady yet? A sequential test on the trailing record of v̄_x(t), the mean x-velocity of
// the flowing grains (paper Fig. 2), read as block means over whole base cycles
// (observe/cycle_average.hpp) and applied every check_interval once t >= start_time.
//
// Method: a trailing-window trend test with an equivalence bound (the "two one-sided tests" of
// Schuirmann 1987, applied to the drift), in the spirit of the sequential procedures of
// Robinson (2007, "A statistical process control approach to selecting a warm-up period") and
// Law & Kelton (Simulation Modeling and Analysis, sec. 9.5.1): unlike MSER on the whole record, which
// needs the record to hold its transient twice, only the last few windows are tested, so a transient
// that ends at T is confirmed by T + two windows when the noise allows it.
//
// At each check, with w = window and R the trailing record of k windows (k = 2, 3, ...):
//   statistics   tau_int from the residuals of the last tau_record_windows (6) windows about a
//                cubic in t (Sokal's windowing; a short record underestimates
//                tau_int), or the record's own if larger; the record must hold min_batches batches of
//                batch_tau tau_int (else a longer one is tried). The mean, the least-squares slope s
//                and their standard errors have their variances inflated by tau_int (Sokal 1997,
//                eq. 3.19): the equivalent of independent batches.
//   stopping     |mean v̄_x| over the last window < stop_speed.
//   accelerating over the last three windows a quadratic fit gives slopes above accel_threshold (g)
//                by three standard errors at both ends, and a slope that does not decay: the decay
//                rate lambda = -v''/v' (1 / tau for an exponential approach with time constant tau)
//                has its upper bound lambda + 3 se below 1 / accel_decay_time (1000): an approach
//                with tau <= 500 (lambda >= 0.002) is accelerating only if its rate is misread by
//                more than 0.001 + 3 se. A constant acceleration of 0.03 g on the fixed base's noise is
//                resolved within about 300 time units.
//   steady       the drift the record's slope makes over the horizon H, D = s H, is bounded within
//                the tolerance at one-sided confidence z: |D| + z se(D) <= drift_tolerance |mean|.
//                H = max(drift_horizon, t_R / ln(1 / drift_tolerance)), t_R the record's start
//                (the latest arrival of the plateau it shows); the sampler raises
//                drift_horizon to the averaging window, so the sampled mean cannot creep by more
//                than the tolerance. The second term makes the test exact for a cold exponential
//                approach v_inf (1 - exp(-t / tau_r)), whatever tau_r: the distance left to the
//                plateau is s tau_r, and the approach comes within tol of it at t = tau_r ln(1/tol),
//                where t / ln(1/tol) = tau_r. So a slow approach is held to a proportionally
//                smaller slope, and a flow long on its plateau is not held to a growing one. A creep of more than
//                drift_tolerance over H is never called steady (at 95 % confidence for z = 1.645), whatever v̄_x is. The
//                shortest record k >= 2 that passes is used; records grow (up to max_record_windows) only while the
//                slope stays insignificant (|s| < 3 se), so a longer record buys resolution, never a transient: a
//                transient that ends at T is confirmed by T + 2 w when two windows resolve the tolerance (se(D) <= tol
//                |mean| / z), later by the record that does.
//   relaxing     none of the above on a record of at least two windows: still approaching (a
//                significant slope that is not acceleration), or a drift not yet resolved.
//   transient    before start_time + two windows: too early to say.
// The bound (the longest transient a scene allows) is applied by the sampler, not here.
#include <cstddef>
#include <limits>
#include <string>
#include <vector>

#include "scene/scene.hpp"

namespace vibrochute {

enum class FlowState { transient, steady, stopping, accelerating, relaxing };
const char* flow_state_name(FlowState s);

// The first eight are the scene's [steady] keys (their defaults are Scene::SteadySpec's: make these
// with steady_criteria); the rest are the method's own.
struct SteadyCriteria {
  static constexpr double unset = std::numeric_limits<double>::quiet_NaN();
  double start_time = unset;        // no verdict before
  double check_interval = unset;    // sqrt(d/g)
  double window = unset;            // w, sqrt(d/g)
  double stop_speed = unset;        // sqrt(g d)
  double accel_threshold = unset;   // g
  double accel_decay_time = unset;  // sqrt(d/g): slower decay of the slope than this is acceleration
  double drift_tolerance = unset;   // relative change allowed over the horizon
  double drift_horizon = unset;     // the least H, sqrt(d/g) (the sampler raises it to the averaging window)
  double confidence_z = 2.0;        // one-sided bound on |D| (97.7 %)
  double batch_tau = 3.0;           // a record holds at least min_batches batches of batch_tau tau_int
  std::size_t min_batches = 3;
  std::size_t max_record_windows = 12;
  std::size_t tau_record_windows = 6;  // tau_int is measured on this many windows (a cubic follows them)
};

// The scene's criteria ([steady]), the method's own constants at their defaults.
SteadyCriteria steady_criteria(const Scene& scene);

struct SlopeFit {
  double slope = 0, se = 0;  // per unit of t
};
// Ordinary least squares slope of x(t), its standard error inflated by sqrt(tau_int) of the
// residuals (the noise is correlated).
SlopeFit fit_slope(const std::vector<double>& t, const std::vector<double>& x);

// The statistics of one trailing record.
struct RecordStats {
  double start = 0, length = 0;    // sqrt(d/g)
  double mean = 0, se = 0;         // from batch means
  double tau = 0;                  // tau_int, sqrt(d/g)
  double slope = 0, slope_se = 0;  // least squares on the batch means, g
  std::size_t batches = 0, batch_blocks = 0;
};
// x: block means at uniform spacing `spacing` (time units); the record is x[first, end). tau_floor
// (in blocks): the smallest tau_int to use (from a longer record, see reference_tau).
RecordStats record_stats(const std::vector<double>& x, std::size_t first, double spacing, double tau_floor,
                         const SteadyCriteria& c);
// tau_int (in blocks) of x[first, end) about a fitted cubic: the correlation time measured on a long
// record, with the slow part of a transient removed.
double reference_tau(const std::vector<double>& x, std::size_t first);
// A quadratic fit to x[first, end): the slope at both ends (g) and the decay rate of the slope,
// -v''/v' at the middle (1/sqrt(d/g)), with standard errors inflated by tau_int (>= tau_floor).
struct Acceleration {
  double start_slope = 0, end_slope = 0, slope_se = 0;
  double decay_rate = 0, decay_rate_se = 0;
};
Acceleration fit_acceleration(const std::vector<double>& x, std::size_t first, double spacing, double tau_floor);
// The horizon H over which the drift of a record that starts at record_start is judged (see above).
double drift_horizon(const SteadyCriteria& c, double record_start);

struct SteadyVerdict {
  FlowState state = FlowState::transient;
  double time = 0;                 // when the verdict was reached (end of the last block)
  double record_start = 0;         // start of the record the verdict rests on
  double mean = 0, se = 0;         // v̄_x over that record
  double tau = 0;                  // its tau_int (sqrt(d/g))
  double drift = 0, drift_se = 0;  // D = s H and its standard error (sqrt(g d))
  double drift_bound = 0;          // |D| + z se(D)
  double tolerance = 0;            // drift_tolerance |mean|
  double slope = 0, slope_se = 0;  // the record's slope (g)
  std::string reason;
};

// Classifies the block-mean series (t: block centres, ascending, uniform spacing) at the end of the
// last block.
SteadyVerdict classify_flow(const std::vector<double>& t, const std::vector<double>& v, const SteadyCriteria& c);

}  // namespace vibrochute
