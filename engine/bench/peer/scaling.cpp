#include "bench/peer/scaling.hpp"

#include <cstdio>
#include <sstream>

#include "bench/peer/breakdown.hpp"

namespace vibrochute::bench {

void scaling_table(const std::string& source, const std::string& dir, const std::vector<Peer>& all_peers,
                   const ScalingOptions& o, std::vector<std::string>& summary) {
  const Machine machine = measure_machine();
  std::printf(
      "[scaling] the paper's scene (%s) on tiles x tiles copies of its cell, N = 1000 tiles^2 at its depth; "
      "each row's peers and engine in alternation, %d repetitions of %.0e particle-steps (at least %lld steps)\n",
      o.sets.empty() ? "as it is" : o.sets.front().c_str(), o.reps, o.particle_steps,
      static_cast<long long>(o.min_steps));
  std::printf("  %7s %9s %7s %11s %22s %22s", "N", "box", "steps", "vibrochute", "creation order/cells",
              "speed-up on 2 threads");
  for (const auto& p : all_peers) std::printf(" %11s %22s", p.name.c_str(), ("ratio " + p.name + "/engine").c_str());
  std::printf(" %10s %9s %12s %10s\n", "per grain", "B/grain", "bound us", "engine/bound");
  double first_ns = 0;
  std::vector<std::string> parts;  // each row's breakdown, printed under the table
  for (int t : o.tiles) {
    std::vector<std::string> sets = o.sets;
    const double side = 10.0 * t;
    for (const std::string& s : {"box.length=" + std::to_string(side), "box.width=" + std::to_string(side),
                                 "grains.count=" + std::to_string(1000 * t * t), "base.tiles=" + std::to_string(t)})
      sets.push_back(s);
    const Scene scene = load_scene(source + "/campaigns/scenes/paper.toml", sets);
    std::vector<Peer> peers = all_peers;
    const std::string label = "scaling " + std::to_string(1000 * t * t);
    const Simulation start = peer_state(scene, dir + "/scale-" + std::to_string(t), o.settle, peers, label);
    const double n = static_cast<double>(start.grains().size());
    const auto steps = std::max<std::int64_t>(o.min_steps, static_cast<std::int64_t>(o.particle_steps / n));

    // The state in cell order (run.reorder = "cells"), and as made (creation order, "off").
    Physics cells_physics = start.physics();
    cells_physics.reorder = true;
    Simulation cells(start.grains(), cells_physics);
    cells.setup();
    // Memory: the heap one more simulation of this state holds once it has stepped (its lists grown).
    double per_grain_bytes = 0;
    {
      const double before = heap_bytes_in_use();
      Simulation s = cells;
      s.run(100);
      per_grain_bytes = (heap_bytes_in_use() - before) / n;
    }
    Simulation cells_two = cells;
    cells_two.set_threads(2);  // the same bits; cell order gives each member a slab of the box
    const Alternation a = alternate(cells, peers, dir + "/scale-" + std::to_string(t), steps, o.reps,
                                    {{"creation order", &start}, {"2 threads", &cells_two}});
    const double own = median(a.ns.at("vibrochute"));
    if (first_ns == 0) first_ns = own;
    const Breakdown b = breakdown(cells, scene, std::max<std::int64_t>(100, steps / 4));
    const Bound bound = roofline_bound(step_work(b, start.grains().size()), machine);

    const Spread creation = a.ratio("creation order");
    char slow[64];
    std::snprintf(slow, sizeof slow, "%.2f [%.2f, %.2f]", creation.median, creation.lo, creation.hi);
    std::vector<double> speedup;
    for (std::size_t r = 0; r < a.ns.at("2 threads").size(); ++r)
      speedup.push_back(a.ns.at("vibrochute")[r] / a.ns.at("2 threads")[r]);
    const Spread two = spread(speedup);
    char faster[64];
    std::snprintf(faster, sizeof faster, "%.2f [%.2f, %.2f]", two.median, two.lo, two.hi);
    std::printf("  %7.0f %9s %7lld %11.1f %22s %22s", n,
                (std::to_string(10 * t) + "x" + std::to_string(10 * t)).c_str(), static_cast<long long>(steps), own,
                slow, faster);
    std::ostringstream line;
    line << "N " << n << " vibrochute " << own << " ns, creation-order/cells " << creation.median
         << ", 2-thread speed-up " << two.median;
    for (const auto& p : all_peers) {
      if (!a.ns.count(p.name)) {
        std::printf(" %11s %22s", "-", "-");
        continue;
      }
      const Spread r = a.ratio(p.name);
      char cell[64];
      std::snprintf(cell, sizeof cell, "%.2f [%.2f, %.2f]", r.median, r.lo, r.hi);
      std::printf(" %11.1f %22s", median(a.ns.at(p.name)), cell);
      line << ", " << p.name << "/vibrochute " << r.median;
    }
    std::printf(" %10.2f %9.0f %12.1f %10.1f (%s)\n", own / first_ns, per_grain_bytes, bound.us, b.step / bound.us,
                bound.by);
    std::fflush(stdout);
    line << ", per-grain cost x" << own / first_ns;
    {
      const double ns = 1e3 / n, build = b.build * b.rebuild_rate;
      char row[256];
      std::snprintf(row, sizeof row, "  %7.0f %7.1f = %7.1f + %7.1f + %9.1f + %5.1f   %8zu %8.0f  %8zu\n", n,
                    b.step * ns, b.forces * ns, build * ns, b.integrate * ns,
                    (b.step - b.forces - build - b.integrate) * ns, b.near,
                    b.near_rebuild_rate > 0 ? 1 / b.near_rebuild_rate : 0.0, b.contacts);
      parts.emplace_back(row);
    }
    summary.push_back("scaling " + line.str());
  }
  std::printf(
      "  the engine's step per grain, part by part (ns per particle-step, each part timed alone, cells order; near: "
      "near pairs, remade every so many steps, their cost in the rest):\n");
  std::printf("  %7s %7s   %7s   %7s   %9s   %5s   %8s %8s  %8s\n", "N", "step", "forces", "build", "integrate", "rest",
              "near", "every", "contacts");
  for (const auto& r : parts) std::printf("%s", r.c_str());
  std::printf(
      "  vibrochute: run.reorder = cells; creation order/cells: the engine in the order the grains were made (the "
      "paper's runs) against it; speed-up on 2 threads: the cells engine on one thread against two (the same bits); "
      "per grain: the engine's ns per particle-step against the first row's; B/grain: the "
      "heap one more "
      "simulation of the state holds after 100 steps, per grain (mallinfo2); bound: the roofline of one step, counted "
      "from the source "
      "(%.1f Gflop/s; %.0f / %.0f / %.0f GB/s L2 / L3 / DRAM triads), engine/bound from its breakdown's step\n\n",
      machine.gflops, machine.gbytes_l2, machine.gbytes_l3, machine.gbytes_dram);
}

}  // namespace vibrochute::bench
