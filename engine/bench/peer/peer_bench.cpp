// `vibrochute_peer_bench` (make bench): the engine against LAMMPS and LIGGGHTS on the identical
// state of the paper's scene, in alternation in one job, one thread each; the engine's own
// breakdown, a roofline estimate, and memory. Prints ratios, not lone times.
#include <sys/resource.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <numeric>
#include <regex>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "app/export_lammps.hpp"
#include "contact/pair_forces.hpp"
#include "integrate/velocity_verlet.hpp"
#include "observe/depth_profile.hpp"
#include "observe/guards.hpp"
#include "observe/time_series.hpp"
#include "scene/scene.hpp"

using namespace vibrochute;
namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

namespace {

// Keeps a value alive so the timed loop is not optimised away.
template <class T>
void benchmark_keep(const T& v) {
  asm volatile("" : : "g"(&v) : "memory");
}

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

// A LAMMPS-family peer: its binary and the exported script it runs (io/lammps_export.hpp), which
// reads the shared <stem>.data and <stem>.mass.
struct Peer {
  std::string name, binary, script;
};

// One run of a LAMMPS-family binary on its exported script; returns its "Loop time" in seconds and
// its own timing breakdown (section -> % of total). LAMMPS prints a table ("Pair | min | avg | max |
// %varavg | %total"), LIGGGHTS 3.8 one line per section ("Pair  time (%) = 1.85 (74.9)", Modify
// counted in Other).
struct PeerTiming {
  double loop_seconds = 0;
  std::map<std::string, double> percent;
};

PeerTiming run_peer(const Peer& peer, const std::string& dir, const std::string& stem, std::int64_t steps) {
  const std::string log = stem + "." + peer.name + ".log";
  const std::string cmd = "cd '" + dir + "' && OMP_NUM_THREADS=1 '" + peer.binary + "' -in " + peer.script +
                          " -var steps " + std::to_string(steps) + " -var dump_every 0 -var series_every " +
                          std::to_string(steps) + " -var out " + stem + "_" + peer.name + " -log " + log +
                          " -screen none > /dev/null 2>&1";
  if (std::system(cmd.c_str()) != 0) throw std::runtime_error(peer.name + " failed: see " + dir + "/" + log);
  std::ifstream in(dir + "/" + log);
  PeerTiming t;
  const std::regex loop(R"(Loop time of ([0-9.eE+-]+) on 1 procs for ([0-9]+) steps)");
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

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]);
}

// The engine's step split into its parts, each timed alone on copies of the same state.
struct Breakdown {
  double step = 0, forces = 0, build = 0, rebuild_rate = 0, integrate = 0, observe = 0;  // us per step
  std::size_t candidates = 0, contacts = 0;
};

// One case on two threads (Simulation::set_threads) against one thread, and two cases side by
// side, one thread each (what a campaign does with two cores), in alternation.
struct ThreadsResult {
  std::vector<double> one, two_threads, side_by_side;  // ns per particle-step of one case, per rep
};

ThreadsResult compare_threads(const Simulation& start, std::int64_t steps, int reps) {
  ThreadsResult r;
  const double work = static_cast<double>(steps) * static_cast<double>(start.grains().size());
  for (int rep = 0; rep < reps; ++rep) {
    for (int threads : {1, 2}) {
      Simulation s = start;
      s.set_threads(threads);
      const auto t0 = Clock::now();
      s.run(steps);
      (threads == 1 ? r.one : r.two_threads).push_back(1e9 * seconds_since(t0) / work);
    }
    Simulation a = start, b = start;
    const auto t0 = Clock::now();
    std::thread other([&] { b.run(steps); });
    a.run(steps);
    other.join();
    r.side_by_side.push_back(1e9 * seconds_since(t0) / work);  // per case: both finished in this time
  }
  return r;
}

