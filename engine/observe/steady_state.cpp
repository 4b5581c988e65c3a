#include "observe/steady_state.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "observe/batch_means.hpp"

namespace vibrochute {

SteadyCriteria steady_criteria(const Scene& s) {
  SteadyCriteria c;
  c.start_time = s.steady.start_time;
  c.check_interval = s.steady.check_interval;
  c.window = s.steady.window;
  c.stop_speed = s.steady.stop_speed;
  c.accel_threshold = s.steady.accel_threshold;
  c.accel_decay_time = s.steady.accel_decay_time;
  c.drift_tolerance = s.steady.drift_tolerance;
  c.drift_horizon = s.steady.drift_horizon;
  return c;
}

const char* flow_state_name(FlowState s) {
  switch (s) {
    case FlowState::steady:
      return "steady";
    case FlowState::stopping:
      return "stopping";
    case FlowState::accelerating:
      return "accelerating";
    case FlowState::relaxing:
      return "relaxing";
    default:
      return "transient";
  }
}

namespace {
struct Line {
  double slope = 0, intercept = 0, sxx = 0, rss = 0;
};
// Least squares line through (t_i, x_i).
Line fit_line(const std::vector<double>& t, const std::vector<double>& x) {
  Line l;
  const std::size_t n = t.size();
  if (n < 2) return l;
  double tm = 0, xm = 0;
  for (std::size_t i = 0; i < n; ++i) tm += t[i], xm += x[i];
  tm /= static_cast<double>(n);
  xm /= static_cast<double>(n);
  double stx = 0;
  for (std::size_t i = 0; i < n; ++i) l.sxx += (t[i] - tm) * (t[i] - tm), stx += (t[i] - tm) * (x[i] - xm);
  if (!(l.sxx > 0)) return l;
  l.slope = stx / l.sxx;
  l.intercept = xm - l.slope * tm;
  for (std::size_t i = 0; i < n; ++i) {
    const double r = x[i] - l.intercept - l.slope * t[i];
    l.rss += r * r;
  }
  return l;
}

std::vector<double> index_times(std::size_t n, double spacing) {
  std::vector<double> t(n);
  for (std::size_t i = 0; i < n; ++i) t[i] = static_cast<double>(i) * spacing;
  return t;
}
}  // namespace

SlopeFit fit_slope(const std::vector<double>& t, const std::vector<double>& x) {
  SlopeFit out;
  const std::size_t n = t.size();
  if (n < 3) return out;
  const Line l = fit_line(t, x);
  if (!(l.sxx > 0)) return out;
  out.slope = l.slope;
  std::vector<double> r(n);
  for (std::size_t i = 0; i < n; ++i) r[i] = x[i] - l.intercept - l.slope * t[i];
  const double tau = integrated_autocorrelation_time(r).tau;
  out.se = std::sqrt(l.rss / static_cast<double>(n - 2) / l.sxx * std::max(1.0, tau));
  return out;
}

double reference_tau(const std::vector<double>& x, std::size_t first) {
  const std::size_t n = x.size() - std::min(first, x.size());
  if (n < 8) return 1.0;
  // Residuals about a cubic in time: the slow part of a transient does not inflate tau_int.
  Eigen::MatrixXd a(static_cast<Eigen::Index>(n), 4);
  Eigen::VectorXd y(static_cast<Eigen::Index>(n));
  for (std::size_t i = 0; i < n; ++i) {
    const double u = 2.0 * static_cast<double>(i) / static_cast<double>(n - 1) - 1.0;  // in [-1, 1]
    const auto r = static_cast<Eigen::Index>(i);
    a(r, 0) = 1, a(r, 1) = u, a(r, 2) = u * u, a(r, 3) = u * u * u;
    y(r) = x[first + i];
  }
  const Eigen::VectorXd coef = a.colPivHouseholderQr().solve(y);
  const Eigen::VectorXd res = y - a * coef;
  const AutocorrelationTime at = integrated_autocorrelation_time(std::vector<double>(res.data(), res.data() + n));
  // The windowed estimate is biased low by about (2 W + 1) / n on a record of n (Sokal 1997, eq. 3.20,
  // and the fit takes out what the cubic follows): undo it, so short records do not shrink error bars.
  const double bias = std::min(0.5, (2.0 * static_cast<double>(at.window) + 1.0) / static_cast<double>(n));
  return std::max(1.0, at.tau / (1.0 - bias));
}

RecordStats record_stats(const std::vector<double>& x, std::size_t first, double spacing, double tau_floor,
                         const SteadyCriteria& c) {
  RecordStats s;
  const std::size_t n = x.size() - std::min(first, x.size());
  s.start = static_cast<double>(first) * spacing;
  s.length = static_cast<double>(n) * spacing;
  if (n < 4) return s;
  const std::vector<double> r(x.begin() + static_cast<std::ptrdiff_t>(first), x.end());
  const std::vector<double> tr = index_times(n, 1.0);
  const Line l = fit_line(tr, r);
  std::vector<double> res(n);
  for (std::size_t i = 0; i < n; ++i) res[i] = r[i] - l.intercept - l.slope * tr[i];
  // tau_int: the record's own, or the longer record's if larger (a short record underestimates it).
  const double tau = std::max({1.0, tau_floor, integrated_autocorrelation_time(res).tau});
  s.tau = tau * spacing;
  s.batch_blocks = static_cast<std::size_t>(std::ceil(c.batch_tau * tau));
  s.batches = n / std::max<std::size_t>(1, s.batch_blocks);
  double m = 0;
  for (double v : r) m += v;
  s.mean = m / static_cast<double>(n);
  // Variances inflated by tau_int (Sokal 1997, eq. 3.19; the same factor applies to a least-squares
  // slope with a slowly varying regressor): the equivalent of independent batches of >= tau_int.
  const double var = l.rss / static_cast<double>(n - 2);
  s.se = std::sqrt(var * tau / static_cast<double>(n));
  s.slope = l.slope / spacing;
  s.slope_se = std::sqrt(var / l.sxx * tau) / spacing;
  return s;
}

Acceleration fit_acceleration(const std::vector<double>& x, std::size_t first, double spacing, double tau_floor) {
  Acceleration out;
  const std::size_t n = x.size() - std::min(first, x.size());
  if (n < 8) return out;
  const double half = 0.5 * static_cast<double>(n - 1) * spacing;
  Eigen::MatrixXd a(static_cast<Eigen::Index>(n), 3);
  Eigen::VectorXd y(static_cast<Eigen::Index>(n));
  for (std::size_t i = 0; i < n; ++i) {
    const double u = static_cast<double>(i) * spacing - half;  // centred time
    const auto r = static_cast<Eigen::Index>(i);
    a(r, 0) = 1, a(r, 1) = u, a(r, 2) = u * u;
    y(r) = x[first + i];
  }
  const Eigen::MatrixXd ata = a.transpose() * a;
  const Eigen::VectorXd coef = ata.ldlt().solve(a.transpose() * y);
  const Eigen::VectorXd res = y - a * coef;
  const double tau =
      std::max({1.0, tau_floor, integrated_autocorrelation_time(std::vector<double>(res.data(), res.data() + n)).tau});
  const Eigen::MatrixXd cov = ata.inverse() * (res.squaredNorm() / static_cast<double>(n - 3) * tau);
  const double b = coef(1), c2 = coef(2);
  out.start_slope = b - 2 * c2 * half;
  out.end_slope = b + 2 * c2 * half;
  out.slope_se = std::sqrt(cov(1, 1) + 4 * half * half * cov(2, 2));
  if (b != 0) {
    out.decay_rate = -2 * c2 / b;
    // Delta method; b and c are uncorrelated for a centred, symmetric u.
    out.decay_rate_se = std::sqrt(4 * cov(2, 2) / (b * b) + 4 * c2 * c2 * cov(1, 1) / (b * b * b * b));
  } else {
    out.decay_rate = 0;
    out.decay_rate_se = std::numeric_limits<double>::infinity();
  }
  return out;
}

double drift_horizon(const SteadyCriteria& c, double record_start) {
  // For a cold exponential approach v = v_inf (1 - exp(-t / tau_r)) the plateau is within tol at
  // t = tau_r ln(1 / tol): tau_r ~ t / ln(1 / tol) there, and the distance left is slope x tau_r.
  const double elapsed =
      c.drift_tolerance > 0 && c.drift_tolerance < 1 ? record_start / std::log(1.0 / c.drift_tolerance) : 0.0;
  return std::max(c.drift_horizon, elapsed);
}

SteadyVerdict classify_flow(const std::vector<double>& t, const std::vector<double>& v, const SteadyCriteria& c) {
  SteadyVerdict out;
  const std::size_t n = t.size();
  if (n < 8 || n != v.size()) {
    out.reason = "fewer than 8 blocks";
    return out;
  }
  const double spacing = (t.back() - t.front()) / static_cast<double>(n - 1);
  const double now = t.back() + 0.5 * spacing;
  out.time = now;
  if (now < c.start_time) {
    out.reason = "before steady.start_time";
    return out;
  }
  std::ostringstream why;
  const auto per_window = static_cast<std::size_t>(std::max(2.0, std::round(c.window / spacing)));
  // The first block that starts at or after start_time.
  std::size_t i0 = 0;
  while (i0 < n && t[i0] - 0.5 * spacing < c.start_time - 1e-9) ++i0;
  const std::size_t available = n - i0;

  // Stopping: the last window's mean speed below stop_speed.
  if (n >= per_window) {
    double m = 0;
    for (std::size_t i = n - per_window; i < n; ++i) m += v[i];
    m /= static_cast<double>(per_window);
    if (std::abs(m) < c.stop_speed) {
      out.state = FlowState::stopping;
      out.mean = m;
      why << "|mean v_x| = " << std::abs(m) << " < stop_speed " << c.stop_speed << " over the last " << c.window
          << " time units";
      out.reason = why.str();
      return out;
    }
  }
  if (available < 2 * per_window) {
    why << "record after steady.start_time shorter than two windows (" << 2 * c.window << ")";
    out.reason = why.str();
    return out;
  }
  out.state = FlowState::relaxing;
  // tau_int from the longest record the test may use (short records underestimate it).
  const std::size_t longest = std::min(available, c.tau_record_windows * per_window);
  const double tau_ref = reference_tau(v, n - longest);

  // Accelerating: over the last three windows the slope stays above accel_threshold and does not
  // decay: a quadratic fit v = a + b u + c u^2 gives the decay rate lambda = -2 c / b of the slope
  // (1 / tau_r for an exponential approach), and its upper confidence bound must be below
  // 1 / accel_decay_time.
  if (available >= 3 * per_window) {
    const Acceleration acc = fit_acceleration(v, n - 3 * per_window, spacing, tau_ref);
    const double max_rate = 1.0 / c.accel_decay_time;
    const bool above =
        acc.start_slope > c.accel_threshold + 3 * acc.slope_se && acc.end_slope > c.accel_threshold + 3 * acc.slope_se;
    if (above && acc.decay_rate + 3 * acc.decay_rate_se < max_rate) {
      out.state = FlowState::accelerating;
      out.slope = acc.end_slope;
      out.slope_se = acc.slope_se;
      out.record_start = now - 3 * c.window;
      why << "dv_x/dt = " << acc.start_slope << " to " << acc.end_slope << " +- " << acc.slope_se
          << " g over the last three windows, above accel_threshold " << c.accel_threshold << "; its decay rate "
          << acc.decay_rate << " +- " << acc.decay_rate_se << " is below 1/accel_decay_time = " << max_rate;
      out.reason = why.str();
      return out;
    }
  }

  // Steady: the shortest trailing record of >= 2 windows whose drift over the horizon is bounded
  // within the tolerance.
  double horizon = c.drift_horizon;
  bool tested = false;
  bool significant = false;
  for (std::size_t k = 2; k <= c.max_record_windows && k * per_window <= available; ++k) {
    const RecordStats s = record_stats(v, n - k * per_window, spacing, tau_ref, c);
    if (s.batches < c.min_batches) continue;  // too short for its tau_int: a longer record
    tested = true;
    out.record_start = now - static_cast<double>(k * per_window) * spacing;
    horizon = drift_horizon(c, out.record_start);
    const double drift = s.slope * horizon, drift_se = s.slope_se * horizon;
    out.mean = s.mean;
    out.se = s.se;
    out.tau = s.tau;
    out.slope = s.slope;
    out.slope_se = s.slope_se;
    out.drift = drift;
    out.drift_se = drift_se;
    out.drift_bound = std::abs(drift) + c.confidence_z * drift_se;
    // A drift below z standard errors of a mean over the horizon is the flow's own fluctuation, which
    // the sampled mean's error bar covers (the fixed base's slow wander, +-3 % over 100-200 time units).
    const double se_horizon = s.se * std::sqrt(s.length / horizon);
    out.tolerance = std::max(c.drift_tolerance * std::abs(s.mean), c.confidence_z * se_horizon);
    if (out.drift_bound <= out.tolerance) {
      out.state = FlowState::steady;
      why << "record t = " << out.record_start << " to " << now << " (tau_int " << s.tau << "): drift over the horizon "
          << horizon << " = " << drift << " +- " << drift_se << ", bound " << out.drift_bound
          << " <= " << c.drift_tolerance << " x mean " << s.mean;
      out.reason = why.str();
      return out;
    }
    significant = std::abs(s.slope) > 3 * s.slope_se;
    if (significant) break;  // a significant drift: a longer record holds more of it
  }
  if (!tested) {
    why << "record too short for its correlation time (tau_int " << tau_ref * spacing << "; fewer than "
        << c.min_batches << " batches of " << c.batch_tau << " tau_int in " << c.max_record_windows << " windows)";
  } else {
    why << (significant ? "still approaching: " : "drift not yet resolved: ") << "slope " << out.slope << " +- "
        << out.slope_se << " g on t = " << out.record_start << " to " << now << ", drift over the horizon " << horizon
        << " bound " << out.drift_bound << " > tolerance " << out.tolerance;
  }
  out.reason = why.str();
  return out;
}

}  // namespace vibrochute
