#pragma once
// Verlet list with skin, built from columns of cells in x-y (periodic) with grains sorted by z in
// each column: the z extent is never assumed, so a grain thrown 100 d high costs nothing and is
// never lost. Rebuilt when any grain has moved more than skin/2 since the last build (HOOMD's rule).
#include <cstddef>
#include <vector>

#include "core/box.hpp"
#include "core/grains.hpp"
#include "neighbor/pair_list.hpp"

namespace vibrochute {

class NeighborList {
 public:
  // `reach` is the largest contact distance r_i + r_j of any pair.
  NeighborList(const Box& box, double reach, double skin);

  bool needs_rebuild(const Grains& g) const;
  // Wraps positions into the box, rebuilds the pairs, carries every open contact's spring over
  // (checkpoints go through ids, below). With `renumber` (run.reorder = "cells") the grains are first
  // renumbered in (column, z) order, flowing grains before base grains, so that memory follows
  // space and a big scene's force loop reads neighbours' data from nearby addresses; returns
  // whether it renumbered them (the caller's per-slot data must follow: Simulation does).
  bool build(Grains& g, bool renumber = false);

  // Open contacts by grain id (a < b, spring of a relative to b): to checkpoint and restore them.
  struct OpenContact {
    std::int64_t a, b;
    double hx, hy, hz;
  };
  std::vector<OpenContact> open_contacts(const Grains& g) const;
  // After build(): sets the springs of listed pairs from saved open contacts; throws if one is not listed.
  void restore_contacts(const Grains& g, const std::vector<OpenContact>& contacts);

  // The positions of the last build, the rebuild test's reference. Checkpoints keep them: a run
  // resumed at any step then rebuilds (and wraps) on the uninterrupted run's schedule.
  const Column& reference_x() const { return x0_; }
  const Column& reference_y() const { return y0_; }
  const Column& reference_z() const { return z0_; }
  // The list as its last build made it from those positions, and them as the reference; the grains
  // stay where they are (not wrapped). Springs start at zero (restore_contacts sets them).
  void rebuild_from_reference(Grains& g, const std::vector<double>& x0, const std::vector<double>& y0,
                              const std::vector<double>& z0);

  PairList& pairs() { return pairs_; }
  const PairList& pairs() const { return pairs_; }
  std::size_t builds() const { return builds_; }
  void set_builds(std::size_t n) { builds_ = n; }  // restarts: the count continues, not the list
  double skin() const { return skin_; }

 private:
  bool renumber_in_column_order(Grains& g);

  Box box_;
  double reach_, skin_;
  int nx_, ny_;
  PairList pairs_, old_;
  Column x0_, y0_, z0_;
  std::vector<std::uint32_t> order_;  // grains sorted by (column, z)
  std::vector<std::uint32_t> start_;  // column c holds order_[start_[c] .. start_[c+1])
  std::vector<double> zsorted_;
  std::vector<double> sorted_x_, sorted_y_, sorted_r_;  // x, y, radius in (column, z) order
  std::vector<int> column_;                             // column of each grain
  std::vector<std::uint32_t> fill_;                     // counting-sort cursor per column
  std::vector<std::uint32_t> from_, to_;                // renumbering: new slot -> old slot, old slot -> new
  struct Open {  // an open contact in the new numbering (a < b, spring of a relative to b)
    std::uint32_t a, b;
    double hx, hy, hz;
  };
  std::vector<Open> open_;
  std::vector<int> column_scratch_;
  Column permute_scratch_;
  std::vector<std::int64_t> permute_id_scratch_;
  // The pairs as the half-stencil scan finds them (i << 32 | j, the shift added to x_i - x_j), then
  // sorted by two counting passes (count_) through by_i_ and back.
  struct Found {
    std::uint64_t key;
    double sx, sy;
  };
  std::vector<Found> found_, by_i_;
  std::vector<std::uint32_t> count_;
  std::size_t builds_ = 0;
};

// Every pair (i < j, not both base) closer than r_i + r_j + skin, by testing all pairs: the oracle.
PairList brute_force_pairs(const Grains& g, const Box& box, double skin);

}  // namespace vibrochute
