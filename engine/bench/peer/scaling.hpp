#pragma once
// The scaling table of `make bench`: the paper's scene widened to tiles x tiles copies of its
// 10 d x 10 d cell (base.tiles repeats its base; N = 1000 tiles^2 grains at the paper's depth), so
// every row has the same flow per grain and a per-grain cost that grows is the code's, not the
// physics'. The engine (its slots renumbered in cell order at each rebuild, run.reorder = "cells",
// as a big scene should run), the engine in creation order (the paper's runs) and the peers in
// alternation on each row's state; memory per grain; the roofline bound at each N.
#include <string>
#include <vector>

#include "bench/peer/peer_common.hpp"

namespace vibrochute::bench {

struct ScalingOptions {
  std::vector<int> tiles{1, 3, 8};  // N = 1000, 9000, 64000
  double particle_steps = 1e8;      // per timed run: steps = particle_steps / N, at least min_steps
  std::int64_t min_steps = 1000;
  int reps = 3;
  double settle = 20;
  std::vector<std::string> sets{"gravity.angle=26"};  // over the paper's scene
};

// Prints the table; appends one line per row to `summary`.
void scaling_table(const std::string& source, const std::string& dir, const std::vector<Peer>& peers,
                   const ScalingOptions& o, std::vector<std::string>& summary);

}  // namespace vibrochute::bench
