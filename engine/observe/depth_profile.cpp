#include "observe/depth_profile.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>

#include "observe/batch_means.hpp"
#include "observe/granular_temperature.hpp"

namespace vibrochute {

DepthBins::DepthBins(double lo, double dz, double z_top) : z_lo(lo), width(dz) {
  if (!(dz > 0) || !(z_top > lo)) throw std::invalid_argument("depth bins need dz > 0 and z_top > z_lo");
  count = static_cast<std::size_t>(std::ceil((z_top - lo) / dz - 1e-9));
}

std::ptrdiff_t DepthBins::index(double z) const {
  if (z < z_lo) return -1;
  const double u = (z - z_lo) / width;
  if (u >= static_cast<double>(count)) return static_cast<std::ptrdiff_t>(count);
  return static_cast<std::ptrdiff_t>(u);
}

const std::array<BinFieldInfo, kBinFields>& bin_field_info() {
  static const std::array<BinFieldInfo, kBinFields> info{{
      {"count", "1", "grains whose centre lies in the bin"},
      {"volume", "d^3", "sum of V_i over those grains (centre counting)"},
      {"volume_split", "d^3", "sum of the grain volume lying inside the bin (split counting)"},
      {"sum_vx", "sqrt(g d)", "sum of c_x over centre-counted grains"},
      {"sum_vy", "sqrt(g d)", "sum of c_y over centre-counted grains"},
      {"sum_vz", "sqrt(g d)", "sum of c_z over centre-counted grains"},
      {"sum_vx2", "g d", "sum of c_x^2 over centre-counted grains"},
      {"sum_vy2", "g d", "sum of c_y^2 over centre-counted grains"},
      {"sum_vz2", "g d", "sum of c_z^2 over centre-counted grains"},
      {"sum_volume_vx", "d^3 sqrt(g d)", "sum of V_i c_x over centre-counted grains"},
      {"sum_volume_split_vx", "d^3 sqrt(g d)", "sum of (grain volume inside the bin) c_x"},
  }};
  return info;
}

double sphere_slab_volume(double zc, double r, double lo, double hi) {
  const double a = std::max(lo, zc - r), b = std::min(hi, zc + r);
  if (!(b > a)) return 0.0;
  // pi * integral_a^b (r^2 - (z - zc)^2) dz
  const double ua = a - zc, ub = b - zc;
  return std::numbers::pi * (r * r * (ub - ua) - (ub * ub * ub - ua * ua * ua) / 3.0);
}

void ProfileSamples::reserve(std::size_t n) {
  for (auto* v : {&t, &phase, &base_offset, &mean_vx, &flux}) v->reserve(n);
  for (auto* v : {&step, &phase_index, &below, &above}) v->reserve(n);
  for (auto& f : fields) f.reserve(n * bins.count);
}

void ProfileSamples::record(const Grains& g, double time, std::int64_t step_index, std::int64_t phase_idx,
                            double phase_frac, double base_z) {
  const std::size_t nb = bins.count;
  const std::size_t offset = size() * nb;
  for (auto& f : fields) f.resize(offset + nb, 0.0);
  auto at = [&](BinField f) { return fields[static_cast<std::size_t>(f)].data() + offset; };
  double* count = at(BinField::count);
  double* vol = at(BinField::volume);
  double* split = at(BinField::volume_split);
  double *sx = at(BinField::vx), *sy = at(BinField::vy), *sz = at(BinField::vz);
  double *sx2 = at(BinField::vx2), *sy2 = at(BinField::vy2), *sz2 = at(BinField::vz2);
  double* vvx = at(BinField::volume_vx);
  double* svx = at(BinField::volume_split_vx);
  double sum_vx = 0, total_flux = 0;
  std::int64_t n_below = 0, n_above = 0;
  const auto nbi = static_cast<std::ptrdiff_t>(nb);
  for (std::size_t i = 0; i < g.n_flowing; ++i) {
    const double r = g.radius[i], zc = g.z[i], cx = g.vx[i];
    const double v = 4.0 / 3.0 * std::numbers::pi * r * r * r;
    sum_vx += cx;
    total_flux += v * cx;
    const std::ptrdiff_t b = bins.index(zc);
    if (b < 0) {
      ++n_below;
    } else if (b >= nbi) {
      ++n_above;
    } else {
      const auto k = static_cast<std::size_t>(b);
      count[k] += 1;
      vol[k] += v;
      sx[k] += cx;
      sy[k] += g.vy[i];
      sz[k] += g.vz[i];
      sx2[k] += cx * cx;
      sy2[k] += g.vy[i] * g.vy[i];
      sz2[k] += g.vz[i] * g.vz[i];
      vvx[k] += v * cx;
    }
    // Split counting: every bin the sphere reaches gets the slab of it inside the bin.
    const std::ptrdiff_t b0 = std::max<std::ptrdiff_t>(0, bins.index(zc - r));
    const std::ptrdiff_t b1 = std::min<std::ptrdiff_t>(nbi - 1, bins.index(zc + r));
    for (std::ptrdiff_t k = b0; k <= b1; ++k) {
      const auto u = static_cast<std::size_t>(k);
      const double part = sphere_slab_volume(zc, r, bins.lower(u), bins.lower(u) + bins.width);
      split[u] += part;
      svx[u] += part * cx;
    }
  }
  t.push_back(time);
  step.push_back(step_index);
  phase_index.push_back(phase_idx);
  phase.push_back(phase_frac);
  base_offset.push_back(base_z);
  mean_vx.push_back(g.n_flowing ? sum_vx / static_cast<double>(g.n_flowing) : 0.0);
  flux.push_back(total_flux);
  below.push_back(n_below);
  above.push_back(n_above);
}

std::vector<std::size_t> all_snapshots(const ProfileSamples& s) {
  std::vector<std::size_t> out(s.size());
  for (std::size_t k = 0; k < out.size(); ++k) out[k] = k;
  return out;
}

std::vector<DepthProfile::Column> DepthProfile::columns() const {
  return {
      {"n", "1", "mean number of grain centres in the bin per snapshot", &n},
      {"phi", "1", "volume fraction, grain counted whole in its centre's bin (paper Eq. 2)", &phi},
      {"phi_split", "1", "volume fraction, grain volume split between the bins it spans", &phi_split},
      {"vx", "sqrt(g d)", "mean c_x of the grains in the bin (paper Eq. 1)", &vx},
      {"vy", "sqrt(g d)", "mean c_y", &vy},
      {"vz", "sqrt(g d)", "mean c_z", &vz},
      {"vx_volume", "sqrt(g d)", "volume (= mass) weighted mean c_x", &vx_volume},
      {"Tx", "g d", "granular temperature <(c_x - <c_x>)^2>", &Tx},
      {"Ty", "g d", "granular temperature <(c_y - <c_y>)^2>", &Ty},
      {"Tz", "g d", "granular temperature <(c_z - <c_z>)^2>", &Tz},
      {"T", "g d", "(Tx + Ty + Tz) / 3", &T},
      {"Qx", "rho d^3 sqrt(g/d)", "A_b phi vx_volume = sum V_i c_xi / dz: mass flux profile", &Qx},
      {"Qx_split", "rho d^3 sqrt(g/d)", "A_b phi_split x split-weighted c_x", &Qx_split},
      {"Qx_paper", "rho d^3 sqrt(g/d)", "A_b phi vx (paper Eq. 3, number-mean vx)", &Qx_paper},
  };
}

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// The per-bin quantities of pooled sums over m snapshots.
struct BinValues {
  double n, phi, phi_split, vx, vy, vz, vx_volume, Tx, Ty, Tz, T, Qx, Qx_split, Qx_paper;
};

BinValues evaluate(const std::array<double, kBinFields>& p, double m, double area, double dz) {
  auto F = [&](BinField f) { return p[static_cast<std::size_t>(f)]; };
  BinValues v{};
  const double cnt = F(BinField::count), vb = area * dz;
  v.n = F(BinField::count) / m;
  v.phi = F(BinField::volume) / (m * vb);
  v.phi_split = F(BinField::volume_split) / (m * vb);
  v.vx = cnt > 0 ? F(BinField::vx) / cnt : kNaN;
  v.vy = cnt > 0 ? F(BinField::vy) / cnt : kNaN;
  v.vz = cnt > 0 ? F(BinField::vz) / cnt : kNaN;
  v.vx_volume = F(BinField::volume) > 0 ? F(BinField::volume_vx) / F(BinField::volume) : kNaN;
  v.Tx = granular_temperature(cnt, F(BinField::vx), F(BinField::vx2));
  v.Ty = granular_temperature(cnt, F(BinField::vy), F(BinField::vy2));
  v.Tz = granular_temperature(cnt, F(BinField::vz), F(BinField::vz2));
  v.T = (v.Tx + v.Ty + v.Tz) / 3.0;
  // Q_x(z) = A_b phi(z) v_x(z): with the volume-weighted v_x this is sum V_i c_xi / (m dz).
  v.Qx = F(BinField::volume_vx) / (m * dz);
  v.Qx_split = F(BinField::volume_split_vx) / (m * dz);
  v.Qx_paper = cnt > 0 ? area * v.phi * v.vx : 0.0;
  return v;
}

constexpr std::size_t kQuantities = 14;
double& member(BinValues& v, std::size_t q) {
  double* all[kQuantities] = {&v.n,  &v.phi, &v.phi_split, &v.vx, &v.vy, &v.vz,       &v.vx_volume,
                              &v.Tx, &v.Ty,  &v.Tz,        &v.T,  &v.Qx, &v.Qx_split, &v.Qx_paper};
  return *all[q];
}
Estimate& member(DepthProfile& p, std::size_t q) {
  Estimate* all[kQuantities] = {&p.n,  &p.phi, &p.phi_split, &p.vx, &p.vy, &p.vz,       &p.vx_volume,
                                &p.Tx, &p.Ty,  &p.Tz,        &p.T,  &p.Qx, &p.Qx_split, &p.Qx_paper};
  return *all[q];
}

}  // namespace

