#pragma once
// The bumpy base in HDF5: /base/position (N x 3, at rest), /base/radius, with its build facts.
#include <string>

#include "core/hdf5_file.hpp"
#include "io/provenance.hpp"
#include "setup/bumpy_base.hpp"

namespace vibrochute {

void write_base_group(H5File& f, const BumpyBase& base);
void write_base_file(const std::string& path, const BumpyBase& base, const Scene& scene, const Provenance& p);
// Throws SceneError naming base.file when the file is missing or is not a base.
BumpyBase read_base_file(const std::string& path);

}  // namespace vibrochute
