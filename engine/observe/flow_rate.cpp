#include "observe/flow_rate.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "observe/batch_means.hpp"

namespace vibrochute {
namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

double sum_bins(const std::vector<double>& q, double dz) {
  double s = 0;
  for (double v : q)
    if (std::isfinite(v)) s += v * dz;
  return s;
}

// The value in the bin whose centre is z (NaN when no bin is centred there).
double value_at(const std::vector<double>& zc, const std::vector<double>& values, double z) {
  for (std::size_t b = 0; b < zc.size(); ++b)
    if (std::abs(zc[b] - z) < 1e-9) return values[b];
  return kNaN;
}
}  // namespace

std::vector<double> binned_flux(const ProfileSamples& s, const std::vector<std::size_t>& subset) {
  std::vector<double> out(subset.size(), 0.0);
  for (std::size_t k = 0; k < subset.size(); ++k) {
    const double* row = s.row(BinField::volume_vx, subset[k]);
    double sum = 0;
    for (std::size_t b = 0; b < s.bins.count; ++b) sum += row[b];
    out[k] = sum;
  }
  return out;
}

double free_surface_height(const std::vector<double>& z, const std::vector<double>& phi, double z_from) {
  std::size_t best = z.size();
  for (std::size_t b = 0; b < z.size(); ++b) {
    if (z[b] < z_from - 1e-9 || !std::isfinite(phi[b])) continue;
    if (best == z.size() || phi[b] > phi[best]) best = b;
  }
  if (best == z.size() || !(phi[best] > 0)) return kNaN;
  const double half = 0.5 * phi[best];
  for (std::size_t b = best + 1; b < z.size(); ++b) {
    if (phi[b] < half) {
      const double f = (phi[b - 1] - half) / (phi[b - 1] - phi[b]);
      return z[b - 1] + f * (z[b] - z[b - 1]);
    }
  }
  return z.back();
}

FlowSummary summarise_flow(const ProfileSamples& s, const std::vector<std::size_t>& subset, std::size_t batch_size,
                           double z_slip) {
  FlowSummary out;
  out.z_slip = z_slip;
  out.snapshots = subset.size();
  if (subset.empty()) {
    out.Q = out.Q_se = out.Q_paper = out.Q_paper_se = out.mean_vx = out.mean_vx_se = kNaN;
    out.H = out.H_se = out.slip = out.slip_se = out.phi_bulk = kNaN;
    return out;
  }
  std::vector<double> q(subset.size()), v(subset.size());
  for (std::size_t k = 0; k < subset.size(); ++k) {
    const std::size_t j = subset[k];
    q[k] = s.flux[j];
    v[k] = s.mean_vx[j];
    double in_bins = 0;
    const double* count = s.row(BinField::count, j);
    for (std::size_t b = 0; b < s.bins.count; ++b) in_bins += count[b];
    const double n = in_bins + static_cast<double>(s.above[j] + s.below[j]);
    out.above_top += n > 0 ? static_cast<double>(s.above[j]) / n / static_cast<double>(subset.size()) : 0.0;
  }
  const auto tq = integrated_autocorrelation_time(q), tv = integrated_autocorrelation_time(v);
  out.tau_Q = tq.tau;
  out.tau_mean_vx = tv.tau;
  out.tau_reliable = tq.reliable && tv.reliable;
  out.batch_size = batch_size ? batch_size : choose_batch_size(subset.size(), std::max(tq.tau, tv.tau));
  out.batches_long_enough = static_cast<double>(out.batch_size) >= 10.0 * std::max(tq.tau, tv.tau);
  const auto bq = batch_means(q, out.batch_size), bv = batch_means(v, out.batch_size);
  out.batches = bq.batches;
  out.Q = bq.mean;
  out.Q_se = bq.se;
  out.mean_vx = bv.mean;
  out.mean_vx_se = bv.se;

  const double dz = s.bins.width;
  const DepthProfile all = average_depth_profile(s, subset, out.batch_size, false);
  out.Q_paper = sum_bins(all.Qx_paper.value, dz);
  out.H = free_surface_height(all.z, all.phi_split.value, z_slip);
  out.slip = value_at(all.z, all.vx.value, z_slip);
  out.slip_se = value_at(all.z, all.vx.se, z_slip);
  for (std::size_t b = 0; b < all.z.size(); ++b)
    if (all.z[b] >= z_slip - 1e-9 && std::isfinite(all.phi_split.value[b]))
      out.phi_bulk = std::max(out.phi_bulk, all.phi_split.value[b]);
  // Error bars of the derived numbers from their values on the same batches.
  std::vector<double> qp, h;
  for (std::size_t j = 0; j < out.batches; ++j) {
    std::vector<std::size_t> part(subset.begin() + static_cast<std::ptrdiff_t>(j * out.batch_size),
                                  subset.begin() + static_cast<std::ptrdiff_t>((j + 1) * out.batch_size));
    const DepthProfile p = average_depth_profile(s, part, part.size(), false);
    qp.push_back(sum_bins(p.Qx_paper.value, dz));
    h.push_back(free_surface_height(p.z, p.phi_split.value, z_slip));
  }
  out.Q_paper_se = batch_standard_error(qp);
  out.H_se = batch_standard_error(h);
  return out;
}

}  // namespace vibrochute
