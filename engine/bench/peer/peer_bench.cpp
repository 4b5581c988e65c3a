// `vibrochute_peer_bench` (make bench): the engine against LAMMPS and LIGGGHTS on the identical
// state of the paper's scene, in alternation in one job, one thread each; the engine's own
// breakdown, a roofline estimate, memory, and the scaling table (bench/peer/scaling.hpp). Prints
// ratios, not lone times.
#include <CLI/CLI.hpp>
#include <algorithm>
#include <cstdio>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "app/export_lammps.hpp"
#include "bench/peer/breakdown.hpp"
#include "bench/peer/peer_common.hpp"
#include "bench/peer/scaling.hpp"
#include "scene/scene.hpp"

using namespace vibrochute;
using namespace vibrochute::bench;

namespace {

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
  int lammps_ranks = 2;
  app.add_option("--lammps-ranks", lammps_ranks,
                 "LAMMPS once more under mpirun on this many ranks (the engine on one core against it; 0: skip)")
      ->capture_default_str();
  ScalingOptions scaling;
  std::string scaling_tiles = "1,3,8";
  app.add_option("--scaling", scaling_tiles,
                 "tiles per side of the scaling table's rows (N = 1000 tiles^2; '' to skip)")
      ->capture_default_str();
  app.add_option("--scaling-particle-steps", scaling.particle_steps,
                 "particle-steps per timed run of a scaling row (fewer steps at larger N)")
      ->capture_default_str();
  app.add_option("--scaling-reps", scaling.reps, "alternating repetitions per scaling row")->capture_default_str();
  CLI11_PARSE(app, argc, argv);
  scaling.tiles.clear();
  {
    std::stringstream in(scaling_tiles);
    for (std::string t; std::getline(in, t, ',');)
      if (!t.empty()) scaling.tiles.push_back(std::stoi(t));
  }
  scaling.settle = settle;

  std::vector<Peer> peers = find_peers(lmp, liggghts, lammps_ranks);

  const std::vector<SceneCase> cases = {
      {"fixed", {"gravity.angle=26"}},
      {"vibrated", {"gravity.angle=26", "vibration.amplitude=0.5", "vibration.frequency=5"}},
  };
  std::printf("%d alternating repetitions of %lld steps per engine and scene, 1 thread each\n", reps,
              static_cast<long long>(steps));
  // A team's speed-up depends on it: read the threads lines against it.
  const double round_trip = core_round_trip_ns();
  std::printf("core-to-core round trip (two threads bouncing one cache line): %.0f ns\n\n", round_trip);
  std::vector<std::string> summary{"core round trip " + std::to_string(static_cast<int>(round_trip + 0.5)) + " ns"};
  Breakdown fixed_breakdown;
  std::size_t fixed_grains = 0;
  for (const auto& sc : cases) {
    const Scene scene = load_scene(source + "/campaigns/scenes/paper.toml", sc.sets);
    const std::string sdir = dir + "/" + sc.name;
    const Simulation start = peer_state(scene, sdir, settle, peers, sc.name);
    const double grains = static_cast<double>(start.grains().size());
    const Alternation alt = alternate(start, peers, sdir, steps, reps);
    std::printf("[%s] %.0f grains (%s)\n", sc.name.c_str(), grains, start.kernel_name().c_str());
    std::printf("  %-11s %12s %24s\n", "engine", "ns/p-step", "ratio peer/vibrochute");
    const double own = median(alt.ns.at("vibrochute"));
    std::printf("  %-11s %12.1f %24s\n", "vibrochute", own, "");
    for (const auto& p : peers) {
      const Spread r = alt.ratio(p.name);
      std::printf("  %-11s %12.1f %12.2f  [%.2f, %.2f]\n", p.name.c_str(), median(alt.ns.at(p.name)), r.median, r.lo,
                  r.hi);
      std::ostringstream line;
      line << sc.name << " " << p.name << "/vibrochute " << r.median;
      summary.push_back(line.str());
      std::string parts;
      for (const auto& [k, v] : alt.last.at(p.name).percent)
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
    std::printf(
        "  candidates %zu, near pairs %zu (the near list remade every %.0f steps, in the rest), contacts %zu, peak RSS "
        "of the bench so far %.1f MiB\n",
        b.candidates, b.near, b.near_rebuild_rate > 0 ? 1 / b.near_rebuild_rate : 0.0, b.contacts, peak_rss_mib());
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
    const Machine m = measure_machine();
    const Work w = step_work(b, fixed_grains);
    const Bound bound = roofline_bound(w, m);
    std::printf(
        "[fixed] roofline: %.0f kflop and %.0f KiB per step (%.0f of them in the contact batch, L2), %.0f KiB "
        "resident (counted from the source); this core: %.1f Gflop/s, %.0f / %.0f / %.0f GB/s (L2 / L3 / "
        "DRAM-sized triads)\n",
        w.flops / 1e3, (w.bytes + w.batch_bytes) / 1024, w.batch_bytes / 1024, w.resident / 1024, m.gflops, m.gbytes_l2,
        m.gbytes_l3, m.gbytes_dram);
    std::printf("  bound: %.2f us per step (%s-bound); the engine takes %.2f: %.1fx the bound\n\n", bound.us, bound.by,
                b.step, b.step / bound.us);
  }
  if (!scaling.tiles.empty()) scaling_table(source, dir, peers, scaling, summary);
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
