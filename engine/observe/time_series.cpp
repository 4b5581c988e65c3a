#include "observe/time_series.hpp"

#include <type_traits>

namespace vibrochute {

double mean_vx(const Grains& g) {
  double sum = 0;
  for (std::size_t k = 0; k < g.n_flowing; ++k) sum += g.vx[k];
  return g.n_flowing ? sum / static_cast<double>(g.n_flowing) : 0.0;
}

void TimeSeries::record(double time, const Grains& g, const ContactStats& stats, double base_z, std::int64_t builds,
                        const LedgerBalance* balance, double elastic) {
  double ke = 0, kr = 0;
  for (std::size_t k = 0; k < g.n_flowing; ++k) {
    ke += 0.5 * g.mass[k] * (g.vx[k] * g.vx[k] + g.vy[k] * g.vy[k] + g.vz[k] * g.vz[k]);
    const double inertia = 0.4 * g.mass[k] * g.radius[k] * g.radius[k];
    kr += 0.5 * inertia * (g.wx[k] * g.wx[k] + g.wy[k] * g.wy[k] + g.wz[k] * g.wz[k]);
  }
  t.push_back(time);
  mean_vx.push_back(vibrochute::mean_vx(g));
  kinetic_energy.push_back(ke);
  rotational_energy.push_back(kr);
  max_overlap.push_back(stats.max_overlap);
  base_offset.push_back(base_z);
  contacts.push_back(static_cast<std::int64_t>(stats.contacts));
  neighbor_builds.push_back(builds);
  if (ledger) {
    elastic_energy.push_back(elastic);
    work_gravity.push_back(balance->work_gravity);
    work_base.push_back(balance->work_base);
    dissipated_normal.push_back(balance->dissipated_normal);
    dissipated_friction.push_back(balance->dissipated_friction);
    energy_change.push_back(balance->energy_change);
    ledger_residual.push_back(balance->residual);
    ledger_relative_residual.push_back(balance->relative_residual());
  }
}

void TimeSeries::write(H5File& f, const std::string& group) const {
  for_each_column(*this, [&](const char* name, const auto& v, const char* unit) {
    f.write(group + "/" + name, v, {v.size()}, unit);
  });
}

void TimeSeries::read(const H5File& f, const std::string& group) {
  for_each_column(*this, [&](const char* name, auto& v, const char*) {
    using T = typename std::decay_t<decltype(v)>::value_type;
    if constexpr (std::is_same_v<T, double>)
      v = f.read_doubles(group + "/" + name);
    else
      v = f.read_ints(group + "/" + name);
  });
}

}  // namespace vibrochute
