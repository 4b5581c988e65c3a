#include <algorithm>
#include <bit>
#include <cstring>
#include <stdexcept>

#include "contact/contact_selection.hpp"
#include "contact/pair_view.hpp"
#include "core/scalar_loops.hpp"
#include "neighbor/displacement.hpp"

namespace vibrochute::detail {
namespace {

// Candidates [begin, end): contact flags (and near flags).
VIBROCHUTE_SCALAR void flag_all(const Grains& g, const PairList& pl, double near_skin, std::size_t begin,
                                std::size_t end, std::uint8_t* __restrict flags) {
  const PairView v(g, pl);
  for (std::size_t p = begin; p < end; ++p) {
    const double rsq = v.separation(p).rsq, radsum = v.radsum(p);
    const double reach = radsum + near_skin;
    flags[p] =
        static_cast<std::uint8_t>((rsq < radsum * radsum ? kTouchFlag : 0) | (rsq < reach * reach ? kNearFlag : 0));
  }
}

// Near pairs [begin, end): contact flags (1 = touching), through the near list's own copies of the
// pairs' grains and shifts, against its (R_i + R_j)^2 (the same product of the same sum). A flag a
// pair, compacted afterwards: writing each pair's index where the count of contacts so far says
// (branch-free) made every store wait on the comparisons before it (2.07 against 1.46 ns a pair,
// measured alone).
VIBROCHUTE_SCALAR void flag_near(const Grains& g, const NearList& nl, std::size_t begin, std::size_t end,
                                 std::uint8_t* __restrict flags) {
  const PairView v(g, nl.i.data(), nl.j.data(), nullptr, nullptr);
  for (std::size_t k = begin; k < end; ++k) {
    const double radsum = v.radsum(k);
    flags[k] = v.separation(k, nl.sx(k), nl.sy(k)).rsq < radsum * radsum ? 1 : 0;
  }
}

// The separations of near pairs near_index[0, m) into the batch's dx, dy, dz, rsq from 0.
VIBROCHUTE_SCALAR void separations_of(const Grains& g, const NearList& nl, const std::uint32_t* near_index,
                                      std::size_t m, ContactBatch& batch) {
  const PairView v(g, nl.i.data(), nl.j.data(), nullptr, nullptr);
  const BatchView b(batch);
  for (std::size_t c = 0; c < m; ++c) {
    const std::uint32_t k = near_index[c];
    const Separation s = v.separation(k, nl.sx(k), nl.sy(k));
    b.dx[c] = s.dx, b.dy[c] = s.dy, b.dz[c] = s.dz, b.rsq[c] = s.rsq;
  }
}

// Per 8-bit mask, the positions of its set bits, ascending (the rest zero).
struct SetBits {
  std::uint8_t at[256][8] = {};
  constexpr SetBits() {
    for (int mask = 0; mask < 256; ++mask)
      for (int b = 0, n = 0; b < 8; ++b)
        if (mask >> b & 1) at[mask][n++] = static_cast<std::uint8_t>(b);
  }
};
constexpr SetBits kSetBits;

// The indices in [begin, end) whose flag has `bit`, ascending, written from out[0]; eight flags a
// word (begin is a multiple of 8 and the flags are zero-padded to whole words). Branch-free: a word's
// flags become an 8-bit mask (one multiply), whose set bits' positions a table gives; all eight are
// written and the count advances by the mask's popcount, so out must hold 8 past the last word's
// first index (a member's share, whole words, never writes into the next one's).
std::size_t compact(const std::uint8_t* flags, std::size_t begin, std::size_t end, std::uint8_t bit,
                    std::uint32_t* __restrict out) {
  const int shift = std::countr_zero(static_cast<unsigned>(bit));
  std::size_t m = 0;
  for (std::size_t w = begin; w < end; w += 8) {
    std::uint64_t bits;
    std::memcpy(&bits, flags + w, 8);
    const auto mask = static_cast<unsigned>((((bits >> shift) & 0x0101010101010101ULL) * 0x0102040810204080ULL) >> 56);
    const std::uint8_t* at = kSetBits.at[mask];
    for (int u = 0; u < 8; ++u) out[m + static_cast<std::size_t>(u)] = static_cast<std::uint32_t>(w + at[u]);
    m += static_cast<std::size_t>(std::popcount(mask));
  }
  return m;
}

// Member t's share of n flags, in whole words of 8 (compact reads words).
Range word_share(std::size_t n, int t, int members) {
  const Range w = share((n + 7) / 8, t, members);
  return {std::min(8 * w.begin, n), std::min(8 * w.end, n)};
}

}  // namespace

bool near_list_of(const Grains& g, const PairList& pl, const ContactWorkspace& ws) {
  return ws.near.skin > 0.0 && ws.near.generation == pl.generation && ws.near.x0.size() == g.size();
}

bool near_list_holds(const Grains& g, const PairList& pl, const ContactWorkspace& ws) {
  // Validity depends on the pairs and the positions only (radii never change within a list).
  if (!near_list_of(g, pl, ws)) return false;
  const double half = 0.5 * ws.near.skin;
  return !any_displaced_beyond(g.x.data(), g.y.data(), g.z.data(), ws.near.x0.data(), ws.near.y0.data(),
                               ws.near.z0.data(), g.size(), half * half);
}

bool prepare_selection(const Grains& g, const PairList& pl, ContactWorkspace& ws, int members,
                       std::size_t batch_contacts) {
  const std::size_t n = pl.size();
  // The step's verdict stands while the list it was taken against does (a rebuild since makes the
  // near list stale).
  const bool known = ws.near_holds >= 0 && ws.near.generation == pl.generation;
  const bool full = known ? ws.near_holds == 0 : !near_list_holds(g, pl, ws);
  ws.near_holds = -1;
  const std::size_t tested = full ? n : ws.near.pairs.size();
  // Flags padded to whole 8-byte words, the padding zero, so the compaction reads a word at a time
  // (and writes up to 8 indices past the contacts).
  std::vector<std::uint8_t>& flags = full ? ws.touch : ws.near.touch;
  const std::size_t padded = (tested + 7) / 8 * 8;
  grow_to(flags, padded);
  std::fill(flags.begin() + static_cast<std::ptrdiff_t>(tested), flags.begin() + static_cast<std::ptrdiff_t>(padded),
            std::uint8_t{0});
  grow_to(ws.selected, padded + 8);
  grow_to(ws.touching, tested);
  if (full && ws.near.skin > 0.0) {
    grow_to(ws.near_selected, padded + 8);
    if (ws.near.pairs.capacity() < n) {  // finish_selection fills them up to n
      const std::size_t room = n + n / 4 + 16;
      ws.near.pairs.reserve(room), ws.near.i.reserve(room), ws.near.j.reserve(room);
      ws.near.code.reserve(room);
    }
  }
  ws.batch.reserve(std::min(tested, batch_contacts));
  ws.member_contacts.assign(static_cast<std::size_t>(members), 0);
  ws.member_near.assign(static_cast<std::size_t>(members), 0);
  ws.member_max_overlap.assign(static_cast<std::size_t>(members), 0.0);
  return full;
}

Range select_share(const Grains& g, const PairList& pl, ContactWorkspace& ws, bool full, int t, int members,
                   const PackedPosition* packed) {
  const auto member = static_cast<std::size_t>(t);
  if (full) {
    const Range r = word_share(pl.size(), t, members);
    std::uint8_t* flags = ws.touch.data();
    const double skin = std::max(ws.near.skin, 0.0);
    if (!packed || !flag_candidates(packed, pl, skin, r.begin, r.end, flags))
      flag_all(g, pl, skin, r.begin, r.end, flags);
    const std::size_t end = (r.end + 7) / 8 * 8;
    if (ws.near.skin > 0.0)
      ws.member_near[member] = compact(flags, r.begin, end, kNearFlag, ws.near_selected.data() + r.begin);
    ws.member_contacts[member] = compact(flags, r.begin, end, kTouchFlag, ws.selected.data() + r.begin);
    return {r.begin, r.begin + ws.member_contacts[member]};
  }
  // The near list only. Flags of candidates are not rewritten here: the spring reset compares the
  // contact lists of consecutive calls instead (reset_springs_share).
  const Range r = word_share(ws.near.pairs.size(), t, members);
  flag_near(g, ws.near, r.begin, r.end, ws.near.touch.data());
  std::uint32_t* __restrict out = ws.selected.data() + r.begin;
  const std::size_t m = compact(ws.near.touch.data(), r.begin, (r.end + 7) / 8 * 8, 1, out);
  const std::uint32_t* __restrict near = ws.near.pairs.data();
  for (std::size_t k = 0; k < m; ++k) out[k] = near[out[k]];  // near index -> pair
  ws.member_contacts[member] = m;
  return {r.begin, r.begin + m};
}

std::size_t select_near_scalar(const Grains& g, NearList& nl, std::size_t begin, std::size_t end, std::uint32_t* out,
                               ContactBatch& batch) {
  flag_near(g, nl, begin, end, nl.touch.data());
  const std::size_t m = compact(nl.touch.data(), begin, (end + 7) / 8 * 8, 1, out);
  separations_of(g, nl, out, m, batch);
  return m;
}

namespace {
// Each axis's shifts are 0, the largest and the smallest of the pair list's (a periodic box's 0,
// +L, -L): coded 0, 1, 2 by their bits, so the table gives back every shift's bits (also where two
// of the three are equal). Once a pair list (the near list's generation says which it was made
// from), for every candidate (unit stride: it vectorises).
void code_shifts(const PairList& pl, NearList& nl) {
  const std::size_t n = pl.size();
  const double *sx = pl.sx.data(), *sy = pl.sy.data();
  double x_lo = 0, x_hi = 0, y_lo = 0, y_hi = 0;
  for (std::size_t p = 0; p < n; ++p) x_lo = std::min(x_lo, sx[p]), x_hi = std::max(x_hi, sx[p]);
  for (std::size_t p = 0; p < n; ++p) y_lo = std::min(y_lo, sy[p]), y_hi = std::max(y_hi, sy[p]);
  nl.shift_x = {0.0, x_hi, x_lo}, nl.shift_y = {0.0, y_hi, y_lo};
  const auto bits = [](double v) { return std::bit_cast<std::uint64_t>(v); };
  const std::uint64_t xh = bits(x_hi), xl = bits(x_lo), yh = bits(y_hi), yl = bits(y_lo);
  grow_to(nl.pair_code, n);
  std::uint8_t* __restrict code = nl.pair_code.data();
  unsigned odd = 0;  // a shift none of the three is
  for (std::size_t p = 0; p < n; ++p) {
    const std::uint64_t bx = bits(sx[p]), by = bits(sy[p]);
    const unsigned hx = bx == xh, lx = bx == xl, hy = by == yh, ly = by == yl;
    odd |= (bx != 0 && !(hx | lx)) | (by != 0 && !(hy | ly));
    code[p] = static_cast<std::uint8_t>((hx + (lx & ~hx) * 2) | (hy + (ly & ~hy) * 2) << 4);
  }
  if (odd) throw std::logic_error("near list: an image shift other than 0, +L and -L along an axis");
}

}  // namespace

void finish_selection(const Grains& g, const PairList& pl, ContactWorkspace& ws, bool full, int members) {
  if (!full || ws.near.skin <= 0.0) return;
  // The members' near segments, end to end: the near list, ascending.
  std::size_t k = 0;
  if (ws.near.pairs.size() < pl.size()) ws.near.pairs.resize(pl.size());
  for (int t = 0; t < members; ++t) {
    const Range r = word_share(pl.size(), t, members);
    const std::size_t c = ws.member_near[static_cast<std::size_t>(t)];
    std::copy_n(ws.near_selected.begin() + static_cast<std::ptrdiff_t>(r.begin), c,
                ws.near.pairs.begin() + static_cast<std::ptrdiff_t>(k));
    k += c;
  }
  ws.near.pairs.resize(k);
  NearList& nl = ws.near;
  nl.i.resize(k), nl.j.resize(k), nl.code.resize(k);
  if (nl.generation != pl.generation) code_shifts(pl, nl);  // a near list of another pair list before
  const std::uint8_t* pair_code = nl.pair_code.data();
  for (std::size_t q = 0; q < k; ++q) {
    const std::uint32_t p = nl.pairs[q];
    nl.i[q] = pl.i[p], nl.j[q] = pl.j[p], nl.code[q] = pair_code[p];
  }
  ws.near.x0.assign(g.x.begin(), g.x.end());
  ws.near.y0.assign(g.y.begin(), g.y.end());
  ws.near.z0.assign(g.z.begin(), g.z.end());
  ws.near.generation = pl.generation;
  ++ws.near.builds;
}

void reset_springs_share(PairList& pl, const ContactWorkspace& ws, std::size_t m, int t, int members) {
  const Range r = share(ws.was.count, t, members);
  const std::uint32_t* touching = ws.touching.data();
  const std::uint32_t* was = ws.was.pairs.data();
  if (r.begin == r.end) return;
  std::size_t k = static_cast<std::size_t>(std::lower_bound(touching, touching + m, was[r.begin]) - touching);
  for (std::size_t q = r.begin; q < r.end; ++q) {
    const std::uint32_t p = was[q];
    while (k < m && touching[k] < p) ++k;
    if (k == m || touching[k] != p) pl.hx[p] = pl.hy[p] = pl.hz[p] = 0.0;
  }
}

void lend_springs(PairList& pl, ContactWorkspace& ws) {
  const NearList& nl = ws.near;
  if (nl.generation != pl.generation || ws.was.generation != pl.generation)
    throw std::logic_error("force loop: springs lent against another pair list");
  ContactSprings& lent = ws.lent;
  const std::size_t m = ws.was.count;
  lent.grow(m);
  std::size_t q = 0, k = 0;
  for (std::size_t u = 0; u < m; ++u) {
    const std::uint32_t p = ws.was.pairs[u];
    while (q < nl.pairs.size() && nl.pairs[q] < p) ++q;
    // A contact is a near pair while the near list is valid; were one not, it cannot touch now
    // and its spring is zeroed, as the reference loop would.
    if (q < nl.pairs.size() && nl.pairs[q] == p) {
      lent.near[k] = static_cast<std::uint32_t>(q), lent.hx[k] = pl.hx[p], lent.hy[k] = pl.hy[p], lent.hz[k] = pl.hz[p];
      ++k;
    }
    pl.hx[p] = pl.hy[p] = pl.hz[p] = 0.0;
  }
  lent.count = k;
  pl.springs_lent = true;
}

void return_springs(PairList& pl, ContactWorkspace& ws) {
  if (!pl.springs_lent) return;
  const NearList& nl = ws.near;
  if (nl.generation != pl.generation)
    throw std::logic_error("force loop: the pair list changed while the force loop held its springs");
  const ContactSprings& lent = ws.lent;
  for (std::size_t k = 0; k < lent.count; ++k) {
    const std::uint32_t p = nl.pairs[lent.near[k]];
    pl.hx[p] = lent.hx[k], pl.hy[p] = lent.hy[k], pl.hz[p] = lent.hz[k];
  }
  pl.springs_lent = false;
}

std::size_t select_contacts(const Grains& g, const PairList& pl, ContactWorkspace& ws) {
  const bool full = prepare_selection(g, pl, ws, 1);
  const Range sel = select_share(g, pl, ws, full, 0, 1);
  finish_selection(g, pl, ws, full, 1);
  std::copy(ws.selected.begin() + static_cast<std::ptrdiff_t>(sel.begin),
            ws.selected.begin() + static_cast<std::ptrdiff_t>(sel.end), ws.touching.begin());
  return sel.end - sel.begin;
}

}  // namespace vibrochute::detail