Breakdown breakdown(const Simulation& start, const Scene& scene, std::int64_t steps) {
  Breakdown b;
  {
    Simulation s = start;
    const auto builds0 = s.neighbors().builds();
    const auto t0 = Clock::now();
    s.run(steps);
    b.step = 1e6 * seconds_since(t0) / static_cast<double>(steps);
    b.rebuild_rate = static_cast<double>(s.neighbors().builds() - builds0) / static_cast<double>(steps);
    b.candidates = s.neighbors().pairs().size();
    b.contacts = s.stats().contacts;
  }
  {
    Simulation s = start;
    const auto t0 = Clock::now();
    for (std::int64_t k = 0; k < steps; ++k) s.compute_forces(true);
    b.forces = 1e6 * seconds_since(t0) / static_cast<double>(steps);
  }
  {
    Simulation s = start;
    const std::int64_t n = std::max<std::int64_t>(20, steps / 500);
    const auto t0 = Clock::now();
    for (std::int64_t k = 0; k < n; ++k) s.neighbors().build(s.grains());
    b.build = 1e6 * seconds_since(t0) / static_cast<double>(n);
  }
  {
    Simulation s = start;
    Grains& g = s.grains();
    const IntegrationFactors f(g, scene.run.dt);
    const auto t0 = Clock::now();
    for (std::int64_t k = 0; k < steps; ++k) {
      initial_integrate<true>(g, f, scene.run.dt);
      final_integrate<true>(g, f);
      benchmark_keep(g.x[0]);
    }
    b.integrate = 1e6 * seconds_since(t0) / static_cast<double>(steps);
  }
  {
    // What a run observes, at the paper's rates: a time-series row every run.timeseries_interval,
    // a profile snapshot every sampling.interval_steps, the guards every guard.check_interval.
    Simulation s = start;
    TimeSeries series;
    ProfileSamples samples;
    samples.bins = DepthBins(0.0, scene.sampling.bin_width, scene.sampling.z_top);
    samples.area = scene.box.length * scene.box.width;
    Guards guards(guard_limits(scene));
    const int n = 200;
    const auto t0 = Clock::now();
    for (int k = 0; k < n; ++k) series.record(s.time(), s.grains(), s.stats(), 0.0, 0);
    const double ts = seconds_since(t0) / n;
    const auto t1 = Clock::now();
    for (int k = 0; k < n; ++k) samples.record(s.grains(), s.time(), s.steps(), 0, 0.0, 0.0);
    const double snap = seconds_since(t1) / n;
    const auto t2 = Clock::now();
    Grains last_good;
    for (int k = 0; k < n; ++k) {
      benchmark_keep(guards.check(s).has_value());
      last_good = s.grains();
    }
    const double guard = seconds_since(t2) / n;
    const double ts_every = scene.run.timeseries_interval / scene.run.dt;
    b.observe = 1e6 * (ts / ts_every + snap / static_cast<double>(scene.sampling.interval_steps) +
                       guard / static_cast<double>(scene.guard.check_interval));
  }
  return b;
}

// Roofline: the work of one step counted from the source (flops and bytes per candidate pair, per
// contact, per grain), against this core's measured peak rates.
struct Machine {
  double gflops = 0, gbytes_l2 = 0, gbytes_dram = 0;
};

