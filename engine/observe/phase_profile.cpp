#include "observe/phase_profile.hpp"

#include <algorithm>

namespace vibrochute {

PhaseProfiles phase_resolved_profiles(const ProfileSamples& s, const std::vector<std::size_t>& subset,
                                      std::size_t batch_cycles) {
  PhaseProfiles out;
  out.phases = std::max<std::size_t>(1, s.phases);
  std::vector<std::vector<std::size_t>> by_phase(out.phases);
  for (std::size_t k : subset) {
    const auto j = static_cast<std::size_t>(s.phase_index[k]);
    if (j < out.phases) by_phase[j].push_back(k);
  }
  for (std::size_t j = 0; j < out.phases; ++j) {
    out.phase.push_back(static_cast<double>(j) / static_cast<double>(out.phases));
    double zb = 0;
    for (std::size_t k : by_phase[j]) zb += s.base_offset[k];
    out.base_offset.push_back(by_phase[j].empty() ? 0.0 : zb / static_cast<double>(by_phase[j].size()));
    const std::size_t b = batch_cycles ? batch_cycles : std::max<std::size_t>(1, by_phase[j].size() / 10);
    out.profile.push_back(average_depth_profile(s, by_phase[j], b, false));
  }
  return out;
}

}  // namespace vibrochute
