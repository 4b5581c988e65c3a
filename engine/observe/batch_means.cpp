#include "observe/batch_means.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace vibrochute {

AutocorrelationTime integrated_autocorrelation_time(const std::vector<double>& x, double c) {
  AutocorrelationTime out;
  const std::size_t n = x.size();
  if (n < 4) {
    out.reliable = false;
    return out;
  }
  double mean = 0;
  for (double v : x) mean += v;
  mean /= static_cast<double>(n);
  std::vector<double> d(n);
  double c0 = 0;
  for (std::size_t k = 0; k < n; ++k) {
    d[k] = x[k] - mean;
    c0 += d[k] * d[k];
  }
  if (!(c0 > 0)) return out;  // a constant series: no fluctuation, tau = 1 by convention
  double tau = 1;
  const std::size_t limit = n / 4;
  for (std::size_t t = 1; t <= limit; ++t) {
    double ct = 0;
    for (std::size_t k = 0; k + t < n; ++k) ct += d[k] * d[k + t];
    tau += 2 * ct / c0;
    if (static_cast<double>(t) >= c * tau) {
      out.tau = std::max(tau, 1e-12);
      out.window = t;
      return out;
    }
  }
  out.tau = std::max(tau, 1e-12);
  out.window = limit;
  out.reliable = false;
  return out;
}

BatchMeans batch_means(const std::vector<double>& x, std::size_t batch_size) {
  BatchMeans out;
  const std::size_t n = x.size();
  if (n == 0) {
    out.mean = out.se = std::numeric_limits<double>::quiet_NaN();
    return out;
  }
  for (double v : x) out.mean += v;
  out.mean /= static_cast<double>(n);
  out.batch_size = std::max<std::size_t>(1, batch_size);
  out.batches = n / out.batch_size;
  std::vector<double> means(out.batches, 0.0);
  for (std::size_t b = 0; b < out.batches; ++b) {
    for (std::size_t k = 0; k < out.batch_size; ++k) means[b] += x[b * out.batch_size + k];
    means[b] /= static_cast<double>(out.batch_size);
  }
  out.se = batch_standard_error(means);
  return out;
}

std::size_t choose_batch_size(std::size_t n, double tau_int, std::size_t min_batches, std::size_t max_batches) {
  if (n == 0) return 1;
  const std::size_t lo = std::max<std::size_t>(1, n / std::max<std::size_t>(1, max_batches));
  const std::size_t hi = std::max<std::size_t>(1, n / std::max<std::size_t>(1, min_batches));
  const auto want = static_cast<std::size_t>(std::ceil(10.0 * std::max(1.0, tau_int)));
  return std::clamp(want, std::min(lo, hi), hi);
}

double batch_standard_error(const std::vector<double>& v) {
  const std::size_t b = v.size();
  if (b < 2) return std::numeric_limits<double>::quiet_NaN();
  double mean = 0;
  for (double x : v) {
    if (!std::isfinite(x)) return std::numeric_limits<double>::quiet_NaN();
    mean += x;
  }
  mean /= static_cast<double>(b);
  double ss = 0;
  for (double x : v) ss += (x - mean) * (x - mean);
  return std::sqrt(ss / (static_cast<double>(b) * static_cast<double>(b - 1)));
}

HalvesDrift drift_between_halves(const std::vector<double>& x, std::size_t batch_size) {
  if (x.size() < 4) return {};
  const std::size_t half = x.size() / 2;
  const std::vector<double> a(x.begin(), x.begin() + static_cast<std::ptrdiff_t>(half));
  const std::vector<double> b(x.begin() + static_cast<std::ptrdiff_t>(half), x.end());
  const std::size_t bs = std::max<std::size_t>(1, std::min(batch_size, half / 2));
  const auto ba = batch_means(a, bs), bb = batch_means(b, bs);
  return {bb.mean - ba.mean, std::sqrt(ba.se * ba.se + bb.se * bb.se)};
}

}  // namespace vibrochute
