#pragma once
// Depth profiles of the flowing grains in horizontal bins fixed in the lab frame (paper Sec. II):
// bins of width dz (0.5 d) from z = z_lo (0, the bottom of the resting base) up to z_top.
//
// Per snapshot the run stores, for every bin, the raw sums below (ProfileSamples), so that every
// profile, error bar and alternative convention is computed afterwards by `vibrochute reduce`
// without rerunning. Only flowing grains (slots [0, n_flowing)) are binned.
//
// Two ways of counting a grain's volume in phi (both stored):
//   centre: the whole grain volume V_i goes to the bin holding its centre (the paper's Eq. 2);
//   split:  the bin gets the part of the sphere lying between its two planes (spherical slabs),
//           which gives a smoother phi(z) that does not depend on where grain centres sit.
// Velocities in a bin are means over the grains whose centres lie in it (paper Eq. 1).
#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "core/grains.hpp"

namespace vibrochute {

struct DepthBins {
  double z_lo = 0.0;   // bottom of the lowest bin (d)
  double width = 0.0;  // dz (d): sampling.bin_width
  std::size_t count = 0;

  DepthBins() = default;
  DepthBins(double lo, double dz, double z_top);
  double centre(std::size_t b) const { return z_lo + (static_cast<double>(b) + 0.5) * width; }
  double lower(std::size_t b) const { return z_lo + static_cast<double>(b) * width; }
  double top() const { return z_lo + static_cast<double>(count) * width; }
  // Bin of height z, or -1 below z_lo, or count at / above the top.
  std::ptrdiff_t index(double z) const;
};

// The per-bin sums of one snapshot, one array of `count` values per field.
enum class BinField : std::size_t {
  count = 0,     // N_b: grains whose centre lies in the bin
  volume,        // sum V_i, centre counting (d^3)
  volume_split,  // sum of the sphere parts inside the bin (d^3)
  vx,
  vy,
  vz,  // sum c_i over centre-counted grains (sqrt(g d))
  vx2,
  vy2,
  vz2,              // sum c_i^2 (g d)
  volume_vx,        // sum V_i c_xi, centre counting (d^3 sqrt(g d))
  volume_split_vx,  // sum V_i,bin c_xi, split counting (d^3 sqrt(g d))
};
inline constexpr std::size_t kBinFields = 11;
struct BinFieldInfo {
  const char* name;  // dataset name in /samples/bins
  const char* unit;
  const char* meaning;
};
const std::array<BinFieldInfo, kBinFields>& bin_field_info();

// Volume of the part of a sphere (centre height zc, radius r) between the planes z = lo and z = hi.
double sphere_slab_volume(double zc, double r, double lo, double hi);

// Every snapshot's bin sums and scalars, in the order they were taken.
struct ProfileSamples {
  DepthBins bins;
  double area = 0;         // A_b = L W (d^2)
  std::size_t phases = 1;  // snapshots per vibration cycle (1: fixed base)
  // Per snapshot:
  std::vector<double> t;  // time (sqrt(d/g))
  std::vector<std::int64_t> step;
  std::vector<std::int64_t> phase_index;   // 0 .. phases-1: snapshot k of a cycle sits at phase k / phases
  std::vector<double> phase;               // actual omega t / (2 pi) mod 1 (0 for a fixed base)
  std::vector<double> base_offset;         // z_b(t) (d)
  std::vector<double> mean_vx;             // v̄_x over all flowing grains (sqrt(g d))
  std::vector<double> flux;                // sum_i V_i c_xi over all flowing grains (d^3 sqrt(g d))
  std::vector<std::int64_t> below, above;  // flowing grains whose centre lies outside the bins
  // Per snapshot and bin, field by field: fields[f][snapshot * bins.count + b].
  std::array<std::vector<double>, kBinFields> fields;

  std::size_t size() const { return t.size(); }
  const double* row(BinField f, std::size_t snapshot) const {
    return fields[static_cast<std::size_t>(f)].data() + snapshot * bins.count;
  }
  // Bins the flowing grains of g as one more snapshot.
  void record(const Grains& g, double time, std::int64_t step_index, std::int64_t phase_idx, double phase_frac,
              double base_z);
  void reserve(std::size_t snapshots);
};

// ---- Averaged profiles -------------------------------------------------------------------------

// A profile with its standard error per bin.
struct Estimate {
  std::vector<double> value, se;
};

// Time-averaged depth profiles over a set of snapshots. Values pool the sums over every snapshot
// of the set (ratios of sums, so a bin's mean velocity weights every grain-visit equally, as
// fix ave/chunk does); standard errors come from the same estimate on consecutive batches of
// the set (batch means), sd / sqrt(B).
struct DepthProfile {
  std::vector<double> z;  // bin centres (d)
  std::size_t snapshots = 0, batch_size = 0, batches = 0;
  Estimate n;               // mean grains per snapshot in the bin
  Estimate phi, phi_split;  // volume fraction: centre counting (paper) and split
  Estimate vx, vy, vz;      // mean over grains in the bin (paper Eq. 1), sqrt(g d)
  Estimate vx_volume;       // volume-weighted (= mass-weighted) mean v_x, sqrt(g d)
  Estimate Tx, Ty, Tz, T;   // granular temperature <(c - <c>)^2> per component, T = mean of three (g d)
  Estimate Qx;              // A_b phi v_x with the volume-weighted v_x: the true mass flux (see flow_rate.hpp)
  Estimate Qx_split;        // the same with split-volume counting
  Estimate Qx_paper;        // A_b phi <c_x>: the paper's Eq. (3) with the number-mean v_x
  std::vector<double> tau_phi, tau_vx;  // tau_int (snapshots) of the bin's phi and v_x series

  struct Column {
    const char* name;
    const char* unit;
    const char* meaning;
    const Estimate* est;
  };
  std::vector<Column> columns() const;
};

// Averages the snapshots `subset` (indices into s, in time order) with batches of batch_size
// consecutive members of the subset. with_tau: also estimate tau_int per bin (slower).
DepthProfile average_depth_profile(const ProfileSamples& s, const std::vector<std::size_t>& subset,
                                   std::size_t batch_size, bool with_tau = true);

// 0, 1, ..., n-1.
std::vector<std::size_t> all_snapshots(const ProfileSamples& s);

}  // namespace vibrochute
