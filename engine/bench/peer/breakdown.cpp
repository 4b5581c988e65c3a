#include "bench/peer/breakdown.hpp"

#include <algorithm>
#include <atomic>
#include <thread>
#include <vector>

#include "bench/peer/peer_common.hpp"
#include "integrate/velocity_verlet.hpp"
#include "observe/depth_profile.hpp"
#include "observe/guards.hpp"
#include "observe/time_series.hpp"

namespace vibrochute::bench {

Breakdown breakdown(const Simulation& start, const Scene& scene, std::int64_t steps) {
  Breakdown b;
  {
    Simulation s = start;
    const auto builds0 = s.neighbors().builds();
    const auto near_builds0 = s.workspace().near.builds;
    const auto t0 = Clock::now();
    s.run(steps);
    b.step = 1e6 * seconds_since(t0) / static_cast<double>(steps);
    b.rebuild_rate = static_cast<double>(s.neighbors().builds() - builds0) / static_cast<double>(steps);
    b.near_rebuild_rate = static_cast<double>(s.workspace().near.builds - near_builds0) / static_cast<double>(steps);
    b.candidates = s.neighbors().pairs().size();
    b.near = s.workspace().near.pairs.size();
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
    // The one pass a step makes (the last step's weight and second half kick, then this step's
    // kick and drift: Simulation::finish_step).
    for (std::int64_t k = 0; k < steps; ++k) {
      initial_integrate<true, true>(g, f, scene.run.dt, 0, SIZE_MAX, nullptr, s.gx(), s.gz());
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

double core_round_trip_ns() {
  const auto relax = [] {
#if defined(__x86_64__)
    __builtin_ia32_pause();
#endif
  };
  constexpr int kTrips = 100000;
  double best = 0;
  for (int rep = 0; rep < 3; ++rep) {
    alignas(64) std::atomic<int> line{0};
    std::thread other([&line, &relax] {
      for (int k = 0; k < kTrips; ++k) {
        while (line.load(std::memory_order_acquire) != 2 * k + 1) relax();
        line.store(2 * k + 2, std::memory_order_release);
      }
    });
    const auto t0 = Clock::now();
    for (int k = 0; k < kTrips; ++k) {
      line.store(2 * k + 1, std::memory_order_release);
      while (line.load(std::memory_order_acquire) != 2 * k + 2) relax();
    }
    const double ns = 1e9 * seconds_since(t0) / kTrips;
    other.join();
    best = rep == 0 ? ns : std::min(best, ns);
  }
  return best;
}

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
  m.gbytes_l2 = triad(16384, 20000);   // 256 KiB: the paper scene's working set
  m.gbytes_l3 = triad(1 << 19, 400);   // 8 MiB
  m.gbytes_dram = triad(1 << 24, 10);  // 256 MiB
  return m;
}

Work step_work(const Breakdown& b, std::size_t grains) {
  // Selection: per near pair 2 indices, a shift code, 8 doubles of positions and radii and a flag,
  // ~14 flops; at each near-list remake the same over every candidate (with radii, 2 flags).
  // Law: ~120 flops (divisions and roots counted once); through the grains and springs, the gather's
  // ~27 loads and the accumulation's 12 read-modify-writes (~51 memory operations); in the batch, the
  // gather's 17 stores, the law's ~27 loads and stores, the accumulation's 7 loads (~51). Per grain:
  // integration (2 kicks x 6 + drift 3 components) ~ 40 loads and stores, ~30 flops; rebuild checks
  // 2 x 6 loads, 9 flops.
  const double c = static_cast<double>(b.candidates), q = static_cast<double>(b.near),
               m = static_cast<double>(b.contacts), n = static_cast<double>(grains), r = b.near_rebuild_rate;
  Work w;
  w.flops = 14 * q + 14 * c * r + 120 * m + 48 * n;
  w.bytes = (8 + 1 + 64 + 1) * q + (8 + 16 + 64 + 2) * c * r + 51 * 8 * m + 52 * 8 * n;
  w.batch_bytes = 51 * 8 * m;
  // Resident: 23 columns a grain (core/grains.hpp), a candidate's indices, shifts and spring (48 B),
  // its flag and shift code, a near pair's copy (14 B), a contact's lent spring (two copies of 3
  // doubles) and pair; the batch is one chunk's (pair_forces.hpp), ~120 KiB whatever N.
  w.resident = 23 * 8 * n + 50 * c + 14 * q + 52 * m + 120 * 1024.0;
  return w;
}

Bound roofline_bound(const Work& w, const Machine& m) {
  const double kib = 1024.0;
  const bool l2 = w.resident <= 512 * kib, l3 = w.resident <= 16 * kib * kib;
  const double gbytes = l2 ? m.gbytes_l2 : l3 ? m.gbytes_l3 : m.gbytes_dram;
  const double t_flops = w.flops / (m.gflops * 1e3);  // us
  const double t_bytes = w.bytes / (gbytes * 1e3) + w.batch_bytes / (m.gbytes_l2 * 1e3);
  if (t_flops > t_bytes) return {t_flops, "compute"};
  return {t_bytes, l2 ? "L2 bandwidth" : l3 ? "L3 bandwidth" : "DRAM bandwidth"};
}

}  // namespace vibrochute::bench
