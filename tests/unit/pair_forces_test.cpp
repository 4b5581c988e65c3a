// The production force loop (selection, batched law, ordered accumulation, incremental spring
// reset) equals the one-pass reference loop bit for bit, over many calls in which contacts open,
// close and the list is rebuilt, with the energy ledger's parts kept or not (they change no bit of a
// force, and both loops hand the ledger the same powers); and it sees a planted change of the law.
#include "contact/pair_forces.hpp"

#include <gtest/gtest.h>

#include <cstring>
#include <span>

#include "contact/contact_power.hpp"
#include "core/rng.hpp"
#include "core/team.hpp"
#include "neighbor/neighbor_list.hpp"
#include "sim/simulation.hpp"

using namespace vibrochute;

namespace {
// The paper's contact constants: the default scene's (physics_from_scene).
ContactParams paper_contact() { return physics_from_scene(Scene{}).contact; }

// A dense random packing with overlaps, random velocities and spins, some base grains.
Grains dense_grains(std::uint64_t seed) {
  Rng rng(seed);
  const Box box{6, 6};
  Grains g;
  const std::size_t n = 260, n_base = 40;
  for (std::size_t k = 0; k < n + n_base; ++k) {
    const double z = k < n ? rng.uniform(0.5, 6.0) : rng.uniform(-0.5, 0.5);
    const std::size_t s = g.add(rng.uniform(0, box.length), rng.uniform(0, box.width), z, rng.uniform(0.45, 0.55), 1.0,
                                static_cast<std::int64_t>(k));
    g.vx[s] = rng.uniform(-1, 1), g.vy[s] = rng.uniform(-1, 1), g.vz[s] = rng.uniform(-1, 1);
    g.wx[s] = rng.uniform(-3, 3), g.wy[s] = rng.uniform(-3, 3), g.wz[s] = rng.uniform(-3, 3);
  }
  g.n_flowing = n;
  for (std::size_t k = 0; k < g.size(); ++k) {
    g.mass[k] = g.radius[k] * g.radius[k] * g.radius[k] * 8.0;
    g.pair_inv_mass[k] = k < n ? 1.0 / g.mass[k] : 0.0;
  }
  return g;
}

// dense_grains(seed) with its neighbour list built and a fresh workspace.
struct DenseScene {
  Grains g;
  NeighborList nl{Box{6, 6}, 1.1, 0.2};
  ContactWorkspace ws;
  explicit DenseScene(std::uint64_t seed) : g(dense_grains(seed)) { nl.build(g); }
};

bool same_bits(std::span<const double> a, std::span<const double> b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0;
}

template <class Normal, class Tangential>
void expect_identical_over_steps(std::uint64_t seed, const ContactParams& c, std::size_t* contacts_seen) {
  const Box box{6, 6};
  Grains g = dense_grains(seed);
  NeighborList nl(box, 1.1, 0.2);
  nl.build(g);
  PairList ref = nl.pairs(), ref_ledger = nl.pairs(), prod_ledger = nl.pairs();
  ContactWorkspace ws, ws_ledger, record;
  ws.near.skin = ws_ledger.near.skin = 0.1;  // grains move ~0.017 a call: a wider near list than the default's
  Rng rng(seed + 100);
  std::size_t most_near = 0, most_contacts = 0;
  for (int step = 0; step < 60; ++step) {
    Grains a = g, b = g, al = g, bl = g;
    for (Grains* x : {&a, &b, &al, &bl}) x->zero_forces();
    const bool update = step % 7 != 0;
    const ContactStats sr = add_pair_forces_reference<Normal, Tangential>(a, ref, c, 5e-5, update);
    const ContactStats sp = add_pair_forces<Normal, Tangential>(b, nl.pairs(), c, 5e-5, update, ws);
    // The same two loops keeping the energy ledger's parts of the forces.
    const ContactStats srl =
        add_pair_forces_reference<Normal, Tangential, true>(al, ref_ledger, c, 5e-5, update, &record);
    const ContactStats spl = add_pair_forces<Normal, Tangential, true>(bl, prod_ledger, c, 5e-5, update, ws_ledger);
    ASSERT_EQ(sr.contacts, sp.contacts) << "step " << step;
    ASSERT_EQ(sr.max_overlap, sp.max_overlap) << "step " << step;
    ASSERT_EQ(sr.contacts, srl.contacts);
    ASSERT_EQ(sr.contacts, spl.contacts);
    for (auto m : {&Grains::fx, &Grains::fy, &Grains::fz, &Grains::tx, &Grains::ty, &Grains::tz}) {
      ASSERT_TRUE(same_bits(a.*m, b.*m)) << "forces or torques differ at step " << step;
      ASSERT_TRUE(same_bits(a.*m, al.*m)) << "the ledger changed the reference's forces at step " << step;
      ASSERT_TRUE(same_bits(a.*m, bl.*m)) << "the ledger changed the production forces at step " << step;
    }
    // The one-thread loop keeps the open contacts' springs (lent): home first, as the simulation
    // does before anyone reads them (half of the calls, so the loop also runs lent across calls).
    if (step % 2 == 0) detail::return_springs(nl.pairs(), ws), detail::return_springs(prod_ledger, ws_ledger);
    for (auto m : {&PairList::hx, &PairList::hy, &PairList::hz}) {
      if (!nl.pairs().springs_lent) {
        ASSERT_TRUE(same_bits(ref.*m, nl.pairs().*m)) << "springs differ at step " << step;
      }
      if (!prod_ledger.springs_lent) {
        ASSERT_TRUE(same_bits(ref.*m, prod_ledger.*m)) << "springs differ with the ledger at step " << step;
      }
      ASSERT_TRUE(same_bits(ref.*m, ref_ledger.*m)) << "step " << step;
    }
    // Both loops hand the ledger the same contacts and parts: the powers agree bit for bit.
    const ContactPower pr = contact_power<Tangential>(a, record), pp = contact_power<Tangential>(a, ws_ledger);
    ASSERT_EQ(std::memcmp(&pr, &pp, sizeof pr), 0) << "ledger powers differ at step " << step;
    *contacts_seen += sp.contacts;
    most_near = std::max(most_near, ws.near.pairs.size()), most_contacts = std::max(most_contacts, sp.contacts);
    // Move every flowing grain so contacts open and close; rebuild now and then.
    for (std::size_t k = 0; k < g.n_flowing; ++k) {
      g.x[k] += rng.uniform(-0.01, 0.01);
      g.y[k] += rng.uniform(-0.01, 0.01);
      g.z[k] += rng.uniform(-0.01, 0.01);
    }
    if (nl.needs_rebuild(g) || step % 20 == 19) {
      detail::return_springs(nl.pairs(), ws), detail::return_springs(prod_ledger, ws_ledger);
      for (const PairList* p : {&nl.pairs(), &prod_ledger})
        ASSERT_TRUE(same_bits(ref.hx, p->hx) && same_bits(ref.hy, p->hy) && same_bits(ref.hz, p->hz))
            << "springs differ at step " << step;
      nl.pairs() = ref;  // the rebuild carries the springs, identical in every list
      nl.build(g);
      ref = ref_ledger = prod_ledger = nl.pairs();
    }
  }
  // Grains move ~0.017 a step: the near list (skin 0.1) was remade every few calls, and used between.
  EXPECT_GT(ws.near.builds, 5u);
  EXPECT_LT(ws.near.builds, 45u);
  // The one-thread loop works in chunks (of near pairs, or of contacts on a full pass): both cross a
  // chunk's end here.
  EXPECT_GT(most_near, detail::kChunk);
  EXPECT_GT(most_contacts, detail::kChunk);
}

}  // namespace

