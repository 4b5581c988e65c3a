#include "scene/fixed_partner.hpp"

namespace vibrochute {

std::string fixed_partner_identity(const Scene& scene) {
  const Scene defaults;
  Scene s = scene;
  s.vibration = defaults.vibration;
  s.seed = defaults.seed;
  s.approach = defaults.approach;
  s.run.from = defaults.run.from;
  s.run.duration = defaults.run.duration;
  s.run.skin = defaults.run.skin;  // changes the bits of a trajectory, not the flow
  s.run.timeseries_interval = defaults.run.timeseries_interval;
  s.run.snapshot_interval = defaults.run.snapshot_interval;
  s.run.progress = defaults.run.progress;
  s.sampling = defaults.sampling;
  s.steady = defaults.steady;
  s.frames = defaults.frames;
  s.guard = defaults.guard;
  return identity_toml(s);
}

}  // namespace vibrochute
