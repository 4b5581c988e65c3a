#include "observe/guards.hpp"

#include <cmath>
#include <sstream>

namespace vibrochute {

std::string GuardBreach::message() const {
  std::ostringstream s;
  s << "guard '" << what << "' tripped at step " << step << " (t = " << time << "): ";
  if (what == "overlap")
    s << "grains " << grain << " and " << other << " overlap by " << value << " d > guard.max_overlap = " << limit
      << (step == 0 ? " (the starting state overlaps: the base file or the packing?)"
                    : " (time step too large for the impact speed?)");
  else if (what == "non-finite")
    s << "grain " << grain << " has a non-finite position or velocity";
  else if (what == "speed")
    s << "grain " << grain << " moves at " << value << " sqrt(gd) > guard.max_speed = " << limit;
  else if (what == "height")
    s << "grain " << grain << " is at z = " << value << " d, outside [guard.min_height, guard.max_height]";
  else if (what == "step")
    s << "the step failed: " << detail << " (a grain jumped further in one step than the neighbour list allows: "
      << "is run.dt too large for the contacts?)";
  return s.str();
}

GuardBreach step_failure(const Simulation& sim, const std::exception& e) {
  GuardBreach b;
  b.what = "step";
  b.step = sim.steps();
  b.time = sim.time();
  b.detail = e.what();
  return b;
}

std::optional<GuardBreach> check_guards(const Simulation& sim, const GuardLimits& lim) {
  const Grains& g = sim.grains();
  GuardBreach b;
  b.step = sim.steps();
  b.time = sim.time();
  for (std::size_t k = 0; k < g.n_flowing; ++k) {
    const double v2 = g.vx[k] * g.vx[k] + g.vy[k] * g.vy[k] + g.vz[k] * g.vz[k];
    if (!std::isfinite(g.x[k] + g.y[k] + g.z[k] + v2 + g.wx[k] + g.wy[k] + g.wz[k])) {
      b.what = "non-finite";
      b.grain = g.id[k];
      return b;
    }
    if (v2 > lim.max_speed * lim.max_speed) {
      b.what = "speed";
      b.grain = g.id[k];
      b.value = std::sqrt(v2);
      b.limit = lim.max_speed;
      return b;
    }
    if (g.z[k] > lim.max_height || g.z[k] < lim.min_height) {
      b.what = "height";
      b.grain = g.id[k];
      b.value = g.z[k];
      b.limit = g.z[k] > lim.max_height ? lim.max_height : lim.min_height;
      return b;
    }
  }
  if (sim.stats().max_overlap > lim.max_overlap) {
    // Find the pair (rare path: only on a breach).
    const auto& pl = sim.neighbors().pairs();
    double worst = 0;
    for (std::size_t p = 0; p < pl.size(); ++p) {
      const auto i = pl.i[p], j = pl.j[p];
      const double dx = g.x[i] - g.x[j] + pl.sx[p], dy = g.y[i] - g.y[j] + pl.sy[p], dz = g.z[i] - g.z[j];
      const double ov = g.radius[i] + g.radius[j] - std::sqrt(dx * dx + dy * dy + dz * dz);
      if (ov > worst) {
        worst = ov;
        b.grain = g.id[i];
        b.other = g.id[j];
      }
    }
    b.what = "overlap";
    b.value = sim.stats().max_overlap;
    b.limit = lim.max_overlap;
    return b;
  }
  return std::nullopt;
}

}  // namespace vibrochute
