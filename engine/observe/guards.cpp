#include "observe/guards.hpp"

#include <cmath>
#include <sstream>

namespace vibrochute {

GuardLimits guard_limits(const Scene& scene) { return scene.guard; }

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
  else if (what == "energy") {
    const auto z = [](double v) { return v == 0 ? 0.0 : v; };  // -0 (an empty sum negated) prints as 0
    LedgerBalance k = books;
    for (double* v : {&k.work_gravity, &k.work_base, &k.dissipated_normal, &k.dissipated_friction}) *v = z(*v);
    const double came_in = k.work_gravity + k.work_base - k.dissipated_normal - k.dissipated_friction;
    s << "the energy books are off by " << value << " of their scale > guard.max_energy_error = " << limit << ": "
      << std::abs(k.residual) << " m_d g d "
      << (k.residual < 0 ? "appeared from nowhere" : "vanished without a force to take it") << " (W_gravity "
      << k.work_gravity << " + W_base " << k.work_base << " - D_normal " << k.dissipated_normal << " - D_friction "
      << k.dissipated_friction << " = " << came_in << " came in, but the kinetic + elastic energy changed by "
      << k.energy_change << "; residual " << k.residual << " of scale " << k.scale << " m_d g d); grain " << grain
      << " has the most kinetic energy, " << grain_kinetic << " m_d g d at " << grain_speed
      << " sqrt(g d) (time step too large, or a force the books miss?)";
  } else if (what == "kinetic")
    s << "the kinetic energy rose by " << value << " m_d g d per flowing grain since the check at step " << since_step
      << " (from " << kinetic_before << " to " << kinetic_now << " m_d g d over " << n_flowing
      << " grains) > guard.max_energy_jump = " << limit << "; grain " << grain << " has the most, " << grain_kinetic
      << " m_d g d at " << grain_speed << " sqrt(g d) (an instability: is run.dt too large?)";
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

namespace {

// The stateless guards; `kinetic` gets the flowing grains' kinetic energy, and on an energy breach (or
// when asked for, `most`) the grain with the most of it goes into the breach.
std::optional<GuardBreach> check_state(const Simulation& sim, const GuardLimits& lim, double& kinetic,
                                       GuardBreach* most) {
  const Grains& g = sim.grains();
  GuardBreach b;
  b.step = sim.steps();
  b.time = sim.time();
  kinetic = 0;
  double top = -1;
  std::size_t top_k = 0;
  for (std::size_t k = 0; k < g.n_flowing; ++k) {
    const double v2 = g.vx[k] * g.vx[k] + g.vy[k] * g.vy[k] + g.vz[k] * g.vz[k];
    const double w2 = g.wx[k] * g.wx[k] + g.wy[k] * g.wy[k] + g.wz[k] * g.wz[k];
    const double e = 0.5 * g.mass[k] * (v2 + 0.4 * g.radius[k] * g.radius[k] * w2);
    kinetic += e;
    if (e > top) top = e, top_k = k;
    if (!std::isfinite(g.x[k] + g.y[k] + g.z[k] + v2 + w2)) {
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
  auto name_most = [&](GuardBreach& x) {
    if (g.n_flowing == 0) return;
    x.grain = g.id[top_k];
    x.grain_kinetic = top;
    x.grain_speed = std::sqrt(g.vx[top_k] * g.vx[top_k] + g.vy[top_k] * g.vy[top_k] + g.vz[top_k] * g.vz[top_k]);
  };
  if (sim.ledger_enabled()) {
    const LedgerBalance books = sim.ledger_balance();
    const double error = std::abs(books.relative_residual());
    if (!(error <= lim.max_energy_error)) {  // NaN trips too
      b.what = "energy";
      b.value = error;
      b.limit = lim.max_energy_error;
      b.books = books;
      name_most(b);
      return b;
    }
  }
  if (most) name_most(*most);
  return std::nullopt;
}

}  // namespace

std::optional<GuardBreach> check_guards(const Simulation& sim, const GuardLimits& lim) {
  double kinetic = 0;
  return check_state(sim, lim, kinetic, nullptr);
}

std::optional<GuardBreach> Guards::check(const Simulation& sim) {
  double kinetic = 0;
  GuardBreach b;
  if (auto breach = check_state(sim, limits_, kinetic, &b)) return breach;
  const double n = static_cast<double>(sim.grains().n_flowing);
  if (have_reference_ && n > 0) {
    const double jump = (kinetic - reference_kinetic_) / n;
    if (jump > limits_.max_energy_jump) {
      b.what = "kinetic";
      b.step = sim.steps();
      b.time = sim.time();
      b.value = jump;
      b.limit = limits_.max_energy_jump;
      b.kinetic_before = reference_kinetic_;
      b.kinetic_now = kinetic;
      b.since_step = reference_step_;
      b.n_flowing = static_cast<std::int64_t>(sim.grains().n_flowing);
      return b;
    }
  }
  have_reference_ = true;
  reference_kinetic_ = kinetic;
  reference_step_ = sim.steps();
  return std::nullopt;
}

}  // namespace vibrochute
