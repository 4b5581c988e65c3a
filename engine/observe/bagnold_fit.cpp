#include "observe/bagnold_fit.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

namespace vibrochute {
namespace {

double shape(double z, double H) {  // H^{3/2} [1 - ((H - z)/H)^{3/2}]
  const double u = std::max(0.0, (H - z) / H);
  return std::pow(H, 1.5) * (1.0 - u * std::sqrt(u));
}

struct Linear {
  double v0 = 0, Ab = 0, rss = 0;
};

Linear solve_linear(const std::vector<double>& z, const std::vector<double>& v, double H, bool slip) {
  const auto n = static_cast<Eigen::Index>(z.size());
  Eigen::MatrixXd A(n, slip ? 2 : 1);
  Eigen::VectorXd b(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    const auto k = static_cast<std::size_t>(i);
    if (slip) A(i, 0) = 1.0;
    A(i, slip ? 1 : 0) = shape(z[k], H);
    b(i) = v[k];
  }
  const Eigen::VectorXd x = A.colPivHouseholderQr().solve(b);
  Linear out;
  out.v0 = slip ? x(0) : 0.0;
  out.Ab = x(slip ? 1 : 0);
  out.rss = (A * x - b).squaredNorm();
  return out;
}

}  // namespace

double bagnold_velocity(double z, double v0, double Ab, double H) { return v0 + Ab * shape(z, H); }

BagnoldFit fit_bagnold(const std::vector<double>& z, const std::vector<double>& v, const BagnoldOptions& o) {
  BagnoldFit fit;
  fit.points = z.size();
  fit.parameters = (o.slip ? 2 : 1) + (o.fit_height ? 1 : 0);
  if (z.size() != v.size() || z.size() <= fit.parameters) return fit;
  const double zmax = *std::max_element(z.begin(), z.end());
  double H = o.height;
  if (o.fit_height) {
    const double lo = o.height_min > 0 ? o.height_min : zmax;
    const double hi = o.height_max > lo ? o.height_max : 4.0 * std::max(zmax, lo);
    // Scan, then golden-section refinement around the best scan point.
    const int scan = 200;
    double best_h = lo, best = solve_linear(z, v, lo, o.slip).rss;
    for (int k = 1; k <= scan; ++k) {
      const double h = lo * std::pow(hi / lo, static_cast<double>(k) / scan);
      const double r = solve_linear(z, v, h, o.slip).rss;
      if (r < best) best = r, best_h = h;
    }
    const double step = std::pow(hi / lo, 1.0 / scan);
    double a = std::max(lo, best_h / step), b = std::min(hi, best_h * step);
    const double g = 0.5 * (std::sqrt(5.0) - 1.0);
    double c = b - g * (b - a), d = a + g * (b - a);
    double fc = solve_linear(z, v, c, o.slip).rss, fd = solve_linear(z, v, d, o.slip).rss;
    for (int it = 0; it < 100 && (b - a) > 1e-12 * b; ++it) {
      if (fc < fd) {
        b = d, d = c, fd = fc;
        c = b - g * (b - a);
        fc = solve_linear(z, v, c, o.slip).rss;
      } else {
        a = c, c = d, fc = fd;
        d = a + g * (b - a);
        fd = solve_linear(z, v, d, o.slip).rss;
      }
    }
    H = 0.5 * (a + b);
    if (solve_linear(z, v, H, o.slip).rss > best) H = best_h;
    fit.height_at_bound = H <= lo * (1 + 1e-6) || H >= hi * (1 - 1e-6);
  }
  if (!(H > 0)) return fit;
  const Linear lin = solve_linear(z, v, H, o.slip);
  fit.v0 = lin.v0;
  fit.Ab = lin.Ab;
  fit.H = H;
  fit.rss = lin.rss;
  fit.rms = std::sqrt(lin.rss / static_cast<double>(z.size()));
  for (std::size_t k = 0; k < z.size(); ++k) fit.residual.push_back(v[k] - bagnold_velocity(z[k], fit.v0, fit.Ab, H));
  // Jacobian of the model in (v0, Ab, H) at the optimum; dH by central differences.
  const auto n = static_cast<Eigen::Index>(z.size());
  const auto p = static_cast<Eigen::Index>(fit.parameters);
  Eigen::MatrixXd J(n, p);
  const double h = 1e-6 * H;
  for (Eigen::Index i = 0; i < n; ++i) {
    const auto k = static_cast<std::size_t>(i);
    Eigen::Index c = 0;
    if (o.slip) J(i, c++) = 1.0;
    J(i, c++) = shape(z[k], H);
    if (o.fit_height) J(i, c++) = fit.Ab * (shape(z[k], H + h) - shape(z[k], H - h)) / (2 * h);
  }
  const double s2 = lin.rss / static_cast<double>(z.size() - fit.parameters);
  const Eigen::MatrixXd cov = s2 * (J.transpose() * J).completeOrthogonalDecomposition().pseudoInverse();
  Eigen::Index c = 0;
  if (o.slip) fit.v0_se = std::sqrt(std::max(0.0, cov(c, c))), ++c;
  fit.Ab_se = std::sqrt(std::max(0.0, cov(c, c)));
  ++c;
  if (o.fit_height) fit.H_se = std::sqrt(std::max(0.0, cov(c, c)));
  fit.ok = std::isfinite(fit.Ab);
  return fit;
}

bool shown(double value, double se, double rule) {
  return std::isfinite(value) && std::isfinite(se) && se <= rule * std::abs(value);
}

BagnoldFits fit_bagnold_profile(const std::vector<double>& z, const std::vector<double>& v,
                                const std::vector<double>& se, double z_min, double surface, double se_rule) {
  BagnoldFits fits;
  std::vector<double> zr, vr;
  const double height = surface - z_min;
  for (std::size_t b = 0; b < z.size(); ++b) {
    if (z[b] < z_min - 1e-9 || z[b] > surface) continue;
    if (!shown(v[b], se[b], se_rule)) continue;
    fits.z.push_back(z[b]);
    zr.push_back(z[b] - z_min);
    vr.push_back(v[b]);
  }
  if (zr.size() < 3 || !(height > 0)) return fits;
  BagnoldOptions fixed;
  fixed.fit_height = false;
  fixed.height = height;
  fits.plain = fit_bagnold(zr, vr, fixed);
  fixed.slip = true;
  fits.general = fit_bagnold(zr, vr, fixed);
  BagnoldOptions free;
  free.fit_height = true;
  free.height_min = std::max(*std::max_element(zr.begin(), zr.end()), 0.5);
  free.height_max = 4 * std::max(height, free.height_min);
  fits.plain_free = fit_bagnold(zr, vr, free);
  free.slip = true;
  fits.general_free = fit_bagnold(zr, vr, free);
  return fits;
}

}  // namespace vibrochute
