#include "neighbor/neighbor_list.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>

namespace vibrochute {

NeighborList::NeighborList(const Box& box, double reach, double skin) : box_(box), reach_(reach), skin_(skin) {
  const double cell = reach + skin;
  nx_ = static_cast<int>(std::floor(box.length / cell));
  ny_ = static_cast<int>(std::floor(box.width / cell));
  if (nx_ < 3 || ny_ < 3)
    throw std::invalid_argument("neighbour list: the box must hold at least 3 x 3 cell columns");
}

bool NeighborList::needs_rebuild(const Grains& g) const {
  if (builds_ == 0 || x0_.size() != g.size()) return true;
  const double limit = 0.25 * skin_ * skin_;
  for (std::size_t k = 0; k < g.size(); ++k) {
    const double dx = g.x[k] - x0_[k], dy = g.y[k] - y0_[k], dz = g.z[k] - z0_[k];
    if (dx * dx + dy * dy + dz * dz > limit) return true;
  }
  return false;
}

void NeighborList::build(Grains& g) {
  const std::size_t n = g.size();
  for (std::size_t k = 0; k < n; ++k) {
    g.x[k] = box_.wrap_x(g.x[k]);
    g.y[k] = box_.wrap_y(g.y[k]);
    if (!std::isfinite(g.z[k])) throw std::runtime_error("neighbour list: non-finite position");
  }
  x0_ = g.x;
  y0_ = g.y;
  z0_ = g.z;

  // Counting sort of grains into columns, then by z within each column.
  const int ncol = nx_ * ny_;
  std::vector<int> column(n);
  start_.assign(ncol + 1, 0);
  for (std::size_t k = 0; k < n; ++k) {
    const int cx = std::min(nx_ - 1, static_cast<int>(g.x[k] / box_.length * nx_));
    const int cy = std::min(ny_ - 1, static_cast<int>(g.y[k] / box_.width * ny_));
    column[k] = cx + nx_ * cy;
    ++start_[column[k] + 1];
  }
  std::partial_sum(start_.begin(), start_.end(), start_.begin());
  order_.resize(n);
  {
    std::vector<std::uint32_t> fill(start_.begin(), start_.end() - 1);
    for (std::size_t k = 0; k < n; ++k) order_[fill[column[k]]++] = static_cast<std::uint32_t>(k);
  }
  for (int c = 0; c < ncol; ++c)
    std::sort(order_.begin() + start_[c], order_.begin() + start_[c + 1],
              [&](std::uint32_t a, std::uint32_t b) { return g.z[a] < g.z[b] || (g.z[a] == g.z[b] && a < b); });
  zsorted_.resize(n);
  for (std::size_t k = 0; k < n; ++k) zsorted_[k] = g.z[order_[k]];

  std::swap(old_, pairs_);
  pairs_.clear();
  const double cut = reach_ + skin_;
  for (std::size_t a = 0; a < n; ++a) {
    const int ca = column[a];
    const int cx = ca % nx_, cy = ca / nx_;
    for (int oy = -1; oy <= 1; ++oy) {
      for (int ox = -1; ox <= 1; ++ox) {
        int bx = cx + ox, by = cy + oy;
        double shift_x = 0, shift_y = 0;  // shift added to x_a - x_b
        if (bx < 0) { bx += nx_; shift_x = box_.length; }   // b's image lies at x_b - L
        if (bx >= nx_) { bx -= nx_; shift_x = -box_.length; }
        if (by < 0) { by += ny_; shift_y = box_.width; }
        if (by >= ny_) { by -= ny_; shift_y = -box_.width; }
        const int cb = bx + nx_ * by;
        auto lo = std::lower_bound(zsorted_.begin() + start_[cb], zsorted_.begin() + start_[cb + 1], g.z[a] - cut);
        for (auto it = lo; it != zsorted_.begin() + start_[cb + 1] && *it <= g.z[a] + cut; ++it) {
          const std::uint32_t b = order_[it - zsorted_.begin()];
          if (b <= a) continue;
          if (g.is_base(a) && g.is_base(b)) continue;
          const double dx = g.x[a] - g.x[b] + shift_x, dy = g.y[a] - g.y[b] + shift_y, dz = g.z[a] - g.z[b];
          const double rc = g.radius[a] + g.radius[b] + skin_;
          if (dx * dx + dy * dy + dz * dz < rc * rc)
            pairs_.add(static_cast<std::uint32_t>(a), b, shift_x, shift_y);
        }
      }
    }
  }
  // The pairs are generated per grain a, so they are ordered by i; sort j within each i for a
  // deterministic, cache-friendly order independent of the column layout.
  {
    std::vector<std::size_t> idx(pairs_.size());
    std::iota(idx.begin(), idx.end(), 0);
    std::sort(idx.begin(), idx.end(), [&](std::size_t p, std::size_t q) {
      return pairs_.i[p] != pairs_.i[q] ? pairs_.i[p] < pairs_.i[q] : pairs_.j[p] < pairs_.j[q];
    });
    PairList sorted;
    for (std::size_t p : idx) sorted.add(pairs_.i[p], pairs_.j[p], pairs_.sx[p], pairs_.sy[p]);
    pairs_ = std::move(sorted);
  }

  // Carry the contact history by grain id. Keys are (smaller id, larger id); a spring stored for
  // the other orientation changes sign.
  struct Entry {
    std::int64_t lo, hi;
    std::size_t p;
    bool flipped;
  };
  std::vector<Entry> open;
  for (std::size_t p = 0; p < old_.size(); ++p) {
    if (old_.hx[p] == 0.0 && old_.hy[p] == 0.0 && old_.hz[p] == 0.0) continue;
    const std::int64_t a = g.id[old_.i[p]], b = g.id[old_.j[p]];
    open.push_back({std::min(a, b), std::max(a, b), p, a > b});
  }
  std::sort(open.begin(), open.end(), [](const Entry& u, const Entry& v) { return u.lo != v.lo ? u.lo < v.lo : u.hi < v.hi; });
  std::size_t carried = 0;
  if (!open.empty()) {
    for (std::size_t p = 0; p < pairs_.size(); ++p) {
      const std::int64_t a = g.id[pairs_.i[p]], b = g.id[pairs_.j[p]];
      const Entry key{std::min(a, b), std::max(a, b), 0, false};
      auto it = std::lower_bound(open.begin(), open.end(), key, [](const Entry& u, const Entry& v) {
        return u.lo != v.lo ? u.lo < v.lo : u.hi < v.hi;
      });
      if (it == open.end() || it->lo != key.lo || it->hi != key.hi) continue;
      const double sign = (it->flipped == (a > b)) ? 1.0 : -1.0;
      pairs_.hx[p] = sign * old_.hx[it->p];
      pairs_.hy[p] = sign * old_.hy[it->p];
      pairs_.hz[p] = sign * old_.hz[it->p];
      ++carried;
    }
  }
  // An open contact always lies within the skin, so it must be found again.
  if (carried != open.size())
    throw std::logic_error("neighbour list: an open contact was lost at rebuild (grain moved more than skin/2?)");
  ++builds_;
}

std::vector<NeighborList::OpenContact> NeighborList::open_contacts(const Grains& g) const {
  std::vector<OpenContact> out;
  for (std::size_t p = 0; p < pairs_.size(); ++p) {
    if (pairs_.hx[p] == 0.0 && pairs_.hy[p] == 0.0 && pairs_.hz[p] == 0.0) continue;
    const std::int64_t a = g.id[pairs_.i[p]], b = g.id[pairs_.j[p]];
    const double s = a < b ? 1.0 : -1.0;
    out.push_back({std::min(a, b), std::max(a, b), s * pairs_.hx[p], s * pairs_.hy[p], s * pairs_.hz[p]});
  }
  std::sort(out.begin(), out.end(), [](const OpenContact& u, const OpenContact& v) {
    return u.a != v.a ? u.a < v.a : u.b < v.b;
  });
  return out;
}

void NeighborList::restore_contacts(const Grains& g, const std::vector<OpenContact>& contacts) {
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
  if (restored != contacts.size()) throw std::runtime_error("checkpoint: an open contact is not among the neighbour pairs");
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
