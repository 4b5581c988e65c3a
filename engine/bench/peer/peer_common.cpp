#include "bench/peer/peer_common.hpp"

#include <malloc.h>
#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <regex>
#include <stdexcept>

#include "app/export_lammps.hpp"

namespace vibrochute::bench {

namespace fs = std::filesystem;

double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

double peak_rss_mib() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_maxrss) / 1024.0;  // ru_maxrss is in KiB on Linux
}

double current_rss_mib() {
  std::ifstream in("/proc/self/statm");
  long pages_total = 0, pages_resident = 0;
  in >> pages_total >> pages_resident;
  return static_cast<double>(pages_resident) * static_cast<double>(sysconf(_SC_PAGESIZE)) / (1024.0 * 1024.0);
}

double heap_bytes_in_use() {
  const struct mallinfo2 m = mallinfo2();
  return static_cast<double>(m.uordblks + m.hblkhd);
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]);
}

Spread spread(const std::vector<double>& v) {
  const auto [lo, hi] = std::minmax_element(v.begin(), v.end());
  return {median(v), *lo, *hi};
}

std::vector<Peer> find_peers(const std::string& lmp, const std::string& liggghts, int lammps_ranks) {
  auto on_path = [](const std::string& b) {
    return !b.empty() && std::system(("command -v '" + b + "' > /dev/null 2>&1").c_str()) == 0;
  };
  std::vector<Peer> peers;
  if (on_path(lmp))
    peers.push_back({"lammps", lmp, "state.in"});
  else
    std::printf("LAMMPS (%s) not found: skipped\n", lmp.c_str());
  // The same script decomposed in x and y (`processors * * 1`): what `run --engine lammps` uses.
  if (lammps_ranks > 1 && on_path(lmp) && on_path("mpirun"))
    peers.push_back({"lammps-" + std::to_string(lammps_ranks) + "r", lmp, "state.in", lammps_ranks});
  else if (lammps_ranks > 1)
    std::printf("LAMMPS on %d ranks: no mpirun or lmp: skipped\n", lammps_ranks);
  // LIGGGHTS 3.8: its own dialect of the same run (pair gran model hooke/stiffness), the same data
  // files; the same physics up to two small tangential departures (tests/lammps/README.md).
  if (on_path(liggghts))
    peers.push_back({"liggghts", liggghts, "state_liggghts.in"});
  else
    std::printf("LIGGGHTS (%s) not found: skipped\n", liggghts.c_str());
  return peers;
}

// LAMMPS prints a table ("Pair | min | avg | max | %varavg | %total"), LIGGGHTS 3.8 one line per
// section ("Pair  time (%) = 1.85 (74.9)", Modify counted in Other).
PeerTiming run_peer(const Peer& peer, const std::string& dir, const std::string& stem, std::int64_t steps) {
  const std::string log = stem + "." + peer.name + ".log";
  // Open MPI refuses root unless told (containers, CI machines run as root).
  const std::string mpi = peer.ranks > 1 ? "OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 mpirun -np " +
                                               std::to_string(peer.ranks) + " "
                                         : "";
  const std::string cmd = "cd '" + dir + "' && OMP_NUM_THREADS=1 " + mpi + "'" + peer.binary + "' -in " + peer.script +
                          " -var steps " + std::to_string(steps) + " -var dump_every 0 -var series_every " +
                          std::to_string(steps) + " -var out " + stem + "_" + peer.name + " -log " + log +
                          " -screen none > /dev/null 2>&1";
  if (std::system(cmd.c_str()) != 0) throw std::runtime_error(peer.name + " failed: see " + dir + "/" + log);
  std::ifstream in(dir + "/" + log);
  PeerTiming t;
  const std::regex loop(R"(Loop time of ([0-9.eE+-]+) on [0-9]+ procs for ([0-9]+) steps)");
  const std::regex row(R"(^(Pair|Neigh|Comm|Output|Modify|Other)\s*\|.*\|\s*([0-9.]+)\s*$)");
  const std::regex liggghts_row(R"(^(Pair|Neigh|Comm|Outpt|Other)\s+time \(%\) = \S+ \(([0-9.eE+-]+)\)\s*$)");
  std::string line;
  std::smatch m;
  while (std::getline(in, line)) {
    if (std::regex_search(line, m, loop)) t.loop_seconds = std::stod(m[1]);
    if (std::regex_search(line, m, row)) t.percent[m[1]] = std::stod(m[2]);
    if (std::regex_search(line, m, liggghts_row))
      t.percent[m[1] == "Outpt" ? "Output" : std::string(m[1])] = std::stod(m[2]);
  }
  if (t.loop_seconds <= 0) throw std::runtime_error(peer.name + ": no loop time in " + dir + "/" + log);
  return t;
}

Simulation peer_state(const Scene& scene, const std::string& dir, double settle, std::vector<Peer>& peers,
                      const std::string& label) {
  const std::string state = dir + "/state.h5";
  if (!fs::exists(state)) {
    std::printf("[%s] preparing the state: %g time units of flow from the scene's initial packing\n", label.c_str(),
                settle);
    std::fflush(stdout);
    fs::create_directories(dir);
    ExportLammpsRequest req;
    req.dir = dir;
    req.time = settle;
    req.save_state = state + ".partial";
    export_lammps(scene, req);
    fs::rename(state + ".partial", state);
  }
  // Every engine starts from the exported state with every spring at zero (data files hold none).
  Simulation start = state_from_run_file(scene, state);
  start.setup();
  // The peers' files, rewritten from the cached state each time: a cache made before a peer's
  // dialect existed gets it too (the round trip state file -> Simulation is exact).
  LammpsExportOptions o;
  o.source = state;
  const LammpsFiles files = write_lammps_export(start.grains(), start.physics(), start.steps(), dir, o);
  if (files.liggghts_input.empty() && std::erase_if(peers, [](const Peer& p) { return p.name == "liggghts"; }))
    std::printf("[%s] no LIGGGHTS script (%s): LIGGGHTS skipped\n", label.c_str(), files.liggghts_skipped.c_str());
  return start;
}

Spread Alternation::ratio(const std::string& name) const {
  const auto& own = ns.at("vibrochute");
  const auto& theirs = ns.at(name);
  std::vector<double> r;
  for (std::size_t k = 0; k < own.size(); ++k) r.push_back(theirs[k] / own[k]);
  return spread(r);
}

Alternation alternate(const Simulation& start, const std::vector<Peer>& peers, const std::string& dir,
                      std::int64_t steps, int reps, const std::vector<EngineRun>& variants) {
  Alternation a;
  const double work = static_cast<double>(steps) * static_cast<double>(start.grains().size());
  std::vector<EngineRun> engines{{"vibrochute", &start}};
  engines.insert(engines.end(), variants.begin(), variants.end());
  for (int r = 0; r < reps; ++r) {
    for (const EngineRun& e : engines) {
      Simulation s = *e.start;
      const auto t0 = Clock::now();
      s.run(steps);
      a.ns[e.name].push_back(1e9 * seconds_since(t0) / work);
    }
    for (const auto& p : peers) {
      a.last[p.name] = run_peer(p, dir, "state", steps);
      a.ns[p.name].push_back(1e9 * a.last[p.name].loop_seconds / work);
    }
  }
  return a;
}

}  // namespace vibrochute::bench
