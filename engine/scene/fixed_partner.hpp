#pragma once
// The fixed-base partner of a vibrated case: the flow Q_n = Q / Q_fixed is normalised by (paper
// Sec. III.E) is the same scene with the base at rest. Two runs are partners when this identity is
// equal: every key of the physics and of the preparation (theta, g, grains and their packing, the
// contact law and all its constants, run.dt, the base and its pour) counts, and only what says how a
// run is driven and observed does not: the vibration itself, the grains' placement seed, the
// transient (approach.*, run.from, run.duration, run.skin), the time series, sampling, steady-state,
// frames, guards and progress. Derived from the scene schema (identity_toml), so a new physics key
// counts without being listed here.
#include <string>

#include "scene/scene.hpp"

namespace vibrochute {

std::string fixed_partner_identity(const Scene& scene);

}  // namespace vibrochute