TEST(PairForces, ProductionEqualsReferenceBitForBitWithFriction) {
  std::size_t contacts = 0;
  for (std::uint64_t seed = 1; seed <= 4; ++seed)
    expect_identical_over_steps<HookeNormal, HistoryTangential>(seed, paper_contact(), &contacts);
  EXPECT_GT(contacts, 1000u);
}

TEST(PairForces, ProductionEqualsReferenceWithTangentialDampingAndHertz) {
  ContactParams c = paper_contact();
  c.gamma_t = 25;
  c.mu = 0.2;  // more sliding contacts
  std::size_t contacts = 0;
  expect_identical_over_steps<HookeNormal, HistoryTangential>(7, c, &contacts);
  expect_identical_over_steps<HertzNormal, HistoryTangential>(8, c, &contacts);
  expect_identical_over_steps<HookeNormal, NoTangential>(9, c, &contacts);
  EXPECT_GT(contacts, 500u);
}

TEST(PairForces, APlantedChangeOfTheLawIsSeen) {
  // The comparison is sharp: a relative change of 1e-12 in kn changes the forces' bits.
  const Box box{6, 6};
  Grains a = dense_grains(3), b = a;
  NeighborList na(box, 1.1, 0.2), nb(box, 1.1, 0.2);
  na.build(a);
  nb.build(b);
  ContactParams c = paper_contact(), c2 = c;
  c2.kn *= 1 + 1e-12;
  ContactWorkspace ws;
  a.zero_forces();
  b.zero_forces();
  add_pair_forces_reference<HookeNormal, HistoryTangential>(a, na.pairs(), c, 5e-5, true);
  add_pair_forces<HookeNormal, HistoryTangential>(b, nb.pairs(), c2, 5e-5, true, ws);
  EXPECT_FALSE(same_bits(a.fz, b.fz));
}