Machine measure_machine() {
  Machine m;
  {  // 64 independent multiply-add chains (no FMA contraction) the compiler keeps in vector registers
    double acc[64];
    for (int l = 0; l < 64; ++l) acc[l] = 1.0 + 1e-3 * l;
    const long reps = 2000000;
    const auto t0 = Clock::now();
    for (long r = 0; r < reps; ++r)
      for (int l = 0; l < 64; ++l) acc[l] = acc[l] * 0.9999999 + 1e-7;
    benchmark_keep(acc);
    m.gflops = 2.0 * static_cast<double>(reps) * 64 / seconds_since(t0) / 1e9;
  }
  auto triad = [](std::size_t n, int reps) {  // a = b + s a: each pass depends on the last
    std::vector<double> a(n, 1.0), b(n, 2.0);
    const auto t0 = Clock::now();
    for (int r = 0; r < reps; ++r) {
      double* __restrict pa = a.data();
      const double* __restrict pb = b.data();
      for (std::size_t i = 0; i < n; ++i) pa[i] = pb[i] + 0.5 * pa[i];
      benchmark_keep(a[r % n]);
    }
    return 24.0 * static_cast<double>(n) * reps / seconds_since(t0) / 1e9;
  };
  m.gbytes_l2 = triad(16384, 20000);   // 256 KiB: the size of one step's working set
  m.gbytes_dram = triad(1 << 24, 10);  // 256 MiB
  return m;
}

struct Work {
  double flops = 0, bytes = 0;
};

Work step_work(const Breakdown& b, std::size_t grains) {
  // Selection: 2 indices, 2 shifts, 8 doubles of positions and radii, 1 flag; ~12 flops.
  // Law: gather ~27 loads + 17 stores, law ~120 flops (divisions and roots counted once), scatter
  // ~40 memory operations. Per grain: integration (2 kicks x 6 + drift 3 components) ~ 40 loads and
  // stores, ~30 flops; rebuild check 6 loads, 9 flops.
  const double c = static_cast<double>(b.candidates), m = static_cast<double>(b.contacts),
               n = static_cast<double>(grains);
  Work w;
  w.flops = 12 * c + 120 * m + 39 * n;
  w.bytes = (8 + 16 + 64 + 1) * c + 84 * 8 * m + 46 * 8 * n;
  return w;
}

