#pragma once
// The flow rate, the flowing-layer thickness and the slip velocity of a steady flow (paper Sec. II
// and III), from the per-snapshot bin sums.
//
// Units and convention. The paper scales Q by rho d^3 sqrt(g/d) with rho the grains' material
// density, so its Q_x(z) = phi(z) v_x(z) A_b (A_b = L W) has rho = 1 in its own units. Here:
//   Q_x(z) = A_b phi(z) v_x(z) = (1 / dz) sum_{i in bin} V_i c_xi      [rho d^3 sqrt(g/d)]
//   Q      = sum_bins Q_x dz  = sum_i V_i c_xi = sum_i m_i c_xi / rho  [rho d^3 sqrt(g/d)]
// with V_i = pi d_i^3 / 6 in d^3 and v_x the volume-weighted (= mass-weighted) bin mean, so Q is
// exactly the x-momentum of the flowing grains over rho: the mass flow rate through a cross-section
// of the width W, times L (since L = W = 10 d, Q = 100 x the flux per unit width, in the paper's
// numbers). With the engine's mass unit m_d (rho = 6/pi m_d / d^3), Q in m_d sqrt(g/d) d is
// (6/pi) Q. Q sums every flowing grain (ProfileSamples::flux), not the bins: a strongly vibrated
// layer can rise above the highest bin (29 deg, A = 0.5 d, f = 5 f_g: 12 % of the grains above
// z = 40 d, a third of the momentum), where the bins' sum would miss it. The profiles, H and Q_paper
// come from the bins; above_top says how much of the layer they miss. The paper's literal product with the number-mean
// v_x (its Eq. 1) is also given, as Q_paper; for the +-10 % polydisperse grains the two agree to a fraction of a per
// cent.
//
// H: the free surface height above z = 0 (the bottom of the resting base), where the split-volume
// phi(z) (smooth) first falls below half of its maximum going up from the maximum, interpolated
// linearly between bin centres. H - z_slip is the thickness of the flowing layer above the lowest
// flowing bin; the Bagnold fits use that.
//
// Slip velocity: v_s = v_x in the bin centred at z_slip = 1.75 d (paper Figs. 4b, 5b).
#include <cstddef>
#include <vector>

#include "observe/depth_profile.hpp"

namespace vibrochute {

// sum over the bins of sum V_i c_xi, per snapshot of the subset (equals ProfileSamples::flux when no
// grain lies outside the bins).
std::vector<double> binned_flux(const ProfileSamples& s, const std::vector<std::size_t>& subset);

// Half-maximum crossing of phi above z_from; NaN if phi has no maximum above z_from.
double free_surface_height(const std::vector<double>& z, const std::vector<double>& phi, double z_from);

struct FlowSummary {
  std::size_t snapshots = 0, batch_size = 0, batches = 0;
  double tau_Q = 1, tau_mean_vx = 1;  // tau_int of the per-snapshot Q and v̄_x series (snapshots)
  bool tau_reliable = true;
  bool batches_long_enough = true;     // batch_size >= 10 tau_int; otherwise se may be underestimated
  double Q = 0, Q_se = 0;              // mass flow rate, rho d^3 sqrt(g/d)
  double Q_paper = 0, Q_paper_se = 0;  // the paper's product A_b phi <c_x> summed over bins
  double mean_vx = 0, mean_vx_se = 0;  // v̄_x over all flowing grains, sqrt(g d)
  double H = 0, H_se = 0;              // free surface height above z = 0, d
  double slip = 0, slip_se = 0;        // v_x at z_slip, sqrt(g d)
  double z_slip = 1.75;
  double phi_bulk = 0;  // maximum of phi_split above z_slip
  // Mean fraction of the flowing grains above the highest bin (sampling.z_top) over the snapshots:
  // the profiles, H and Q_paper miss them (Q does not); more than 1e-3 is reported by reduce.
  double above_top = 0;
};

// Summarises the snapshots `subset` of s. batch_size 0: chosen from tau_int (choose_batch_size).
FlowSummary summarise_flow(const ProfileSamples& s, const std::vector<std::size_t>& subset, std::size_t batch_size,
                           double z_slip = 1.75);

}  // namespace vibrochute