TEST(PairForces, SpringOfAPairThatStopsTouchingIsReset) {
  const Box box{6, 6};
  Grains g;
  g.add(3.0, 3.0, 3.0, 0.5, 1.0, 0);
  g.add(3.0, 3.0, 3.99, 0.5, 1.0, 1);
  g.n_flowing = 2;
  for (std::size_t k = 0; k < 2; ++k) g.pair_inv_mass[k] = 1.0;
  g.vx[0] = 1.0;  // sliding past each other: the spring grows
  NeighborList nl(box, 1.0, 0.3);
  nl.build(g);
  ContactWorkspace ws;
  add_pair_forces<HookeNormal, HistoryTangential>(g, nl.pairs(), paper_contact(), 5e-5, true, ws);
  ASSERT_NE(nl.pairs().hx[0], 0.0);
  g.z[1] = 4.1;  // apart, same list
  add_pair_forces<HookeNormal, HistoryTangential>(g, nl.pairs(), paper_contact(), 5e-5, true, ws);
  EXPECT_EQ(nl.pairs().hx[0], 0.0);
  EXPECT_EQ(nl.pairs().hy[0], 0.0);
  EXPECT_EQ(nl.pairs().hz[0], 0.0);
}

namespace {

// The planted fault: accumulate_owned with its two loops swapped. A member adds its grains' own
// contacts first and the j sides of the earlier members' contacts after them, so a grain that is
// the j side of a contact with a lower i sums its forces in another order than the reference. One
// member (the whole range) has no earlier contacts: the fault shows only when the grains are shared.
template <class Tangential>
void accumulate_owned_reordered(Grains& g, const PairList& pl, const std::uint32_t* touching, std::size_t m,
                                const ContactBatch& b, std::size_t g0, std::size_t g1) {
  std::size_t k0 = 0, k1 = m;
  while (k0 < m && pl.i[touching[k0]] < g0) ++k0;
  k1 = k0;
  while (k1 < m && pl.i[touching[k1]] < g1) ++k1;
  for (std::size_t k = k0; k < k1; ++k) {
    const std::uint32_t p = touching[k], i = pl.i[p], j = pl.j[p];
    detail::accumulate_side<Tangential, true>(g, i, b.fx[k], b.fy[k], b.fz[k], b.lx[k], b.ly[k], b.lz[k]);
    if (j < g1) detail::accumulate_side<Tangential, false>(g, j, b.fx[k], b.fy[k], b.fz[k], b.lx[k], b.ly[k], b.lz[k]);
  }
  for (std::size_t k = 0; k < k0; ++k) {
    const std::uint32_t j = pl.j[touching[k]];
    if (j >= g0 && j < g1)
      detail::accumulate_side<Tangential, false>(g, j, b.fx[k], b.fy[k], b.fz[k], b.lx[k], b.ly[k], b.lz[k]);
  }
}

bool same_forces(const Grains& a, const Grains& b) {
  for (auto m : {&Grains::fx, &Grains::fy, &Grains::fz, &Grains::tx, &Grains::ty, &Grains::tz})
    if (!same_bits(a.*m, b.*m)) return false;
  return true;
}

}  // namespace

