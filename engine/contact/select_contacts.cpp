#include <algorithm>

#include "contact/pair_forces.hpp"
#include "neighbor/displacement.hpp"

namespace vibrochute::detail {
namespace {

// Flags per candidate: bit 0 within r_i + r_j + near_skin, bit 1 in contact.
constexpr std::uint8_t kNear = 1, kTouch = kTouchFlag;

// Every candidate: contact flags (and near flags) for all of them. Vectorised by the compiler.
void flag_all(const Grains& g, const PairList& pl, double near_skin, std::uint8_t* __restrict flags) {
  const std::size_t n = pl.size();
  const double* __restrict x = g.x.data();
  const double* __restrict y = g.y.data();
  const double* __restrict z = g.z.data();
  const double* __restrict rad = g.radius.data();
  const std::uint32_t* __restrict pi = pl.i.data();
  const std::uint32_t* __restrict pj = pl.j.data();
  const double* __restrict sx = pl.sx.data();
  const double* __restrict sy = pl.sy.data();
  for (std::size_t p = 0; p < n; ++p) {
    const std::uint32_t i = pi[p], j = pj[p];
    const double dx = x[i] - x[j] + sx[p];
    const double dy = y[i] - y[j] + sy[p];
    const double dz = z[i] - z[j];
    const double rsq = dx * dx + dy * dy + dz * dz;
    const double radsum = rad[i] + rad[j];
    const double reach = radsum + near_skin;
    flags[p] = static_cast<std::uint8_t>((rsq < radsum * radsum ? kTouch : 0) | (rsq < reach * reach ? kNear : 0));
  }
}

// The indices whose flag has `bit`, ascending, eight flags a word: most words hold none.
std::size_t compact(const std::uint8_t* flags, std::size_t words, std::uint8_t bit, std::uint32_t* __restrict out) {
  const std::uint64_t mask = 0x0101010101010101ULL * bit;
  std::size_t m = 0;
  for (std::size_t w = 0; w < words; ++w) {
    std::uint64_t bits;
    std::memcpy(&bits, flags + 8 * w, 8);
    bits &= mask;
    while (bits) {
      out[m++] = static_cast<std::uint32_t>(8 * w + (std::countr_zero(bits) >> 3));
      bits &= bits - 1;
    }
  }
  return m;
}

bool near_list_stale(const Grains& g, const PairList& pl, const ContactWorkspace& ws) {
  // Validity depends on the pairs and the positions only (radii never change within a list).
  if (ws.near_generation != pl.generation || ws.near_x0.size() != g.size()) return true;
  const double half = 0.5 * ws.near_skin;
  return max_displacement_sq(g.x.data(), g.y.data(), g.z.data(), ws.near_x0.data(), ws.near_y0.data(),
                             ws.near_z0.data(), g.size()) > half * half;
}

}  // namespace

std::size_t select_contacts(const Grains& g, const PairList& pl, ContactWorkspace& ws) {
  const std::size_t n = pl.size();
  // Padded to whole 8-byte words so the compaction can read the flags a word at a time.
  const std::size_t words = (n + 7) / 8;
  if (ws.touch.size() < words * 8) ws.touch.resize(words * 8);
  if (ws.touching.size() < n) ws.touching.resize(n);
  std::uint8_t* flags = ws.touch.data();
  if (ws.near_skin <= 0.0 || near_list_stale(g, pl, ws)) {
    flag_all(g, pl, std::max(ws.near_skin, 0.0), flags);
    std::fill(flags + n, flags + words * 8, std::uint8_t{0});
    if (ws.near_skin > 0.0) {
      if (ws.near.size() < n) ws.near.resize(n);
      ws.near.resize(compact(flags, words, kNear, ws.near.data()));
      ws.near_x0.assign(g.x.begin(), g.x.end());
      ws.near_y0.assign(g.y.begin(), g.y.end());
      ws.near_z0.assign(g.z.begin(), g.z.end());
      ws.near_generation = pl.generation;
      ++ws.near_builds;
    }
    return compact(flags, words, kTouch, ws.touching.data());
  }
  // The near list only, in two vectorisable passes: contact flags per near pair, then their
  // compaction. Flags of candidates are not rewritten here: the spring reset compares the contact
  // lists of consecutive calls instead (pair_forces.hpp).
  const std::size_t k_end = ws.near.size();
  const std::size_t near_words = (k_end + 7) / 8;
  if (ws.near_touch.size() < near_words * 8) ws.near_touch.resize(near_words * 8);
  {
    const double* __restrict x = g.x.data();
    const double* __restrict y = g.y.data();
    const double* __restrict z = g.z.data();
    const double* __restrict rad = g.radius.data();
    const std::uint32_t* __restrict pi = pl.i.data();
    const std::uint32_t* __restrict pj = pl.j.data();
    const double* __restrict sx = pl.sx.data();
    const double* __restrict sy = pl.sy.data();
    const std::uint32_t* __restrict near = ws.near.data();
    std::uint8_t* __restrict nt = ws.near_touch.data();
    for (std::size_t k = 0; k < k_end; ++k) {
      const std::uint32_t p = near[k], i = pi[p], j = pj[p];
      const double dx = x[i] - x[j] + sx[p];
      const double dy = y[i] - y[j] + sy[p];
      const double dz = z[i] - z[j];
      const double rsq = dx * dx + dy * dy + dz * dz;
      const double radsum = rad[i] + rad[j];
      nt[k] = rsq < radsum * radsum ? 1 : 0;
    }
    std::fill(nt + k_end, nt + near_words * 8, std::uint8_t{0});
  }
  const std::size_t m = compact(ws.near_touch.data(), near_words, 1, ws.touching.data());
  std::uint32_t* __restrict touching = ws.touching.data();
  const std::uint32_t* __restrict near = ws.near.data();
  for (std::size_t k = 0; k < m; ++k) touching[k] = near[touching[k]];
  return m;
}

}  // namespace vibrochute::detail
