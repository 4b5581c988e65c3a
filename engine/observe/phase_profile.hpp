#pragma once
// Phase-resolved depth profiles over the vibration cycle: a vibrated run takes its snapshots at
// `phases` equal phases of every cycle (snapshot k of a cycle at omega t = 2 pi k / phases), and
// the profile of phase k averages the snapshots of that phase over all cycles. The bins stay fixed
// in the lab frame, as in the time-averaged profiles; the base's own height at each phase is
// reported with it. Temperatures here are fluctuations about that phase's mean velocity.
#include <cstddef>
#include <vector>

#include "observe/depth_profile.hpp"

namespace vibrochute {

struct PhaseProfiles {
  std::size_t phases = 0;
  std::vector<double> phase;        // k / phases: the nominal phase as a fraction of the cycle
  std::vector<double> base_offset;  // mean z_b of the snapshots of phase k (d)
  std::vector<DepthProfile> profile;
};

// Splits `subset` by phase index and averages each phase; batches are batch_cycles consecutive
// cycles (0: the number giving 10 batches).
PhaseProfiles phase_resolved_profiles(const ProfileSamples& s, const std::vector<std::size_t>& subset,
                                      std::size_t batch_cycles = 0);

}  // namespace vibrochute
