#pragma once
// Least-squares fits of the Bagnold velocity profile (paper appendix B, after Silbert et al. 2001):
//   plain (Eq. B1):        v_x(z) = A_b H^{3/2} [1 - ((H - z)/H)^{3/2}]
//   generalised (Eq. B2):  v_x(z) = v_x0 + A_b H^{3/2} [1 - ((H - z)/H)^{3/2}]   (slip, Hill & Tan)
// Here z is the height above the plane where the plain profile has no slip: the paper puts it at
// the lowest flowing bin, z = 1.75 d, so callers pass z - 1.75 d. A_b and v_x0 enter linearly and
// are solved by Eigen's column-pivoting QR for each H; H is either given (the measured layer
// thickness) or fitted too, by a scan then a golden-section search over [height_min, height_max]
// (variable projection). Standard errors come from the Jacobian at the optimum,
// cov = s^2 (J^T J)^{-1}, s^2 = RSS / (n - p), and are unweighted like the fit.
#include <cstddef>
#include <vector>

namespace vibrochute {

struct BagnoldOptions {
  bool slip = false;       // generalised profile: fit v_x0 too
  bool fit_height = true;  // fit H; otherwise H = height
  double height = 0;       // H when not fitted (d)
  double height_min = 0;   // search range for H (d); 0: the largest z of the data
  double height_max = 0;   // 0: 4 x the largest z
};

struct BagnoldFit {
  bool ok = false;
  double v0 = 0, v0_se = 0;  // sqrt(g d)
  double Ab = 0, Ab_se = 0;  // sqrt(g d) / d^{3/2}
  double H = 0, H_se = 0;    // d (H_se = 0 when H was given)
  bool height_at_bound = false;
  std::size_t points = 0, parameters = 0;
  double rss = 0, rms = 0;       // residual sum of squares, sqrt(RSS / n)
  std::vector<double> residual;  // v_data - v_fit at each point
};

// The profile itself; for z > H the bracket is taken as 1 (the flat top of the curve).
double bagnold_velocity(double z, double v0, double Ab, double H);

BagnoldFit fit_bagnold(const std::vector<double>& z, const std::vector<double>& v, const BagnoldOptions& options);

// The paper's display rule (Sec. II): a profile point is shown when se <= rule |value|.
bool shown(double value, double se, double rule);

// The four fits of one steady profile v(z) +- se (appendix B): plain and generalised, each with H the
// measured thickness (surface - z_min) and with H fitted, on the points between z_min and the free
// surface that pass the display rule; z of the fits is height above z_min. None (ok = false) with fewer
// than 3 such points.
struct BagnoldFits {
  BagnoldFit plain, general, plain_free, general_free;
  std::vector<double> z;  // heights of the points used (lab frame)
};
BagnoldFits fit_bagnold_profile(const std::vector<double>& z, const std::vector<double>& v,
                                const std::vector<double>& se, double z_min, double surface, double se_rule);

}  // namespace vibrochute
