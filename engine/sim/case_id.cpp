#include "sim/case_id.hpp"

#include <cstdint>
#include <cstdio>

#include "sim/physics_version.hpp"

namespace vibrochute {

std::string hash_hex(const std::string& text) {
  std::uint64_t h = 0xcbf29ce484222325ULL;
  for (unsigned char c : text) {
    h ^= c;
    h *= 0x100000001b3ULL;
  }
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
  return buf;
}

std::string physics_tag() { return "vibrochute-physics-" + std::to_string(kPhysicsVersion); }

std::string case_id(const Scene& scene) {
  // Neither the guards (they only stop a run) nor how a run reports itself are part of what it
  // computes: identity_toml leaves them out, so new guard keys or thresholds rerun nothing.
  return hash_hex(physics_tag() + "\n" + identity_toml(scene));
}

}  // namespace vibrochute
