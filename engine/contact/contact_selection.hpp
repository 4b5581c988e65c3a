#pragma once
// Which candidate pairs touch: the selection the production force loop starts with, the near list
// that keeps it short, and the contacts of the previous call (whose springs are zeroed when they
// part). Implemented in select_contacts.cpp; nothing here depends on a law.
#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "contact/contact_batch.hpp"
#include "contact/contact_springs.hpp"
#include "contact/packed_forces.hpp"
#include "contact/packed_inputs.hpp"
#include "contact/packed_positions.hpp"
#include "contact/split_forces.hpp"
#include "core/grains.hpp"
#include "core/team.hpp"
#include "neighbor/pair_list.hpp"

namespace vibrochute {

// The near list: the candidates closer than r_i + r_j + skin when it was made, ascending. While no
// grain has moved skin / 2 since, every pair in contact is in it, so the selection tests these
// instead of every candidate (a second-level Verlet list inside the first: the neighbour list's
// skin keeps builds rare, this one keeps the per-step test short). Remade when the pair list changes
// (generation) or a grain has moved too far; the result is the same bits. Each near pair's grains
// and image shift are copied beside it, so the per-step test streams through them instead of
// reading the pair list through the pair's index: 9 bytes a pair, the shift as a code into the
// axis's three shift values (a periodic box's 0, +L, -L) and the contact distance recomputed from the
// radii (the same sum and product as when it was stored: the same bits), where the shifts and
// (R_i + R_j)^2 as doubles made 32 (the big scene's near test streams them from memory).
struct NearList {
  static constexpr int kShiftValues = 8;  // a table of shifts is one vector's lanes (codes 0-2 used)
  double skin = 0.02;                     // d; 0 turns the near list off
  std::vector<std::uint32_t> pairs;
  std::vector<std::uint32_t> i, j;  // pairs' grains
  // Pair k's image shift added to x_i - x_j is shift_x[code[k] & 7], to y_i - y_j shift_y[code[k] >> 4].
  std::vector<std::uint8_t> code;
  std::array<double, kShiftValues> shift_x{}, shift_y{};
  std::vector<std::uint8_t> touch;  // per near pair: 1 when in contact
  Column x0, y0, z0;                // the positions it was made at
  std::uint64_t generation = 0;     // the pair list's it was made from
  std::size_t builds = 0;
  std::vector<std::uint8_t> pair_code;  // every candidate's code, of the pair list of `generation`

