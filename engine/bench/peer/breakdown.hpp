#pragma once
// The engine's step split into its parts, each timed alone on copies of one state, and the
// roofline bound of that step: its work counted from the source against this core's peak rates.
#include <cstddef>
#include <cstdint>

#include "scene/scene.hpp"
#include "sim/simulation.hpp"

namespace vibrochute::bench {

struct Breakdown {
  double step = 0, forces = 0, build = 0, rebuild_rate = 0, integrate = 0, observe = 0;  // us per step
  // `forces` is timed on a still state, whose near list stays valid: the step's near-list remakes
  // (a test of every candidate, near_rebuild_rate per step) fall in the rest.
  double near_rebuild_rate = 0;
  std::size_t candidates = 0, near = 0, contacts = 0;
};
Breakdown breakdown(const Simulation& start, const Scene& scene, std::int64_t steps);

struct Machine {
  double gflops = 0, gbytes_l2 = 0, gbytes_l3 = 0, gbytes_dram = 0;
};
Machine measure_machine();
// Two threads bouncing one cache line, ns a round trip (the best of three runs): what a team's
// barriers and every line one member reads from another's cache pay. It varies between jobs on this
// machine (where the host puts the two vCPUs), so a 2-thread speed-up is read against it.
double core_round_trip_ns();

struct Work {
  double flops = 0, bytes = 0;  // per step
  double batch_bytes = 0;       // per step, the contact batch's rows: a chunk's batch stays in L2
  double resident = 0;          // bytes the step touches: where they live sets the bandwidth of `bytes`
};
Work step_work(const Breakdown& b, std::size_t grains);

// The bound of a step (us) and what bounds it, on `m`: the bandwidth of the level the step's
// resident bytes fit in (L2 up to 512 KiB, an L3-sized triad up to 16 MiB, DRAM beyond).
struct Bound {
  double us = 0;
  const char* by = "";
};
Bound roofline_bound(const Work& w, const Machine& m);

}  // namespace vibrochute::bench
