#pragma once
// Provenance written into every output file: what made it, from what, when.
#include <string>

#include "core/hdf5_file.hpp"
#include "scene/scene.hpp"

namespace vibrochute {

struct Provenance {
  std::string command_line;
  std::string kind;  // "run" | "base"
};

void write_provenance(H5File& f, const Scene& scene, const Provenance& p);
std::string utc_now();

}  // namespace vibrochute