  double sx(std::size_t k) const { return shift_x[code[k] & 7]; }
  double sy(std::size_t k) const { return shift_y[code[k] >> 4]; }
};

// The pairs in contact at the previous call, [0, count) of pairs, against the list of `generation`.
struct PreviousContacts {
  std::vector<std::uint32_t> pairs;
  std::size_t count = 0;
  std::uint64_t generation = 0;
};

// Scratch of the force loop, owned by the simulation so the step loop never allocates.
struct ContactWorkspace {
  std::vector<std::uint8_t> touch;      // per candidate pair: flags of the selection pass (detail::kTouchFlag)
  std::vector<std::uint32_t> touching;  // the pairs in contact, ascending
  // Each member of a team selects the contacts of its share of the tested pairs into `selected` at
  // its share's start (and, on a full pass, the near pairs into near_selected); member_* are their counts.
  std::vector<std::uint32_t> selected, near_selected;
  std::vector<std::size_t> member_contacts, member_near;
  std::vector<double> member_max_overlap;
  NearList near;
  PreviousContacts was;
  ContactSprings lent, lent_next;  // the lent springs: the previous call's, and this call's being written
  std::size_t count = 0;           // contacts in touching[0, count), last call (and in batch, unless chunked)
  ContactBatch batch;
  PackedPositions packed;  // the grains' positions for the one-thread loop's near test (select_near)
  PackedInputs inputs;     // the grains' velocities, spins, radii and mass terms for its gather (packed_inputs.hpp)
  PackedForces forces;     // the one-thread loop's sums (packed_forces.hpp); zero between calls when forces_zero
  bool forces_zero = false;
  // A team's shares of the near list and who sums which grain (split_forces.hpp), and each member's scratch.
  detail::SplitPlan split;
  std::vector<detail::MemberForces> member_forces;
  // The last call's sums left in the rows (add_pair_forces' keep_rows), the columns zero: the next
  // step's first pass takes them from there (sim/simulation.cpp), or whoever looks first unpacks them.
  bool forces_in_rows = false;
  // The step's own near_list_holds at the positions the next call sees, when the step took it (its
  // drift counts the grains beyond near skin / 2, sim/simulation.cpp): 1 holds, 0 stale, -1 not taken. The next
  // prepare_selection answers from it instead of passing over the positions again, and resets it.
  int near_holds = -1;
};

namespace detail {

// The selection of the pairs in contact, in three parts so a team can share the middle one:
//  - prepare_selection (one thread): tests either every candidate (a new pair list, or the near
//    list stale) or only the near list; returns which (true: every candidate, flagged in ws.touch
//    & kTouchFlag), and sizes every buffer so the members allocate nothing;
//  - select_share (member t of `members`): its share of the tested pairs; returns where its
//    contacts lie, ascending, in ws.selected;
//  - finish_selection (one thread): on a full pass, joins the members' near pairs into the near list.
// prepare_selection sizes the batch for batch_contacts contacts at most (the one-thread loop's chunks).
// select_contacts is the three for one thread, the contacts in ws.touching.
// A full pass's flags per candidate: bit 0 within R_i + R_j + near skin, bit 1 in contact.
inline constexpr std::uint8_t kNearFlag = 1, kTouchFlag = 2;
// Whether the near list was made from pl's list for these grains (on, and perhaps stale); and
// whether it holds every pair in contact at g's positions: that, and no grain has moved near skin / 2
// since (one pass over the positions).
bool near_list_of(const Grains& g, const PairList& pl, const ContactWorkspace& ws);
bool near_list_holds(const Grains& g, const PairList& pl, const ContactWorkspace& ws);
bool prepare_selection(const Grains& g, const PairList& pl, ContactWorkspace& ws, int members,
                       std::size_t batch_contacts = SIZE_MAX);
// With `packed` (the grains' positions packed: pack_positions), a full pass tests the candidates
// eight at a time where AVX-512 is built (flag_candidates); the same flags.
Range select_share(const Grains& g, const PairList& pl, ContactWorkspace& ws, bool full, int t, int members,
                   const PackedPosition* packed = nullptr);
void finish_selection(const Grains& g, const PairList& pl, ContactWorkspace& ws, bool full, int members);
// Whether the contact tests below run eight pairs at a time from packed positions (AVX-512 built:
// near_test.cpp); without, they take no packed positions and run the scalar tests.
bool vector_contact_tests();
// The near pairs [begin, end) in contact (begin a multiple of 8, end one or the list's end), tested at the grains'
// positions packed in p (pack_positions of g; unused, may be null, without vector tests): their near indices,
// ascending, from out[0], and their separations (x_i - x_j at the pair's image, |.|^2) in the batch's dx, dy, dz, rsq
// from 0; both hold end - begin + 8 (whole vectors are written past the last). Returns how many. For one thread after
// prepare_selection chose the near list; with AVX-512 eight pairs at a time (near_test.cpp).
std::size_t select_near(const Grains& g, const PackedPosition* p, NearList& nl, std::size_t begin, std::size_t end,
                        std::uint32_t* out, ContactBatch& batch);
// The same through the grains' columns, a pair at a time (flags, then compacted): what select_near
// must equal bit for bit, and what it runs without AVX-512.
std::size_t select_near_scalar(const Grains& g, NearList& nl, std::size_t begin, std::size_t end, std::uint32_t* out,
                               ContactBatch& batch);
// A full pass's flags of candidates [begin, end) of pl (begin a multiple of 8): kNear within
// R_i + R_j + near_skin, kTouch in contact, each byte either or both, as the scalar pass flags them
// (select_share without `packed`), from the packed positions eight at a time. Returns false, having
// done nothing, where AVX-512 is not built.
bool flag_candidates(const PackedPosition* p, const PairList& pl, double near_skin, std::size_t begin, std::size_t end,
                     std::uint8_t* flags);
std::size_t select_contacts(const Grains& g, const PairList& pl, ContactWorkspace& ws);

// Zeroes the springs of the pairs that stopped touching, member t's share: the previous call's
// contacts (ws.was) that are not in this call's (touching[0, m); both lists ascend). Disjoint from
// the pairs whose springs the law advances.
void reset_springs_share(PairList& pl, const ContactWorkspace& ws, std::size_t m, int t, int members);

// The open contacts' springs lent to the force loop (ws.lent: the previous call's contacts, ws.was,
// as near pairs; their springs zeroed in the pair list; pl.springs_lent set) and returned (written
// back; nothing to do when not lent). return_springs throws std::logic_error when the list changed
// while they were lent (they would be lost).
void lend_springs(PairList& pl, ContactWorkspace& ws);
void return_springs(PairList& pl, ContactWorkspace& ws);

}  // namespace detail
}  // namespace vibrochute