struct SceneCase {
  std::string name;
  std::vector<std::string> sets;
};

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "vibrochute against LAMMPS and LIGGGHTS on the identical state of the paper's scene, "
      "in alternation, one thread each; the engine's breakdown, a roofline estimate, memory"};
  std::int64_t steps = 20000, long_steps = 1000000;
  int reps = 3;
  double settle = 20;
  std::string dir = "build/bench/peer", source = VIBROCHUTE_SOURCE_DIR;
  std::string lmp = "lmp", liggghts = "liggghts";
  app.add_option("--steps", steps, "time steps per timed run of each engine")->capture_default_str();
  app.add_option("--reps", reps, "alternating repetitions per scene")->capture_default_str();
  app.add_option("--settle", settle, "time units of flow before the state is taken (cached)")->capture_default_str();
  app.add_option("--long-steps", long_steps, "steps of the memory-growth run (0: skip)")->capture_default_str();
  app.add_option("--dir", dir, "work directory (states and peer logs)")->capture_default_str();
  app.add_option("--lmp", lmp, "LAMMPS binary ('' to skip)")->capture_default_str();
  app.add_option("--liggghts", liggghts, "LIGGGHTS binary ('' to skip)")->capture_default_str();
  CLI11_PARSE(app, argc, argv);

  auto on_path = [](const std::string& b) {
    return !b.empty() && std::system(("command -v '" + b + "' > /dev/null 2>&1").c_str()) == 0;
  };
  std::vector<Peer> peers;
  if (on_path(lmp))
    peers.push_back({"lammps", lmp, "state.in"});
  else
    std::printf("LAMMPS (%s) not found: skipped\n", lmp.c_str());
  // LIGGGHTS 3.8: its own dialect of the same run (pair gran model hooke/stiffness), the same data
  // files; the same physics up to two small tangential departures (tests/lammps/README.md).
  if (on_path(liggghts))
    peers.push_back({"liggghts", liggghts, "state_liggghts.in"});
  else
    std::printf("LIGGGHTS (%s) not found: skipped\n", liggghts.c_str());

  const std::vector<SceneCase> cases = {
      {"fixed", {"gravity.angle=26"}},
      {"vibrated", {"gravity.angle=26", "vibration.amplitude=0.5", "vibration.frequency=5"}},
  };
  std::printf("%d alternating repetitions of %lld steps per engine and scene, 1 thread each\n\n", reps,
              static_cast<long long>(steps));
  std::vector<std::string> summary;
  Breakdown fixed_breakdown;
  std::size_t fixed_grains = 0;
  for (const auto& sc : cases) {
    const Scene scene = load_scene(source + "/campaigns/scenes/paper.toml", sc.sets);
    const std::string sdir = dir + "/" + sc.name;
    const std::string state = sdir + "/state.h5";
    if (!fs::exists(state)) {
      std::printf("[%s] preparing the state: %g time units of flow from the scene's initial packing\n", sc.name.c_str(),
                  settle);
      std::fflush(stdout);
      fs::create_directories(sdir);
      ExportLammpsRequest req;
      req.dir = sdir;
      req.time = settle;
      req.save_state = state + ".partial";
      export_lammps(scene, req);
      fs::rename(state + ".partial", state);
    }
    // Every engine starts from the exported state with every spring at zero (data files hold none).
    const Simulation start = [&] {
      Simulation s = state_from_run_file(scene, state);
      s.setup();
      return s;
    }();
    // The peers' files, rewritten from the cached state each time: a cache made before a peer's
    // dialect existed gets it too (the round trip state file -> Simulation is exact).
    {
      LammpsExportOptions o;
      o.source = state;
      const LammpsFiles files = write_lammps_export(start.grains(), start.physics(), start.steps(), sdir, o);
      if (files.liggghts_input.empty() && std::erase_if(peers, [](const Peer& p) { return p.name == "liggghts"; }))
        std::printf("[%s] no LIGGGHTS script (%s): LIGGGHTS skipped\n", sc.name.c_str(),
                    files.liggghts_skipped.c_str());
    }
    const double grains = static_cast<double>(start.grains().size());
    std::map<std::string, std::vector<double>> ns;  // engine -> ns per particle-step, per rep
    std::map<std::string, PeerTiming> last;
    for (int r = 0; r < reps; ++r) {
      {
        Simulation s = start;
        const auto t0 = Clock::now();
        s.run(steps);
        ns["vibrochute"].push_back(1e9 * seconds_since(t0) / (static_cast<double>(steps) * grains));
      }
      for (const auto& p : peers) {
        last[p.name] = run_peer(p, sdir, "state", steps);
        ns[p.name].push_back(1e9 * last[p.name].loop_seconds / (static_cast<double>(steps) * grains));
      }
    }
    std::printf("[%s] %.0f grains (%s)\n", sc.name.c_str(), grains, start.kernel_name().c_str());
    std::printf("  %-11s %12s %24s\n", "engine", "ns/p-step", "ratio peer/vibrochute");
    const double own = median(ns["vibrochute"]);
    std::printf("  %-11s %12.1f %24s\n", "vibrochute", own, "");
    for (const auto& p : peers) {
      std::vector<double> ratio;
      for (int r = 0; r < reps; ++r) ratio.push_back(ns[p.name][r] / ns["vibrochute"][r]);
      const auto [lo, hi] = std::minmax_element(ratio.begin(), ratio.end());
      std::printf("  %-11s %12.1f %12.2f  [%.2f, %.2f]\n", p.name.c_str(), median(ns[p.name]), median(ratio), *lo, *hi);
      std::ostringstream line;
      line << sc.name << " " << p.name << "/vibrochute " << median(ratio);
      summary.push_back(line.str());
      std::string parts;
      for (const auto& [k, v] : last[p.name].percent)
        parts += " " + k + " " + std::to_string(static_cast<int>(v + 0.5)) + "%";
      std::printf("  %-11s its own breakdown:%s\n", p.name.c_str(), parts.c_str());
    }
    const Breakdown b = breakdown(start, scene, steps);
    const double build_per_step = b.build * b.rebuild_rate;
    std::printf(
        "  vibrochute breakdown (us per step, each part timed alone): step %.2f = forces %.2f + "
        "neighbour build %.2f (%.0f us each, every %.0f steps) + integrate %.2f + rest %.2f; "
        "observe (at the paper's rates) %.3f\n",
        b.step, b.forces, build_per_step, b.build, b.rebuild_rate > 0 ? 1 / b.rebuild_rate : 0.0, b.integrate,
        b.step - b.forces - build_per_step - b.integrate, b.observe);
    std::printf("  candidates %zu, contacts %zu, peak RSS of the bench so far %.1f MiB\n", b.candidates, b.contacts,
                peak_rss_mib());
    if (sc.name == "fixed") fixed_breakdown = b, fixed_grains = start.grains().size();
    {
      const ThreadsResult t = compare_threads(start, steps / 2, reps);
      std::vector<double> speedup, campaign;
      for (int r = 0; r < reps; ++r) {
        speedup.push_back(t.one[r] / t.two_threads[r]);
        campaign.push_back(2 * t.two_threads[r] /
                           t.side_by_side[r]);  // two cases: one after the other on 2 threads vs side by side
      }
      const auto [slo, shi] = std::minmax_element(speedup.begin(), speedup.end());
      const auto [clo, chi] = std::minmax_element(campaign.begin(), campaign.end());
      std::printf(
          "  threads: one case on 2 threads %.1f ns/p-step against %.1f on 1: speed-up %.2f [%.2f, %.2f] "
          "(the same bits); two cases side by side, one thread each, finish in %.1f ns/p-step: for a "
          "campaign one case per core is %.2fx [%.2f, %.2f] faster than each case on both cores\n\n",
          median(t.two_threads), median(t.one), median(speedup), *slo, *shi, median(t.side_by_side), median(campaign),
          *clo, *chi);
      std::ostringstream line;
      line << sc.name << " threads-speedup " << median(speedup) << ";  " << sc.name << " one-case-per-core/threads "
           << median(campaign);
      summary.push_back(line.str());
    }
  }
  {
    const Breakdown& b = fixed_breakdown;
    {
      const Machine m = measure_machine();
      const Work w = step_work(b, fixed_grains);
      const double t_flops = w.flops / (m.gflops * 1e3), t_bytes = w.bytes / (m.gbytes_l2 * 1e3);  // us
      std::printf(
          "[fixed] roofline: %.0f kflop and %.0f KiB per step (counted from the source); this core: %.1f Gflop/s, "
          "%.0f GB/s (L2-sized triad), %.0f GB/s (DRAM triad)\n",
          w.flops / 1e3, w.bytes / 1024, m.gflops, m.gbytes_l2, m.gbytes_dram);
      std::printf("  bound: %.2f us per step (%s-bound); the engine takes %.2f: %.1fx the bound\n\n",
                  std::max(t_flops, t_bytes), t_flops > t_bytes ? "compute" : "bandwidth", b.step,
                  b.step / std::max(t_flops, t_bytes));
    }
  }
  if (long_steps > 0) {
    const Scene scene = load_scene(source + "/campaigns/scenes/paper.toml", cases[0].sets);
    Simulation s = state_from_run_file(scene, dir + "/fixed/state.h5");
    s.setup();
    s.run(long_steps / 10);
    const double rss_early = current_rss_mib();
    s.run(long_steps - long_steps / 10);
    const double rss_late = current_rss_mib();
    std::printf(
        "memory over %lld steps of the fixed scene: resident %.2f MiB after %lld steps, %.2f MiB at the end "
        "(growth %.2f MiB)\n",
        static_cast<long long>(long_steps), rss_early, static_cast<long long>(long_steps / 10), rss_late,
        rss_late - rss_early);
  }
  std::printf("\nsummary:");
  for (const auto& s : summary) std::printf("  %s;", s.c_str());
  std::printf("\n");
  return 0;
}
