#pragma once
// The per-snapshot bin sums of a run in its HDF5 file (group /samples; docs/hdf5-layout.md), so that
// `vibrochute reduce` can recompute every profile without rerunning.
#include <string>

#include "core/hdf5_file.hpp"
#include "observe/depth_profile.hpp"

namespace vibrochute {

void write_samples(H5File& f, const ProfileSamples& s, const std::string& group = "/samples");
ProfileSamples read_samples(const H5File& f, const std::string& group = "/samples");

}  // namespace vibrochute
