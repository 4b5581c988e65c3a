#pragma once
// Filled in at every build by cmake/version.cmake.
namespace vibrochute {
const char* engine_version();
const char* git_hash();
bool git_dirty();
}  // namespace vibrochute
