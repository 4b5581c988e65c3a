#include "neighbor/neighbor_list.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>

#include "neighbor/displacement.hpp"

#if defined(__AVX512F__) && defined(__AVX512VL__)
#include <immintrin.h>

#include <bit>
#define VIBROCHUTE_SCAN_AVX512 1
#endif

namespace vibrochute {

NeighborList::NeighborList(const Box& box, double reach, double skin) : box_(box), reach_(reach), skin_(skin) {
  const double cell = reach + skin;
  nx_ = static_cast<int>(std::floor(box.length / cell));
  ny_ = static_cast<int>(std::floor(box.width / cell));
  if (nx_ < 3 || ny_ < 3) throw std::invalid_argument("neighbour list: the box must hold at least 3 x 3 cell columns");
}

bool NeighborList::needs_rebuild(const Grains& g) const {
  if (builds_ == 0 || x0_.size() != g.size()) return true;
  // A NaN displacement is skipped here; the run guards stop a non-finite state.
  return any_displaced_beyond(g.x.data(), g.y.data(), g.z.data(), x0_.data(), y0_.data(), z0_.data(), g.size(),
                              0.25 * skin_ * skin_);
}

bool NeighborList::build(Grains& g, bool renumber) {
  pairs_.require_springs_home("neighbour list build");
  const std::size_t n = g.size();
  for (std::size_t k = 0; k < n; ++k) {
    g.x[k] = box_.wrap_x(g.x[k]);
    g.y[k] = box_.wrap_y(g.y[k]);
    if (!std::isfinite(g.z[k])) throw std::runtime_error("neighbour list: non-finite position");
  }

  // Counting sort of grains into columns, then by z within each column. Every buffer is a member,
  // so a rebuild allocates nothing once the lists have grown to size.
  const int ncol = nx_ * ny_;
  column_.resize(n);
  start_.assign(ncol + 1, 0);
  for (std::size_t k = 0; k < n; ++k) {
    const int cx = std::min(nx_ - 1, static_cast<int>(g.x[k] / box_.length * nx_));
    const int cy = std::min(ny_ - 1, static_cast<int>(g.y[k] / box_.width * ny_));
    column_[k] = cx + nx_ * cy;
    ++start_[column_[k] + 1];
  }
  std::partial_sum(start_.begin(), start_.end(), start_.begin());
  order_.resize(n);
  fill_.assign(start_.begin(), start_.end() - 1);
  for (std::size_t k = 0; k < n; ++k) order_[fill_[column_[k]]++] = static_cast<std::uint32_t>(k);
  for (int c = 0; c < ncol; ++c)
    std::sort(order_.begin() + start_[c], order_.begin() + start_[c + 1],
              [&](std::uint32_t a, std::uint32_t b) { return g.z[a] < g.z[b] || (g.z[a] == g.z[b] && a < b); });
  const bool renumbered = renumber && renumber_in_column_order(g);
  x0_.assign(g.x.begin(), g.x.end());
  y0_.assign(g.y.begin(), g.y.end());
  z0_.assign(g.z.begin(), g.z.end());

  // The columns' grains side by side in (column, z) order, so the scans below read contiguous memory.
  zsorted_.resize(n), sorted_x_.resize(n), sorted_y_.resize(n), sorted_r_.resize(n);
  for (std::size_t k = 0; k < n; ++k) {
    const std::uint32_t b = order_[k];
    zsorted_[k] = g.z[b], sorted_x_[k] = g.x[b], sorted_y_[k] = g.y[b], sorted_r_[k] = g.radius[b];
  }

  // Candidates by a half stencil: each column with itself (partners later in z order) and with 4 of
  // its 8 neighbours, so every pair of grains in neighbouring columns is looked at once. A pair is
  // kept by the tests a scan from its lower slot i makes (z window, then distance, with i's image
  // shift), written exactly as the full stencil wrote them, so the list is the same to the bit
  // whichever grain's scan finds it. The scan's window is a little wider than `cut`, so that it
  // holds every pair those tests can keep. Branch-free: every pair looked at is written, kept when
  // it passes.
  const double cut = reach_ + skin_;
  const double wide = cut * (1 + 1e-9) + 1e-12;
  const double skin = skin_;
  const std::size_t n_flowing = g.n_flowing;
  const double *zs = zsorted_.data(), *xs = sorted_x_.data(), *ys = sorted_y_.data(), *rs = sorted_r_.data();
  const std::uint32_t *order = order_.data(), *start = start_.data();
  // The image shift added to x_a - x_b for a grain b of column (cx + ox, cy + oy) seen from column
  // (cx, cy), and that column's index.
  const auto neighbour = [&](int cx, int cy, int ox, int oy, double& shift_x, double& shift_y) {
    int bx = cx + ox, by = cy + oy;
    shift_x = 0, shift_y = 0;
    if (bx < 0) bx += nx_, shift_x = box_.length;  // b's image lies at x_b - L
    if (bx >= nx_) bx -= nx_, shift_x = -box_.length;
    if (by < 0) by += ny_, shift_y = box_.width;
    if (by >= ny_) by -= ny_, shift_y = -box_.width;
    return bx + nx_ * by;
  };
  static constexpr int kHalf[5][2] = {{0, 0}, {1, 0}, {-1, 1}, {0, 1}, {1, 1}};
  std::size_t found = 0, room = found_.size();
  for (int ca = 0; ca < ncol; ++ca) {
    const int cx = ca % nx_, cy = ca / nx_;
    for (const auto& o : kHalf) {
      double fx, fy, bx, by;  // shifts seen from ca's grains, and from cb's
      const int cb = neighbour(cx, cy, o[0], o[1], fx, fy);
      neighbour(cb % nx_, cb / nx_, -o[0], -o[1], bx, by);
      const bool same = o[0] == 0 && o[1] == 0;
      std::size_t k0 = start[cb];
      const std::size_t last = start[cb + 1];
      // Room for every grain of cb per grain of ca: a scan never writes past it.
      const std::size_t need = found + (start[ca + 1] - start[ca]) * (last - k0);
      if (need > room) found_.resize(room = need + need / 4 + 64);
      Found* out = found_.data();
      for (std::size_t q = start[ca]; q < start[ca + 1]; ++q) {
        const std::uint32_t a = order[q];
        const double za = zs[q];
        if (same)
          k0 = q + 1;
        else
          while (k0 < last && zs[k0] < za - wide) ++k0;
        std::size_t k = k0;
#ifdef VIBROCHUTE_SCAN_AVX512
        // Eight partners at a time, each lane the scalar loop's operations on its pair (so the same
        // pairs): both orders' separations and window tests made, the lower slot's taken.
        {
          const __m512d vza = _mm512_set1_pd(za), vxa = _mm512_set1_pd(xs[q]), vya = _mm512_set1_pd(ys[q]),
                        vra = _mm512_set1_pd(rs[q]), vfx = _mm512_set1_pd(fx), vfy = _mm512_set1_pd(fy),
                        vbx = _mm512_set1_pd(bx), vby = _mm512_set1_pd(by), vcut = _mm512_set1_pd(cut),
                        vskin = _mm512_set1_pd(skin), vtop = _mm512_set1_pd(za + wide);
          const __m256i va = _mm256_set1_epi32(static_cast<int>(a)),
                        vnf = _mm256_set1_epi32(static_cast<int>(n_flowing));
          const __mmask8 a_base = a >= n_flowing ? 0xff : 0;
          for (; k < last; k += 8) {
            const std::size_t lanes = std::min<std::size_t>(8, last - k);
            const __mmask8 in = static_cast<__mmask8>((1u << lanes) - 1);
            const __m512d zb = _mm512_maskz_loadu_pd(in, zs + k);
            const __mmask8 live = _mm512_mask_cmp_pd_mask(in, zb, vtop, _CMP_LE_OQ);
            const __m256i vb = _mm256_maskz_loadu_epi32(in, order + k);
            const __mmask8 a_first = _mm256_cmp_epu32_mask(va, vb, _MM_CMPINT_LT);
            const __m512d xb = _mm512_maskz_loadu_pd(in, xs + k), yb = _mm512_maskz_loadu_pd(in, ys + k),
                          rb = _mm512_maskz_loadu_pd(in, rs + k);
            // x_i - x_j + s: (x_a - x_b) + f where a comes first, (x_b - x_a) + b's shift where b does.
            const __m512d dx = _mm512_mask_blend_pd(a_first, _mm512_add_pd(_mm512_sub_pd(xb, vxa), vbx),
                                                    _mm512_add_pd(_mm512_sub_pd(vxa, xb), vfx));
            const __m512d dy = _mm512_mask_blend_pd(a_first, _mm512_add_pd(_mm512_sub_pd(yb, vya), vby),
                                                    _mm512_add_pd(_mm512_sub_pd(vya, yb), vfy));
            const __m512d dz = _mm512_mask_blend_pd(a_first, _mm512_sub_pd(zb, vza), _mm512_sub_pd(vza, zb));
            const __m512d rc = _mm512_mask_blend_pd(a_first, _mm512_add_pd(_mm512_add_pd(rb, vra), vskin),
                                                    _mm512_add_pd(_mm512_add_pd(vra, rb), vskin));
            // The window from the lower slot: !(z_j < z_i - cut) & (z_j <= z_i + cut).
            const __mmask8 win_a = _mm512_cmp_pd_mask(zb, _mm512_sub_pd(vza, vcut), _CMP_NLT_UQ) &
                                   _mm512_cmp_pd_mask(zb, _mm512_add_pd(vza, vcut), _CMP_LE_OQ);
            const __mmask8 win_b = _mm512_cmp_pd_mask(vza, _mm512_sub_pd(zb, vcut), _CMP_NLT_UQ) &
                                   _mm512_cmp_pd_mask(vza, _mm512_add_pd(zb, vcut), _CMP_LE_OQ);
            const __mmask8 window = (a_first & win_a) | (~a_first & win_b);
            const __mmask8 both_base = a_base & _mm256_cmp_epu32_mask(vb, vnf, _MM_CMPINT_NLT);
            const __m512d d2 =
                _mm512_add_pd(_mm512_add_pd(_mm512_mul_pd(dx, dx), _mm512_mul_pd(dy, dy)), _mm512_mul_pd(dz, dz));
            unsigned keep = live & window & static_cast<__mmask8>(~both_base) &
                            _mm512_cmp_pd_mask(d2, _mm512_mul_pd(rc, rc), _CMP_LT_OQ);
            for (; keep != 0; keep &= keep - 1) {
              const int u = std::countr_zero(keep);
              const std::uint32_t b = order[k + u];
              out[found++] =
                  a < b ? Found{(std::uint64_t{a} << 32) | b, fx, fy} : Found{(std::uint64_t{b} << 32) | a, bx, by};
            }
            if (live != in || lanes < 8) {
              k = last;  // past the window (or the column): this grain's scan of cb is done
              break;
            }
          }
        }
#endif
        for (; k < last && zs[k] <= za + wide; ++k) {
          const std::uint32_t b = order[k];
          const bool a_first = a < b;
          const std::size_t qi = a_first ? q : k, qj = a_first ? k : q;
          const std::uint32_t i = a_first ? a : b, j = a_first ? b : a;
          const double sx = a_first ? fx : bx, sy = a_first ? fy : by;
          const double zi = zs[qi], zj = zs[qj];
          const double dx = xs[qi] - xs[qj] + sx, dy = ys[qi] - ys[qj] + sy;
          const double dz = zi - zj;
          const double rc = rs[qi] + rs[qj] + skin;
          const bool keep = !(zj < zi - cut) & (zj <= zi + cut) & !((i >= n_flowing) & (j >= n_flowing)) &
                            (dx * dx + dy * dy + dz * dz < rc * rc);
          out[found] = {(std::uint64_t{i} << 32) | j, sx, sy};
          found += keep ? 1 : 0;
        }
      }
    }
  }
  // Sorted by (i, j) in two stable counting passes, by j and then by i (no comparison sort: their
  // branches mispredicted): a deterministic, cache-friendly order independent of the column layout.
  const auto counting_pass = [&](const Found* from, Found* to, int shift) {
    count_.assign(n + 1, 0);
    for (std::size_t f = 0; f < found; ++f) ++count_[((from[f].key >> shift) & 0xffffffffu) + 1];
    std::partial_sum(count_.begin(), count_.end(), count_.begin());
    for (std::size_t f = 0; f < found; ++f) to[count_[(from[f].key >> shift) & 0xffffffffu]++] = from[f];
  };
  if (by_i_.size() < found) by_i_.resize(found + found / 4 + 64);
  counting_pass(found_.data(), by_i_.data(), 0);   // by j
  counting_pass(by_i_.data(), found_.data(), 32);  // by i, stable: (i, j)
  std::swap(old_, pairs_);
  pairs_.clear();
  pairs_.resize(found);
  for (std::size_t f = 0; f < found; ++f) {
    pairs_.i[f] = static_cast<std::uint32_t>(found_[f].key >> 32);
    pairs_.j[f] = static_cast<std::uint32_t>(found_[f].key);
    pairs_.sx[f] = found_[f].sx, pairs_.sy[f] = found_[f].sy;
  }

  // Carry the contact history: both lists are ordered by (i, j) and slots are grain identities
  // within a simulation, so one merge pass finds every open contact again.
  std::size_t open = 0, carried = 0;
  for (std::size_t q = 0, p = 0; q < old_.size(); ++q) {
    if (old_.hx[q] == 0.0 && old_.hy[q] == 0.0 && old_.hz[q] == 0.0) continue;
    ++open;
    const std::uint64_t key = (std::uint64_t{old_.i[q]} << 32) | old_.j[q];
    while (p < pairs_.size() && ((std::uint64_t{pairs_.i[p]} << 32) | pairs_.j[p]) < key) ++p;
    if (p < pairs_.size() && pairs_.i[p] == old_.i[q] && pairs_.j[p] == old_.j[q]) {
      pairs_.hx[p] = old_.hx[q];
      pairs_.hy[p] = old_.hy[q];
      pairs_.hz[p] = old_.hz[q];
      ++carried;
    }
  }
  // An open contact always lies within the skin, so it must be found again.
  if (carried != open)
    throw std::logic_error("neighbour list: an open contact was lost at rebuild (grain moved more than skin/2?)");
  ++builds_;
  return renumbered;
}

bool NeighborList::renumber_in_column_order(Grains& g) {
  const std::size_t n = g.size();
  // Slot q takes grain from_[q]: the flowing grains in (column, z) order, then the base grains so.
  from_.clear();
  for (const std::uint32_t k : order_)
    if (!g.is_base(k)) from_.push_back(k);
  for (const std::uint32_t k : order_)
    if (g.is_base(k)) from_.push_back(k);
  bool identity = true;
  for (std::size_t q = 0; q < n && identity; ++q) identity = from_[q] == q;
  if (identity) return false;
  to_.resize(n);
  for (std::size_t q = 0; q < n; ++q) to_[from_[q]] = static_cast<std::uint32_t>(q);
  g.permute(from_, permute_scratch_, permute_id_scratch_);
  // The column sort in the new numbering (the sort by (z, slot) within a column is unchanged: the
  // new slots follow it).
  for (auto& k : order_) k = to_[k];
  column_scratch_.resize(n);
  for (std::size_t q = 0; q < n; ++q) column_scratch_[q] = column_[from_[q]];
  column_.swap(column_scratch_);
  // The open contacts of the last list in the new numbering, each as (a < b, spring of a relative
  // to b), ordered by (a, b) as the carry below merges them.
  std::vector<Open>& open = open_;
  open.clear();
  for (std::size_t q = 0; q < pairs_.size(); ++q) {
    if (pairs_.hx[q] == 0.0 && pairs_.hy[q] == 0.0 && pairs_.hz[q] == 0.0) continue;
    const std::uint32_t a = to_[pairs_.i[q]], b = to_[pairs_.j[q]];
    if (a < b)
      open.push_back({a, b, pairs_.hx[q], pairs_.hy[q], pairs_.hz[q]});
    else
      open.push_back({b, a, -pairs_.hx[q], -pairs_.hy[q], -pairs_.hz[q]});
  }
  std::sort(open.begin(), open.end(), [](const Open& u, const Open& v) { return u.a != v.a ? u.a < v.a : u.b < v.b; });
  pairs_.clear();
  for (const Open& o : open) {
    pairs_.add(o.a, o.b, 0.0, 0.0);
    pairs_.hx.back() = o.hx, pairs_.hy.back() = o.hy, pairs_.hz.back() = o.hz;
  }
  return true;
}

void NeighborList::rebuild_from_reference(Grains& g, const std::vector<double>& x0, const std::vector<double>& y0,
                                          const std::vector<double>& z0) {
  if (x0.size() != g.size() || y0.size() != g.size() || z0.size() != g.size())
    throw std::runtime_error("neighbour list: reference positions for another number of grains");
  pairs_.require_springs_home("neighbour list rebuild from a reference");
  Column x(x0.begin(), x0.end()), y(y0.begin(), y0.end()), z(z0.begin(), z0.end());
  std::swap(g.x, x);
  std::swap(g.y, y);
  std::swap(g.z, z);
  pairs_.clear();  // nothing to carry: the springs come from the checkpoint
  build(g);        // the reference was wrapped when it was taken: the build leaves it as it is
  std::swap(g.x, x);
  std::swap(g.y, y);
  std::swap(g.z, z);
}

std::vector<NeighborList::OpenContact> NeighborList::open_contacts(const Grains& g) const {
  pairs_.require_springs_home("open contacts");
  std::vector<OpenContact> out;
  for (std::size_t p = 0; p < pairs_.size(); ++p) {
    if (pairs_.hx[p] == 0.0 && pairs_.hy[p] == 0.0 && pairs_.hz[p] == 0.0) continue;
    const std::int64_t a = g.id[pairs_.i[p]], b = g.id[pairs_.j[p]];
    const double s = a < b ? 1.0 : -1.0;
    out.push_back({std::min(a, b), std::max(a, b), s * pairs_.hx[p], s * pairs_.hy[p], s * pairs_.hz[p]});
  }
  std::sort(out.begin(), out.end(),
            [](const OpenContact& u, const OpenContact& v) { return u.a != v.a ? u.a < v.a : u.b < v.b; });
  return out;
}

void NeighborList::restore_contacts(const Grains& g, const std::vector<OpenContact>& contacts) {
  pairs_.require_springs_home("restore contacts");
  std::size_t restored = 0;
  for (std::size_t p = 0; p < pairs_.size(); ++p) {
    const std::int64_t a = g.id[pairs_.i[p]], b = g.id[pairs_.j[p]];
    const OpenContact key{std::min(a, b), std::max(a, b), 0, 0, 0};
    auto it = std::lower_bound(contacts.begin(), contacts.end(), key, [](const OpenContact& u, const OpenContact& v) {
      return u.a != v.a ? u.a < v.a : u.b < v.b;
    });
    if (it == contacts.end() || it->a != key.a || it->b != key.b) continue;
    const double s = a < b ? 1.0 : -1.0;
    pairs_.hx[p] = s * it->hx;
    pairs_.hy[p] = s * it->hy;
    pairs_.hz[p] = s * it->hz;
    ++restored;
  }
  pairs_.edit_history();
  if (restored != contacts.size())
    throw std::runtime_error("checkpoint: an open contact is not among the neighbour pairs");
}

PairList brute_force_pairs(const Grains& g, const Box& box, double skin) {
  PairList out;
  for (std::size_t a = 0; a < g.size(); ++a) {
    for (std::size_t b = a + 1; b < g.size(); ++b) {
      if (g.is_base(a) && g.is_base(b)) continue;
      double dx = g.x[a] - g.x[b], dy = g.y[a] - g.y[b];
      const double shift_x = -box.length * std::round(dx / box.length);
      const double shift_y = -box.width * std::round(dy / box.width);
      dx += shift_x;
      dy += shift_y;
      const double dz = g.z[a] - g.z[b];
      const double rc = g.radius[a] + g.radius[b] + skin;
      if (dx * dx + dy * dy + dz * dz < rc * rc)
        out.add(static_cast<std::uint32_t>(a), static_cast<std::uint32_t>(b), shift_x, shift_y);
    }
  }
  return out;
}

}  // namespace vibrochute