// What the Threads tests rest on (tests/physics/threads_test.cpp): the owned accumulation, split
// between 2, 3 or 5 members as add_pair_forces splits it, gives every grain the one-member bits;
// and the bit comparison they make sees a planted reordering of it (the loops swapped).
TEST(PairForces, OwnedAccumulationSplitEqualsOneMemberAndAPlantedReorderingIsCaught) {
  DenseScene scene(5);
  Grains& g = scene.g;
  NeighborList& nl = scene.nl;
  ContactWorkspace& ws = scene.ws;
  Grains one = g;
  one.zero_forces();
  // With the ledger the batch keeps every contact (on one thread without it, only the last chunk).
  add_pair_forces<HookeNormal, HistoryTangential, true>(one, nl.pairs(), paper_contact(), 5e-5, true, ws);
  ASSERT_GT(ws.count, 500u);
  for (int members : {2, 3, 5}) {
    Grains split = g, reordered = g;
    split.zero_forces();
    reordered.zero_forces();
    for (int t = 0; t < members; ++t) {
      const Range r = share(g.size(), t, members);
      detail::accumulate_owned<HistoryTangential>(split, ws.count, ws.batch, r.begin, r.end);
      accumulate_owned_reordered<HistoryTangential>(reordered, nl.pairs(), ws.touching.data(), ws.count, ws.batch,
                                                    r.begin, r.end);
    }
    EXPECT_TRUE(same_forces(one, split)) << members << " members: the owned accumulation changed a grain's sum";
    EXPECT_FALSE(same_forces(one, reordered)) << members << " members: the reordering went unseen";
  }
  // One member: the swapped loops are the same order (no earlier contacts), so nothing to see.
  Grains whole = g;
  whole.zero_forces();
  accumulate_owned_reordered<HistoryTangential>(whole, nl.pairs(), ws.touching.data(), ws.count, ws.batch, 0, g.size());
  EXPECT_TRUE(same_forces(one, whole));
}

// On the near list the one-thread loop keeps the contacts' springs itself (lent): the pair list says
// so, and what would read or rebuild its springs refuses until they are home.
TEST(PairForces, LentSpringsMustComeHomeBeforeTheListIsRebuiltOrRead) {
  DenseScene scene(5);
  Grains& g = scene.g;
  NeighborList& nl = scene.nl;
  ContactWorkspace& ws = scene.ws;
  for (int call = 0; call < 2; ++call) {  // a full pass makes the near list; the next call uses it
    g.zero_forces();
    add_pair_forces<HookeNormal, HistoryTangential>(g, nl.pairs(), paper_contact(), 5e-5, true, ws);
  }
  ASSERT_TRUE(nl.pairs().springs_lent);
  EXPECT_THROW(nl.build(g), std::logic_error);
  EXPECT_THROW((void)nl.open_contacts(g), std::logic_error);
  detail::return_springs(nl.pairs(), ws);
  EXPECT_FALSE(nl.pairs().springs_lent);
  EXPECT_FALSE(nl.open_contacts(g).empty());
  EXPECT_NO_THROW(nl.build(g));
}
