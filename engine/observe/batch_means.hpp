#pragma once
// Error bars for the mean of a correlated series (the snapshots of a steady flow): the integrated
// autocorrelation time and the standard error from non-overlapping batch means.
//
// Conventions (Sokal, "Monte Carlo methods in statistical mechanics", 1997, sec. 3):
//   tau_int = 1 + 2 sum_{t>=1} rho(t), so that var(mean) ~= var(x) tau_int / n;
//   the sum is cut at the smallest window W with W >= c tau_int(W), c = 5 (automatic windowing).
// For an AR(1) series x_t = a x_{t-1} + noise, rho(t) = a^t and tau_int = (1 + a) / (1 - a).
#include <cstddef>
#include <vector>

namespace vibrochute {

struct AutocorrelationTime {
  double tau = 1;          // tau_int in units of the series' spacing
  std::size_t window = 0;  // W at which the sum was cut
  bool reliable = true;    // false when the window reached n / 4 before the criterion held
};

// Sokal's automatic windowing; c is the window factor (5 is his recommendation).
AutocorrelationTime integrated_autocorrelation_time(const std::vector<double>& x, double c = 5.0);

struct BatchMeans {
  double mean = 0;             // mean of the whole series
  double se = 0;               // standard error from the batch means (NaN with < 2 batches)
  std::size_t batch_size = 0;  // snapshots per batch
  std::size_t batches = 0;     // number of full batches used for se
};

// Standard error of the mean from non-overlapping batches of batch_size consecutive values. The
// mean uses every value; se uses the first batches * batch_size (a trailing partial batch is left
// out of se only).
BatchMeans batch_means(const std::vector<double>& x, std::size_t batch_size);

// Whether a record drifted while it was sampled: the second half's mean minus the first half's, each
// with its batch-means error (batches of batch_size, at most half / 2). Zero with fewer than 4 values.
struct HalvesDrift {
  double value = 0, se = 0;
};
HalvesDrift drift_between_halves(const std::vector<double>& x, std::size_t batch_size);

// The batch size used throughout: at least 10 tau_int (so batch means are nearly independent),
// at least n / max_batches, and at most n / min_batches (so se has enough batches to be estimated).
std::size_t choose_batch_size(std::size_t n, double tau_int, std::size_t min_batches = 10,
                              std::size_t max_batches = 50);

// Standard error of an estimate from its values on independent batches: sd / sqrt(B).
// Non-finite batch values make the result NaN (the estimate is undefined on some batch).
double batch_standard_error(const std::vector<double>& batch_values);

}  // namespace vibrochute
