#pragma once
// The force loop over the candidate pairs, written once and instantiated per law combination
// (contact_laws.hpp). Both loops evaluate one contact through detail::evaluate_contact
// (evaluate_contact.hpp), so they agree bit for bit:
//  - add_pair_forces_reference: one pass over every candidate, law and accumulation together;
//  - add_pair_forces (production): select the touching pairs (contact_selection.hpp), gather them
//    into a batch and evaluate the law for all of them (contact_batch.hpp: independent iterations,
//    no branches, no scattered stores), then add the batch to the grains in the reference's order.
//    On one thread it does so chunk by chunk (with the ledger, in one chunk), its springs lent to
//    it between calls, its sums in a row a grain (add_pair_forces_in_chunks, packed_forces.hpp; left
//    there for the step's next pass with keep_rows) and its grains' inputs from a record a grain
//    (packed_inputs.hpp). A team over a near list that holds splits the near pairs, each member
//    running those chunks over its share (add_pair_forces_split, split_forces.hpp); otherwise (a full
//    pass, the ledger) it takes the whole step's batch.
// Both take a Ledger flag (the energy ledger, sim/energy_ledger.hpp): when set, each contact's normal
// damping force and tangential force are kept, so the ledger can take their power at the full-step
// velocities once the step is done (contact_power.hpp). Off, the loops compile to what they were.
#include <algorithm>
#include <cstddef>
#include <cstdint>

#include "contact/contact_batch.hpp"
#include "contact/contact_laws.hpp"
#include "contact/contact_selection.hpp"
#include "contact/evaluate_contact.hpp"
#include "contact/packed_forces.hpp"
#include "contact/packed_inputs.hpp"
#include "contact/pair_view.hpp"
#include "core/grains.hpp"
#include "core/scalar_loops.hpp"
#include "core/team.hpp"
#include "neighbor/pair_list.hpp"

