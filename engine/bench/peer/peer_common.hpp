#pragma once
// What the peer bench's tables share: timing helpers, the LAMMPS-family peers and their runs, the
// state every engine starts from, and the engine and peers timed in alternation on it.
#include <chrono>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "scene/scene.hpp"
#include "sim/simulation.hpp"

namespace vibrochute::bench {

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t0);

// Keeps a value alive so a timed loop is not optimised away.
template <class T>
void benchmark_keep(const T& v) {
  asm volatile("" : : "g"(&v) : "memory");
}

double peak_rss_mib();
double current_rss_mib();
double heap_bytes_in_use();  // glibc's mallinfo2: the small-block arena's and the mmapped blocks' bytes
double median(std::vector<double> v);

struct Spread {
  double median = 0, lo = 0, hi = 0;
};
Spread spread(const std::vector<double>& v);

// A LAMMPS-family peer: its binary and the exported script it runs (io/lammps_export.hpp), which
// reads the shared <stem>.data and <stem>.mass.
struct Peer {
  std::string name, binary, script;
  int ranks = 1;  // > 1: under `mpirun -np ranks` (wall time: ns per particle-step of the whole job)
};

// The peers found on PATH (lmp, liggghts; an empty name skips one), saying which are skipped; with
// lammps_ranks > 1 and mpirun on PATH, LAMMPS once more on that many MPI ranks ("lammps-<n>r").
std::vector<Peer> find_peers(const std::string& lmp, const std::string& liggghts, int lammps_ranks = 0);

// One run's "Loop time" in seconds and its own timing breakdown (section -> % of total).
struct PeerTiming {
  double loop_seconds = 0;
  std::map<std::string, double> percent;
};
PeerTiming run_peer(const Peer& peer, const std::string& dir, const std::string& stem, std::int64_t steps);

// The state of `scene` after `settle` time units of flow from its initial packing, exported into
// `dir` (cached there as state.h5), set up with every spring at zero as the peers start; the peers'
// files rewritten from it. A peer without a script for this scene is dropped, saying why.
Simulation peer_state(const Scene& scene, const std::string& dir, double settle, std::vector<Peer>& peers,
                      const std::string& label);

// ns per particle-step of the engine ("vibrochute"), of its variants and of each peer, `reps`
// times in alternation.
struct Alternation {
  std::map<std::string, std::vector<double>> ns;
  std::map<std::string, PeerTiming> last;  // each peer's last run
  // name / vibrochute, repetition by repetition
  Spread ratio(const std::string& name) const;
};
struct EngineRun {
  std::string name;
  const Simulation* start;
};
Alternation alternate(const Simulation& start, const std::vector<Peer>& peers, const std::string& dir,
                      std::int64_t steps, int reps, const std::vector<EngineRun>& variants = {});

}  // namespace vibrochute::bench
