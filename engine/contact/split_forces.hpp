#pragma once
// The force loop on a team over the near list, each member running the one-thread loop's chunks
// (packed near test, gather, law, sums: pair_forces.hpp) over its own share of the near pairs, so no
// member holds the whole step's batch. Every grain has one owner (SplitPlan), who sums it, and must
// sum its contacts in the contacts' order, which is the members' order (the near pairs ascend by i):
// a member adds a side to a grain it owns at once unless an earlier member reaches the grain too
// (`late`: the share's boundary slab, grains across the periodic boundary), keeps those sides in
// order, and keeps in order the sides it gives other members' grains; after a barrier each member
// adds, for its grains, the earlier members' sides member by member, its own kept ones, then the later
// members'. The same operations in the same order as the one-thread loop: the same bits.
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "contact/contact_batch.hpp"
#include "contact/contact_springs.hpp"
#include "contact/evaluate_contact.hpp"
#include "core/grains.hpp"
#include "core/team.hpp"

namespace vibrochute::detail {

// Owners are kept in a byte a grain.
inline constexpr int kMostSplitMembers = 256;

// The members' ranges of near pairs and who sums which grain, per near list. The near pairs are split
// in equal shares (whole vectors of eight); member t owns the flowing grains from its first pair's i
// to the next member's, member 0 the base grains too (so the base's sides, from every member, are not
// all added by the last one). A grain is `late` when a member before its owner reaches it.
struct SplitPlan {
  std::vector<std::size_t> grain_begin;   // member t owns flowing grains [grain_begin[t], grain_begin[t + 1])
  std::vector<std::size_t> pair_begin;    // and takes near pairs [pair_begin[t], pair_begin[t + 1])
  std::vector<std::uint8_t> owner, late;  // per grain
  std::vector<std::size_t> kept;          // per member: the most sides it can keep (its near pairs' sides to keep)
  std::size_t builds = SIZE_MAX, grains = 0;
  std::uint64_t generation = 0;
  int members = 0;

  // For the near list of (near_generation, near_builds) whose pairs' grains are ni, nj [0, near).
  bool of(std::uint64_t near_generation, std::size_t near_builds, std::size_t n, int m) const {
    return builds == near_builds && generation == near_generation && grains == n && members == m;
  }
  void make(const std::uint32_t* ni, const std::uint32_t* nj, std::size_t near, std::uint64_t near_generation,
            std::size_t near_builds, std::size_t n, std::size_t n_flowing, int m) {
    const auto ms = static_cast<std::size_t>(m);
    pair_begin.assign(ms + 1, near);
    grain_begin.assign(ms + 1, n_flowing);
    pair_begin[0] = 0, grain_begin[0] = 0;
    for (std::size_t t = 1; t < ms; ++t) {
      pair_begin[t] =
          std::max(pair_begin[t - 1], std::min(near, (share(near, static_cast<int>(t), m).begin + 7) / 8 * 8));
      grain_begin[t] = pair_begin[t] < near ? std::min<std::size_t>(ni[pair_begin[t]], n_flowing) : n_flowing;
      grain_begin[t] = std::max(grain_begin[t], grain_begin[t - 1]);
    }
    owner.assign(n, 0);
    for (std::size_t t = 1; t < ms; ++t)
      std::fill(owner.begin() + static_cast<std::ptrdiff_t>(grain_begin[t]),
                owner.begin() + static_cast<std::ptrdiff_t>(grain_begin[t + 1]), static_cast<std::uint8_t>(t));
    late.assign(n, 0);
    for (std::size_t t = 0; t < ms; ++t)
      for (std::size_t q = pair_begin[t]; q < pair_begin[t + 1]; ++q) {
        if (owner[ni[q]] > t) late[ni[q]] = 1;
        if (owner[nj[q]] > t) late[nj[q]] = 1;
      }
    kept.assign(ms, 0);
    for (std::size_t t = 0; t < ms; ++t)
      for (std::size_t q = pair_begin[t]; q < pair_begin[t + 1]; ++q)
        kept[t] += (owner[ni[q]] != t || late[ni[q]] ? 1 : 0) + (owner[nj[q]] != t || late[nj[q]] ? 1 : 0);
    builds = near_builds, generation = near_generation, grains = n, members = m;
  }
};

// One contact's side kept for later, replayed by accumulate_side.
struct KeptSide {
  std::uint32_t grain;
  bool on_i;
  double fx, fy, fz, lx, ly, lz;
};

// A member's scratch: its chunk's batch, the contacts it found and their springs, the sides it keeps.
struct MemberForces {
  ContactBatch batch;
  std::vector<std::uint32_t> chosen, touching;
  ContactSprings springs;  // its contacts' springs, in order (count unused)
  std::vector<KeptSide> own, given;
  std::size_t contacts = 0, given_count = 0;
  double max_overlap = 0.0;
};

template <class Tangential>
inline void replay(Grains& g, const KeptSide& s) {
  if (s.on_i)
    accumulate_side<Tangential, true>(g, s.grain, s.fx, s.fy, s.fz, s.lx, s.ly, s.lz);
  else
    accumulate_side<Tangential, false>(g, s.grain, s.fx, s.fy, s.fz, s.lx, s.ly, s.lz);
}

}  // namespace vibrochute::detail