namespace vibrochute {

struct ContactStats {
  double max_overlap = 0;    // largest overlap, units of d
  std::size_t contacts = 0;  // pairs in contact
};

namespace detail {

// Adds contacts [0, m) to the grains [g0, g1) only, in the contacts' order, so every grain sums its
// contacts as the reference does whoever owns it. The contacts ascend by i (the pair list is
// ordered by (i, j)), and j > i: before the first contact with i >= g0 only j sides can be ours,
// and from the first with i >= g1 none.
template <class Tangential>
VIBROCHUTE_SCALAR void accumulate_owned(Grains& g, std::size_t m, const ContactBatch& b, std::size_t g0,
                                        std::size_t g1) {
  const std::uint32_t *gi = b.gi.data(), *gj = b.gj.data();
  const auto first_with_i_from = [&](std::size_t grain) {
    return static_cast<std::size_t>(std::partition_point(gi, gi + m, [&](std::uint32_t i) { return i < grain; }) - gi);
  };
  const std::size_t k0 = g0 == 0 ? 0 : first_with_i_from(g0);
  const std::size_t k1 = g1 >= g.size() ? m : first_with_i_from(g1);
  for (std::size_t k = 0; k < k0; ++k) {
    const std::uint32_t j = gj[k];
    if (j >= g0 && j < g1)
      accumulate_side<Tangential, false>(g, j, b.fx[k], b.fy[k], b.fz[k], b.lx[k], b.ly[k], b.lz[k]);
  }
  for (std::size_t k = k0; k < k1; ++k) {
    const std::uint32_t i = gi[k], j = gj[k];
    accumulate_side<Tangential, true>(g, i, b.fx[k], b.fy[k], b.fz[k], b.lx[k], b.ly[k], b.lz[k]);
    if (j < g1) accumulate_side<Tangential, false>(g, j, b.fx[k], b.fy[k], b.fz[k], b.lx[k], b.ly[k], b.lz[k]);
  }
}

// This call's contacts touching[0, m), of the pair list of `generation`, as the next call's previous
// ones (whose springs it zeroes when they part).
inline void remember_contacts(ContactWorkspace& ws, std::size_t m, std::uint64_t generation) {
  grow_to(ws.was.pairs, m);
  std::copy_n(ws.touching.begin(), m, ws.was.pairs.begin());
  ws.was.count = m;
  ws.was.generation = generation;
}

// Contacts and near pairs a chunk of the one-thread loop (add_pair_forces): a chunk's batch (at most
// kChunk + 8 contacts, ~120 KiB) stays in L2 from its gather to its accumulation, where the whole
// step's batch of a big scene streams from memory twice.
inline constexpr std::size_t kChunk = 512;
// The most grains whose sums the one-thread loop keeps in rows (packed_forces.hpp) that it writes
// back to the columns itself: 256 KiB of them, in L2.
inline constexpr std::size_t kRowsUpTo = 4096;
// The most where it leaves them for the next step's pass to read (keep_rows): no pass writes them back,
// and the rows and the gather's records (2.5 MiB each here) pay while the state sits in L3 (measured on
// the 2-core Zen 5, ns a particle-step, the step with and without them alternating in one process:
// 4416 grains -7 %, 9936 -9 %, 17664 -9 %, 39744 -4 to -6 %; 70656 +12 %).
inline constexpr std::size_t kKeptRowsUpTo = 40960;

// Gathers the contacts of near pairs (their separations are in the batch already: select_near):
// contact c is near pair near_index[c] (ascending), its pair written to touching[c]; its spring is
// the previous call's when it was a contact then (found by a merge from `cursor`, which advances),
// zero when not; what its grains give from their packed records when given (packed_inputs.hpp), else
// from their columns. The same values as gather_batch's.
template <class Tangential>
VIBROCHUTE_SCALAR void gather_near(const Grains& g, const PackedInput* inputs, const NearList& nl,
                                   const std::uint32_t* near_index, std::size_t count, std::uint32_t* touching,
                                   ContactBatch& b, const ContactSprings& was, std::size_t& cursor) {
  const BatchView v(b);
  // In narrow loops: one that reads and writes every array at once needs more base pointers than
  // the core has registers (measured: ~13 % of its samples moved spilled pointers back).
  const std::uint32_t *pairs = nl.pairs.data(), *ni = nl.i.data(), *nj = nl.j.data();
  for (std::size_t c = 0; c < count; ++c) {
    const std::uint32_t q = near_index[c];
    touching[c] = pairs[q], v.gi[c] = ni[q], v.gj[c] = nj[q];
  }
  if constexpr (Tangential::needs_history) {
    const std::uint32_t* was_near = was.near.data();
    std::size_t u = cursor;
    for (std::size_t c = 0; c < count; ++c) {
      const std::uint32_t q = near_index[c];
      while (u < was.count && was_near[u] < q) ++u;
      if (u < was.count && was_near[u] == q)
        v.hx[c] = was.hx[u], v.hy[c] = was.hy[u], v.hz[c] = was.hz[u];
      else
        v.hx[c] = v.hy[c] = v.hz[c] = 0.0;
    }
    cursor = u;
  }
  if (inputs)
    gather_packed_inputs(inputs, b, 0, count);
  else
    gather_grain_inputs(g, b, 0, count);
}

// The law on a chunk's gathered contacts [0, count) (springs advanced in the batch when
// update_history; with Ledger the ledger's parts kept). Returns the chunk's largest overlap.
template <class Normal, class Tangential, bool Ledger>
VIBROCHUTE_SCALAR double chunk_law(ContactBatch& b, std::size_t count, const ContactParams& c, double dt,
                                   bool update_history, bool tangential_damping) {
  if (update_history)
    batch_law<Normal, Tangential, true, Ledger>(b, 0, count, c, dt, tangential_damping);
  else
    batch_law<Normal, Tangential, false, Ledger>(b, 0, count, c, dt, tangential_damping);
  double max_overlap = 0.0;
  for (std::size_t k = 0; k < count; ++k) max_overlap = std::max(max_overlap, b.overlap[k]);
  return max_overlap;
}

// One chunk of gathered contacts [0, count): the law (springs advanced in the batch; with Ledger
// the ledger's parts kept), and the forces added to the grains in the contacts' order (as
// accumulate_owned does for one member): to their rows when given, else to their columns. Returns
// the chunk's largest overlap.
template <class Normal, class Tangential, bool Ledger>
VIBROCHUTE_SCALAR double finish_chunk(Grains& g, PackedForce* rows, ContactBatch& b, std::size_t count,
                                      const ContactParams& c, double dt, bool update_history, bool tangential_damping) {
  const double max_overlap = chunk_law<Normal, Tangential, Ledger>(b, count, c, dt, update_history, tangential_damping);
  if (rows) {
    add_packed<Tangential::needs_rotation>(rows, b, count);
    return max_overlap;
  }
  for (std::size_t k = 0; k < count; ++k) {
    const std::uint32_t i = b.gi[k], j = b.gj[k];
    accumulate_side<Tangential, true>(g, i, b.fx[k], b.fy[k], b.fz[k], b.lx[k], b.ly[k], b.lz[k]);
    accumulate_side<Tangential, false>(g, j, b.fx[k], b.fy[k], b.fz[k], b.lx[k], b.ly[k], b.lz[k]);
  }
  return max_overlap;
}

// add_pair_forces on one thread, chunk by chunk: on the near list, each chunk of near pairs is
// tested, compacted, gathered, evaluated and added while its data is in cache, the springs lent to
// the loop (the contacts', in contact order: ContactSprings); on a full pass (every candidate
// tested), the contacts are processed in chunks of kChunk, springs through the pair list. With the
// ledger, one chunk of every contact, so that the batch holds the step's contacts and their ledger
// parts for contact_power, as the team loop's does (a chunk's parts copied into a record of the
// step measured slower: 18.1 -> 19.1 us a fixed step). The same operations in the same order as
// the team loop, so the same bits.
// With keep_rows, sums made in rows are left there (ws.forces_in_rows), the columns zero, for the next
// step's first pass to read (integrate/kick_from_rows.hpp): the pass that wrote them to the columns is
// saved. after_contacts then must not read the forces (the step's hook does nothing when it defers).
template <class Normal, class Tangential, bool Ledger, class GrainHook>
ContactStats add_pair_forces_in_chunks(Grains& g, PairList& pl, const ContactParams& c, double dt, bool update_history,
                                       ContactWorkspace& ws, const GrainHook& after_contacts, bool keep_rows) {
  const bool full = prepare_selection(g, pl, ws, 1, Ledger ? SIZE_MAX : kChunk + 8);
  const bool tangential_damping = c.gamma_t != 0.0;
  ContactBatch& b = ws.batch;
  std::uint32_t* touching = ws.touching.data();
  std::size_t m = 0;
  double max_overlap = 0.0;
  // The sums in a row a grain while the rows stay in L2 (kRowsUpTo grains; kKeptRowsUpTo where they
  // are kept for the next pass) and the last call had contacts for at least a sixth of the grains: else
  // writing every row back costs more than the rows save (measured, us a step: 1104 grains, 608
  // contacts 13.1 -> 12.2, 59 contacts 7.9 -> 8.4; ns a particle-step, written back: 9936 grains
  // 13.3 -> 13.9, 70656 grains 20.7 -> 24.8; with the ledger, 39744 grains +15 %). The same bits
  // either way. The rows are zero on entry: unpack_forces, or the step's pass that reads them, leaves
  // them so (a call that threw may not have).
  PackedForce* rows = nullptr;
  if (g.size() <= (keep_rows ? kKeptRowsUpTo : kRowsUpTo) && ws.count * 6 >= g.size()) {
    if (ws.forces.size() != g.size() || !ws.forces_zero) ws.forces.assign(g.size(), PackedForce{});
    ws.forces_zero = false;
    rows = ws.forces.data();
  }
  // The positions packed for the vector tests, where they are built (else the scalar ones run).
  const PackedPosition* packed = nullptr;
  if (vector_contact_tests()) pack_positions(g, ws.packed), packed = ws.packed.data();
  // The grains' inputs packed for the near list's gather (packed_inputs.hpp) on the rows' condition,
  // the vector tests built: else packing every grain costs more than the gathers save (measured, ns a
  // particle-step, alternating in one process: 1104 grains, 608 contacts 11.2 -> 10.7; rows written
  // back, 9936 grains 13.0 -> 13.5, 70656 grains 17.4 -> 19.5; rows kept: above).
  const PackedInput* inputs = nullptr;
  if (rows && packed && !full) pack_inputs(g, ws.inputs), inputs = ws.inputs.data();
  if (full) {
    return_springs(pl, ws);  // a full pass reads and writes them through the pairs
    const bool same_list = ws.was.generation == pl.generation;
    const Range sel = select_share(g, pl, ws, true, 0, 1, packed);
    const std::uint32_t* selected = ws.selected.data() + sel.begin;
    m = sel.end - sel.begin;
    const std::size_t chunk = Ledger ? std::max<std::size_t>(m, 1) : kChunk;
    for (std::size_t k0 = 0; k0 < m; k0 += chunk) {
      const std::size_t count = std::min(chunk, m - k0);
      gather_batch<Tangential, false>(g, pl, selected + k0, count, touching + k0, b, 0);
      max_overlap = std::max(max_overlap, finish_chunk<Normal, Tangential, Ledger>(g, rows, b, count, c, dt,
                                                                                   update_history, tangential_damping));
      if constexpr (Tangential::needs_history)
        for (std::size_t k = 0; k < count; ++k) {
          const std::uint32_t p = touching[k0 + k];
          pl.hx[p] = b.hx[k], pl.hy[p] = b.hy[k], pl.hz[p] = b.hz[k];
        }
    }
    if constexpr (Tangential::needs_history) {
      if (same_list)
        reset_springs_share(pl, ws, m, 0, 1);
      else {
        const std::uint8_t* touch = ws.touch.data();
        for (std::size_t p = 0; p < pl.size(); ++p)
          if (!(touch[p] & kTouchFlag)) pl.hx[p] = pl.hy[p] = pl.hz[p] = 0.0;
      }
    }
  } else {
    const std::size_t near = ws.near.pairs.size();
    ContactSprings& now = ws.lent_next;
    if constexpr (Tangential::needs_history) {
      if (!pl.springs_lent) lend_springs(pl, ws);
      now.grow(near);
    }
    std::uint32_t* chosen = ws.selected.data();
    std::size_t cursor = 0;
    const std::size_t chunk = Ledger ? std::max<std::size_t>(near, 1) : kChunk;
    for (std::size_t q0 = 0; q0 < near; q0 += chunk) {
      const std::size_t count = select_near(g, packed, ws.near, q0, std::min(q0 + chunk, near), chosen, b);
      gather_near<Tangential>(g, inputs, ws.near, chosen, count, touching + m, b, ws.lent, cursor);
      max_overlap = std::max(max_overlap, finish_chunk<Normal, Tangential, Ledger>(g, rows, b, count, c, dt,
                                                                                   update_history, tangential_damping));
      if constexpr (Tangential::needs_history) now.put(m, chosen, b.hx.data(), b.hy.data(), b.hz.data(), count);
      m += count;
    }
    if constexpr (Tangential::needs_history) {
      // The previous call's contacts that are not among these dropped out: their springs are zero.
      now.count = m;
      std::swap(ws.lent, ws.lent_next);
    }
  }
  if constexpr (Tangential::needs_history) remember_contacts(ws, m, pl.generation);
  if (rows && keep_rows) {
    ws.forces_in_rows = true;
  } else if (rows) {
    unpack_forces(rows, g);  // the columns were zero: the sums are theirs
    ws.forces_zero = true;
  }
  after_contacts(0, std::size_t{0}, g.size());
  finish_selection(g, pl, ws, full, 1);
  ws.count = m;
  return ContactStats{max_overlap, m};
}

// add_pair_forces on a team over a near list that holds (split_forces.hpp): each member the one-thread
// loop's chunks over its range of near pairs, its sides to grains that also get earlier members' kept
// and added after a barrier in member order. The springs lent as on one thread, the contacts and their
// springs joined in member order: the same bits as one thread.
template <class Normal, class Tangential, class GrainHook>
ContactStats add_pair_forces_split(Grains& g, PairList& pl, const ContactParams& c, double dt, bool update_history,
                                   ContactWorkspace& ws, Team* team, const GrainHook& after_contacts) {
  const int members = vibrochute::members(team);
  const std::size_t n = g.size();
  NearList& nl = ws.near;
  const std::size_t near = nl.pairs.size();
  const bool tangential_damping = c.gamma_t != 0.0;
  SplitPlan& plan = ws.split;
  if (!plan.of(nl.generation, nl.builds, n, members))
    plan.make(nl.i.data(), nl.j.data(), near, nl.generation, nl.builds, n, g.n_flowing, members);
  if (ws.member_forces.size() < static_cast<std::size_t>(members))
    ws.member_forces.resize(static_cast<std::size_t>(members));
  ContactSprings& now = ws.lent_next;
  if constexpr (Tangential::needs_history) {
    if (!pl.springs_lent) lend_springs(pl, ws);
    now.grow(near);
  }
  PackedPosition* packed = nullptr;
  if (vector_contact_tests()) {
    if (ws.packed.size() != n) ws.packed.resize(n);
    packed = ws.packed.data();
  }
  run_members(team, [&](int t) {
    const auto u = static_cast<std::size_t>(t);
    MemberForces& mf = ws.member_forces[u];
    const std::size_t g0 = plan.grain_begin[u], g1 = plan.grain_begin[u + 1];  // its flowing grains
    const std::size_t q_begin = plan.pair_begin[u], q_end = plan.pair_begin[u + 1], span = q_end - q_begin;
    if (packed) {
      const Range r = share(n, t, members);
      pack_positions(g, packed, r.begin, r.end);
    }
    mf.batch.reserve(kChunk + 8);
    grow_to(mf.chosen, kChunk + 8), grow_to(mf.touching, span + 8);
    if constexpr (Tangential::needs_history) mf.springs.grow(span);
    grow_to(mf.own, plan.kept[u]), grow_to(mf.given, plan.kept[u]);
    sync_members(team);  // every grain's position packed
    std::size_t cursor = 0;
    if constexpr (Tangential::needs_history)
      cursor = static_cast<std::size_t>(
          std::lower_bound(ws.lent.near.begin(), ws.lent.near.begin() + static_cast<std::ptrdiff_t>(ws.lent.count),
                           static_cast<std::uint32_t>(q_begin)) -
          ws.lent.near.begin());
    const std::uint8_t *late = plan.late.data(), *owner = plan.owner.data();
    const auto me = static_cast<std::uint8_t>(t);
    std::size_t m = 0, own = 0, given = 0;
    double max_overlap = 0.0;
    ContactBatch& b = mf.batch;
    for (std::size_t q0 = q_begin; q0 < q_end; q0 += kChunk) {
      const std::size_t count = select_near(g, packed, nl, q0, std::min(q0 + kChunk, q_end), mf.chosen.data(), b);
      gather_near<Tangential>(g, nullptr, nl, mf.chosen.data(), count, mf.touching.data() + m, b, ws.lent, cursor);
      max_overlap = std::max(max_overlap,
                             chunk_law<Normal, Tangential, false>(b, count, c, dt, update_history, tangential_damping));
      for (std::size_t k = 0; k < count; ++k) {
        const double fx = b.fx[k], fy = b.fy[k], fz = b.fz[k], lx = b.lx[k], ly = b.ly[k], lz = b.lz[k];
        const std::uint32_t i = b.gi[k], j = b.gj[k];
        if (owner[i] == me && !late[i])
          accumulate_side<Tangential, true>(g, i, fx, fy, fz, lx, ly, lz);
        else
          (owner[i] == me ? mf.own[own++] : mf.given[given++]) = KeptSide{i, true, fx, fy, fz, lx, ly, lz};
        if (owner[j] == me && !late[j])
          accumulate_side<Tangential, false>(g, j, fx, fy, fz, lx, ly, lz);
        else
          (owner[j] == me ? mf.own[own++] : mf.given[given++]) = KeptSide{j, false, fx, fy, fz, lx, ly, lz};
      }
      if constexpr (Tangential::needs_history)
        mf.springs.put(m, mf.chosen.data(), b.hx.data(), b.hy.data(), b.hz.data(), count);
      m += count;
    }
    mf.contacts = m, mf.given_count = given, mf.max_overlap = max_overlap;
    sync_members(team);
    // The sides other members gave this one's grains and its own kept ones, in the members' order.
    const auto replay_given = [&](std::size_t v) {
      const MemberForces& e = ws.member_forces[v];
      for (std::size_t k = 0; k < e.given_count; ++k)
        if (owner[e.given[k].grain] == me) replay<Tangential>(g, e.given[k]);
    };
    std::size_t at = 0;
    for (std::size_t v = 0; v < u; ++v) replay_given(v), at += ws.member_forces[v].contacts;
    for (std::size_t k = 0; k < own; ++k) replay<Tangential>(g, mf.own[k]);
    for (std::size_t v = u + 1; v < static_cast<std::size_t>(members); ++v) replay_given(v);
    // This member's contacts and springs at their place in the step's list.
    std::copy_n(mf.touching.begin(), m, ws.touching.begin() + static_cast<std::ptrdiff_t>(at));
    if constexpr (Tangential::needs_history) {
      const ContactSprings& mine = mf.springs;
      now.put(at, mine.near.data(), mine.hx.data(), mine.hy.data(), mine.hz.data(), m);
    }
    after_contacts(t, g0, g1);
    if (t == 0 && n > g.n_flowing) after_contacts(t, g.n_flowing, n);  // the base grains, member 0's
  });
  std::size_t m = 0;
  double max_overlap = 0.0;
  for (int t = 0; t < members; ++t) {
    const MemberForces& e = ws.member_forces[static_cast<std::size_t>(t)];
    m += e.contacts, max_overlap = std::max(max_overlap, e.max_overlap);
  }
  if constexpr (Tangential::needs_history) {
    now.count = m;
    std::swap(ws.lent, ws.lent_next);
    remember_contacts(ws, m, pl.generation);
  }
  ws.count = m;
  return ContactStats{max_overlap, m};
}

}  // namespace detail

// Does nothing with a member's grains (add_pair_forces' default hook).
struct NoGrainHook {
  void operator()(int, std::size_t, std::size_t) const {}
};

// The reference force loop: every candidate pair in one pass, law and accumulation together. Kept
// as the unoptimised path that the production loop must equal bit for bit
// (tests/unit/pair_forces_test.cpp, make bench). With update_history false (the set-up force
// evaluation before the first step, as LAMMPS does) springs are read, not advanced. With Ledger,
// `record` receives what the production loop keeps in its workspace (the contacts in order, their
// separation, damping and tangential forces, torque levers), so contact_power reads either alike.
template <class Normal, class Tangential, bool Ledger = false>
ContactStats add_pair_forces_reference(Grains& g, PairList& pl, const ContactParams& c, double dt, bool update_history,
                                       ContactWorkspace* record = nullptr) {
  pl.require_springs_home("reference force loop");
  ContactStats stats;
  const bool tangential_damping = c.gamma_t != 0.0;
  const std::size_t n = pl.size();
  if constexpr (Ledger) {
    grow_to(record->touching, n);
    record->batch.reserve(n);
  }
  const PairView pairs(g, pl);
  for (std::size_t p = 0; p < n; ++p) {
    const std::uint32_t i = pl.i[p], j = pl.j[p];
    const Separation s = pairs.separation(p);
    const double radsum = pairs.radsum(p);
    if (s.rsq >= radsum * radsum) {
      if constexpr (Tangential::needs_history) pl.hx[p] = pl.hy[p] = pl.hz[p] = 0.0;
      continue;
    }
    double hx = 0, hy = 0, hz = 0;
    if constexpr (Tangential::needs_history) hx = pl.hx[p], hy = pl.hy[p], hz = pl.hz[p];
    const auto f = detail::evaluate_contact<Normal, Tangential>(detail::gather_contact(g, i, j, s), hx, hy, hz, c, dt,
                                                                update_history, tangential_damping);
    if constexpr (Tangential::needs_history) pl.hx[p] = hx, pl.hy[p] = hy, pl.hz[p] = hz;
    if constexpr (Ledger) {
      const std::size_t k = stats.contacts;
      const detail::BatchView b(record->batch);
      record->touching[k] = static_cast<std::uint32_t>(p);
      b.gi[k] = i, b.gj[k] = j;
      b.dx[k] = s.dx, b.dy[k] = s.dy, b.dz[k] = s.dz, b.damp[k] = f.damp;
      b.ftx[k] = f.ftx, b.fty[k] = f.fty, b.ftz[k] = f.ftz, b.lx[k] = f.lx, b.ly[k] = f.ly, b.lz[k] = f.lz;
    }
    ++stats.contacts;
    stats.max_overlap = std::max(stats.max_overlap, f.overlap);
    detail::accumulate<Tangential>(g, i, j, f.fx, f.fy, f.fz, f.lx, f.ly, f.lz);
  }
  if constexpr (Ledger) record->count = stats.contacts;
  return stats;
}

// The production loop (see the top of the file), shared by a team when one is given (members' work
// by fixed ranges, every grain's sum in the reference's order: the same bits for any team size).
// The grains' forces and torques must be zero on entry (the caller zeroes them where it is
// cheapest). Once member t has accumulated the contacts of its grains [begin, end) (contiguous slots;
// a member may call it for more than one range), it calls after_contacts(t, begin, end): per-grain work that needs
// the finished contact forces (the step's gravity and second half kick, sim/simulation.cpp) runs
// there without another barrier. Springs of pairs that stopped touching are zeroed from the
// previous call's contact list instead of a sweep over every candidate; after a rebuild (a new list
// generation) the sweep is done once.
// With keep_rows, one thread may leave its sums in the workspace's rows (ws.forces_in_rows): for a
// caller whose next use of them can read them there (the step's deferred kick).
template <class Normal, class Tangential, bool Ledger = false, class GrainHook = NoGrainHook>
ContactStats add_pair_forces(Grains& g, PairList& pl, const ContactParams& c, double dt, bool update_history,
                             ContactWorkspace& ws, Team* team = nullptr, const GrainHook& after_contacts = {},
                             bool keep_rows = false) {
  const int members = vibrochute::members(team);
  if (members == 1)
    return detail::add_pair_forces_in_chunks<Normal, Tangential, Ledger>(g, pl, c, dt, update_history, ws,
                                                                         after_contacts, keep_rows);
  const bool full = detail::prepare_selection(g, pl, ws, members);
  if constexpr (!Ledger)
    if (!full && members <= detail::kMostSplitMembers)
      return detail::add_pair_forces_split<Normal, Tangential>(g, pl, c, dt, update_history, ws, team, after_contacts);
  detail::return_springs(pl, ws);  // this loop reads and writes them through the pairs
  const bool tangential_damping = c.gamma_t != 0.0;
  const bool same_list = ws.was.generation == pl.generation;
  ContactBatch& b = ws.batch;
  run_members(team, [&](int t) {
    const auto member = static_cast<std::size_t>(t);
    const Range sel = detail::select_share(g, pl, ws, full, t, members);
    const std::size_t mine = sel.end - sel.begin;
    sync_members(team);
    // This member's contacts follow those of the members before it in one ascending list.
    std::size_t out = 0;
    for (std::size_t u = 0; u < member; ++u) out += ws.member_contacts[u];
    detail::gather_batch<Tangential, Ledger>(g, pl, ws.selected.data() + sel.begin, mine, ws.touching.data(), b, out);
    if (update_history)
      detail::batch_law<Normal, Tangential, true, Ledger>(b, out, out + mine, c, dt, tangential_damping);
    else
      detail::batch_law<Normal, Tangential, false, Ledger>(b, out, out + mine, c, dt, tangential_damping);
    double max_overlap = 0.0;
    for (std::size_t k = out; k < out + mine; ++k) {
      const std::uint32_t p = ws.touching[k];
      if constexpr (Tangential::needs_history) pl.hx[p] = b.hx[k], pl.hy[p] = b.hy[k], pl.hz[p] = b.hz[k];
      max_overlap = std::max(max_overlap, b.overlap[k]);
    }
    ws.member_max_overlap[member] = max_overlap;
    sync_members(team);
    std::size_t m = 0;
    for (std::size_t u = 0; u < static_cast<std::size_t>(members); ++u) m += ws.member_contacts[u];
    if constexpr (Tangential::needs_history) {
      if (same_list)
        detail::reset_springs_share(pl, ws, m, t, members);
      else {
        const Range r = share(pl.size(), t, members);
        const std::uint8_t* touch = ws.touch.data();
        for (std::size_t p = r.begin; p < r.end; ++p)
          if (!(touch[p] & detail::kTouchFlag)) pl.hx[p] = pl.hy[p] = pl.hz[p] = 0.0;
      }
    }
    const Range own = share(g.size(), t, members);
    detail::accumulate_owned<Tangential>(g, m, b, own.begin, own.end);
    after_contacts(t, own.begin, own.end);
  });
  detail::finish_selection(g, pl, ws, full, members);
  std::size_t m = 0;
  double max_overlap = 0.0;
  for (std::size_t u = 0; u < static_cast<std::size_t>(members); ++u)
    m += ws.member_contacts[u], max_overlap = std::max(max_overlap, ws.member_max_overlap[u]);
  ws.count = m;
  if constexpr (Tangential::needs_history) detail::remember_contacts(ws, m, pl.generation);
  return ContactStats{max_overlap, m};
}

}  // namespace vibrochute