DepthProfile average_depth_profile(const ProfileSamples& s, const std::vector<std::size_t>& subset,
                                   std::size_t batch_size, bool with_tau) {
  DepthProfile out;
  const std::size_t nb = s.bins.count, m = subset.size();
  out.z.resize(nb);
  for (std::size_t b = 0; b < nb; ++b) out.z[b] = s.bins.centre(b);
  out.snapshots = m;
  out.batch_size = std::max<std::size_t>(1, batch_size);
  out.batches = m / out.batch_size;
  for (std::size_t q = 0; q < kQuantities; ++q) {
    member(out, q).value.assign(nb, kNaN);
    member(out, q).se.assign(nb, kNaN);
  }
  if (m == 0) return out;
  const double dz = s.bins.width;
  std::vector<std::array<double, kBinFields>> batch_sums(out.batches * nb);
  std::vector<std::array<double, kBinFields>> total(nb);
  for (auto& a : total) a.fill(0.0);
  for (auto& a : batch_sums) a.fill(0.0);
  for (std::size_t k = 0; k < m; ++k) {
    const std::size_t snap = subset[k];
    const std::size_t batch = k / out.batch_size;
    for (std::size_t f = 0; f < kBinFields; ++f) {
      const double* row = s.fields[f].data() + snap * nb;
      for (std::size_t b = 0; b < nb; ++b) {
        total[b][f] += row[b];
        if (batch < out.batches) batch_sums[batch * nb + b][f] += row[b];
      }
    }
  }
  std::vector<double> per_batch(out.batches);
  for (std::size_t b = 0; b < nb; ++b) {
    BinValues v = evaluate(total[b], static_cast<double>(m), s.area, dz);
    std::vector<BinValues> bv(out.batches);
    for (std::size_t j = 0; j < out.batches; ++j)
      bv[j] = evaluate(batch_sums[j * nb + b], static_cast<double>(out.batch_size), s.area, dz);
    for (std::size_t q = 0; q < kQuantities; ++q) {
      member(out, q).value[b] = member(v, q);
      for (std::size_t j = 0; j < out.batches; ++j) per_batch[j] = member(bv[j], q);
      member(out, q).se[b] = batch_standard_error(per_batch);
    }
  }
  if (with_tau) {
    out.tau_phi.assign(nb, kNaN);
    out.tau_vx.assign(nb, kNaN);
    std::vector<double> series(m);
    for (std::size_t b = 0; b < nb; ++b) {
      if (!(total[b][static_cast<std::size_t>(BinField::count)] > 0)) continue;
      for (std::size_t k = 0; k < m; ++k) series[k] = s.row(BinField::volume, subset[k])[b];
      out.tau_phi[b] = integrated_autocorrelation_time(series).tau;
      // v_x is a ratio of sums; its fluctuation to first order is that of sum c_x - v_x N_b (delta method).
      const double r = out.vx.value[b];
      for (std::size_t k = 0; k < m; ++k)
        series[k] = s.row(BinField::vx, subset[k])[b] - r * s.row(BinField::count, subset[k])[b];
      out.tau_vx[b] = integrated_autocorrelation_time(series).tau;
    }
  }
  return out;
}

}  // namespace vibrochute
