#pragma once
// What a scene computes, as a name: the hash of its resolved parameters under this engine's physics
// version (sim/physics_version.hpp). Campaign cases, their run folders, chains' predecessors and warm
// starts' provenance are named by it, so a finished run is found again, and never mistaken for
// current once the physics changes.
#include <string>

#include "scene/scene.hpp"

namespace vibrochute {

// 64-bit FNV-1a of the text, as 16 hex digits.
std::string hash_hex(const std::string& text);
// Part of every identity: a new physics version reruns every case.
std::string physics_tag();
// The identity of a resolved scene: the hash of identity_toml (no [guard] keys, no run.progress).
std::string case_id(const Scene& scene);

}  // namespace vibrochute
