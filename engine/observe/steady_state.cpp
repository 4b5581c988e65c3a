#include "observe/steady_state.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "observe/batch_means.hpp"

namespace vibrochute {

const char* flow_state_name(FlowState s) {
  switch (s) {
    case FlowState::steady: return "steady";
    case FlowState::stopping: return "stopping";
    case FlowState::accelerating: return "accelerating";
    default: return "transient";
  }
}

MserResult mser(const std::vector<double>& x, std::size_t batch, std::size_t min_tail_batches) {
  MserResult out;
  batch = std::max<std::size_t>(1, batch);
  // A tail of a few batches has a tiny spread by chance and would always win (MSER's end artefact).
  min_tail_batches = std::max<std::size_t>(5, min_tail_batches);
  const std::size_t k = x.size() / batch;
  out.batches = k;
  if (k < 2 * min_tail_batches) return out;
  // The batches are taken from the end so that the newest values are always used.
  const std::size_t first = x.size() - k * batch;
  std::vector<double> y(k, 0.0);
  for (std::size_t i = 0; i < k; ++i) {
    for (std::size_t j = 0; j < batch; ++j) y[i] += x[first + i * batch + j];
    y[i] /= static_cast<double>(batch);
  }
  // Suffix sums give MSER(d) for every d in one pass.
  double s1 = 0, s2 = 0;
  std::vector<double> stat(k, 0.0);
  for (std::size_t i = k; i-- > 0;) {
    s1 += y[i];
    s2 += y[i] * y[i];
    const double m = static_cast<double>(k - i);
    const double ss = std::max(0.0, s2 - s1 * s1 / m);
    stat[i] = ss / (m * m);
  }
  std::size_t best = 0;
  for (std::size_t d = 1; d + min_tail_batches <= k; ++d)
    if (stat[d] < stat[best]) best = d;
  out.truncation = first + best * batch;
  out.statistic = stat[best];
  out.accepted = best <= k / 2;
  return out;
}

SlopeFit fit_slope(const std::vector<double>& t, const std::vector<double>& x) {
  SlopeFit out;
  const std::size_t n = t.size();
  if (n < 3) return out;
  double tm = 0, xm = 0;
  for (std::size_t i = 0; i < n; ++i) tm += t[i], xm += x[i];
  tm /= static_cast<double>(n);
  xm /= static_cast<double>(n);
  double stt = 0, stx = 0;
  for (std::size_t i = 0; i < n; ++i) stt += (t[i] - tm) * (t[i] - tm), stx += (t[i] - tm) * (x[i] - xm);
  if (!(stt > 0)) return out;
  out.slope = stx / stt;
  std::vector<double> r(n);
  double rss = 0;
  for (std::size_t i = 0; i < n; ++i) {
    r[i] = x[i] - xm - out.slope * (t[i] - tm);
    rss += r[i] * r[i];
  }
  const double tau = integrated_autocorrelation_time(r).tau;
  out.se = std::sqrt(rss / static_cast<double>(n - 2) / stt * std::max(1.0, tau));
  return out;
}

namespace {
struct Range {
  std::vector<double> t, v;
};
Range tail(const std::vector<double>& t, const std::vector<double>& v, double from, double to) {
  Range r;
  for (std::size_t i = 0; i < t.size(); ++i)
    if (t[i] >= from && t[i] <= to) r.t.push_back(t[i]), r.v.push_back(v[i]);
  return r;
}
double mean_of(const std::vector<double>& x) {
  double s = 0;
  for (double v : x) s += v;
  return x.empty() ? 0.0 : s / static_cast<double>(x.size());
}
}  // namespace

SteadyVerdict classify_flow(const std::vector<double>& t, const std::vector<double>& v, const SteadyCriteria& c) {
  SteadyVerdict out;
  if (t.size() < 8 || t.size() != v.size()) return out;
  const double now = t.back();
  out.time = now;
  if (now < c.start_time) {
    out.reason = "before steady.start_time";
    return out;
  }
  const double dt = (t.back() - t.front()) / static_cast<double>(t.size() - 1);
  std::ostringstream why;

  // Stopping: the last window's mean speed below stop_speed.
  const Range last = tail(t, v, now - c.window, now);
  const double last_mean = mean_of(last.v);
  const SlopeFit last_slope = fit_slope(last.t, last.v);
  out.slope = last_slope.slope;
  out.slope_se = last_slope.se;
  if (std::abs(last_mean) < c.stop_speed && now - t.front() >= c.window) {
    out.state = FlowState::stopping;
    out.mean = last_mean;
    why << "|mean v_x| = " << std::abs(last_mean) << " < stop_speed " << c.stop_speed << " over the last "
        << c.window << " time units";
    out.reason = why.str();
    return out;
  }

  // Accelerating: three windows of sustained, non-decaying growth.
  if (now - std::max(t.front(), c.start_time) >= 3 * c.window - 1e-9) {
    bool rising = true;
    double first_slope = 0;
    for (int w = 3; w >= 1; --w) {
      const Range r = tail(t, v, now - w * c.window, now - (w - 1) * c.window);
      const SlopeFit s = fit_slope(r.t, r.v);
      if (w == 3) first_slope = s.slope;
      if (!(s.slope > c.accel_threshold + 3 * s.se)) rising = false;
    }
    if (rising && last_slope.slope >= c.accel_persistence * first_slope) {
      out.state = FlowState::accelerating;
      out.mean = last_mean;
      why << "dv_x/dt = " << last_slope.slope << " +- " << last_slope.se << " g on the last window (first of three: "
          << first_slope << "), above accel_threshold " << c.accel_threshold << " on each";
      out.reason = why.str();
      return out;
    }
  }

  // Steady: MSER-5 truncation in the first half, and no drift after it.
  const auto tail_batches =
      static_cast<std::size_t>(std::ceil(c.window / (dt * static_cast<double>(std::max<std::size_t>(1, c.mser_batch)))));
  const MserResult m = mser(v, c.mser_batch, tail_batches);
  if (!m.accepted) {
    why << "MSER truncation beyond half the record (k = " << m.batches << ")";
    out.reason = why.str();
    return out;
  }
  out.truncation_time = t[m.truncation];
  if (now - out.truncation_time < 2 * c.window - 1e-9) {
    why << "record after the MSER truncation at t = " << out.truncation_time << " shorter than two windows";
    out.reason = why.str();
    return out;
  }
  const std::vector<double> kept(v.begin() + static_cast<std::ptrdiff_t>(m.truncation), v.end());
  // Work on the MSER batch means: fewer values, the same information for a mean.
  const std::size_t mb = std::max<std::size_t>(1, c.mser_batch);
  std::vector<double> y;
  for (std::size_t i = 0; i + mb <= kept.size(); i += mb) {
    double s = 0;
    for (std::size_t j = 0; j < mb; ++j) s += kept[i + j];
    y.push_back(s / static_cast<double>(mb));
  }
  if (y.size() < 20) {
    out.reason = "record after truncation too short";
    return out;
  }
  const double tau_y = integrated_autocorrelation_time(y).tau;
  out.tau = tau_y * dt * static_cast<double>(mb);
  const std::size_t half = y.size() / 2;
  const std::vector<double> y1(y.begin(), y.begin() + static_cast<std::ptrdiff_t>(half));
  const std::vector<double> y2(y.begin() + static_cast<std::ptrdiff_t>(half), y.end());
  const std::size_t b = choose_batch_size(half, tau_y, 5, 50);
  const BatchMeans b1 = batch_means(y1, b), b2 = batch_means(y2, b), ball = batch_means(y, choose_batch_size(y.size(), tau_y));
  out.mean = ball.mean;
  out.se = ball.se;
  out.drift = b2.mean - b1.mean;
  out.drift_se = std::sqrt(b1.se * b1.se + b2.se * b2.se);
  const bool insignificant = std::abs(out.drift) <= 3 * out.drift_se;
  const bool negligible = std::abs(out.drift) <= c.drift_tolerance * std::abs(out.mean);
  if (!(insignificant || negligible)) {
    why << "drift between halves " << out.drift << " +- " << out.drift_se << " after MSER truncation at t = "
        << out.truncation_time;
    out.reason = why.str();
    return out;
  }
  // A trend across the kept record, as a change over its length, under the same two tests.
  std::vector<double> ty(y.size());
  for (std::size_t i = 0; i < y.size(); ++i) ty[i] = static_cast<double>(i);
  const SlopeFit trend = fit_slope(ty, y);
  const double change = trend.slope * static_cast<double>(y.size()), change_se = trend.se * static_cast<double>(y.size());
  if (!(std::abs(change) <= 3 * change_se || std::abs(change) <= c.drift_tolerance * std::abs(out.mean))) {
    why << "trend after MSER truncation at t = " << out.truncation_time << ": change " << change << " +- " << change_se
        << " over the kept record";
    out.reason = why.str();
    return out;
  }
  out.state = FlowState::steady;
  why << "MSER-" << mb << " truncation at t = " << out.truncation_time << " (first half of the record), drift "
      << out.drift << " +- " << out.drift_se << (insignificant ? " within 3 se" : " within drift_tolerance");
  out.reason = why.str();
  return out;
}

}  // namespace vibrochute
