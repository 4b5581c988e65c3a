#pragma once
// The XDMF sidecar of a run file's frames (io/frames.hpp): light XML that points into the HDF5
// arrays, so ParaView opens `run.xdmf` as a time series. Each time step is a spatial collection of
// two point sets, `flowing` and `base` (Polyvertex topology), with the attributes radius, id and
// velocity, and angular_velocity for the flowing grains; every per-frame array is one frame of the
// (frames x grains x 3) arrays of /frames, selected by Xdmf 3's inline hyperslab. Readers: ParaView's
// Xdmf3 readers (what `paraview run.xdmf` and OpenDataFile pick; tests/cli/paraview_reads_frames.py);
// ParaView's legacy "XDMF Reader" (Xdmf 2) does not know that syntax.
#include <string>

#include "io/frames.hpp"

namespace vibrochute {

// The sidecar's path: RUN with its extension replaced by .xdmf (run.h5 -> run.xdmf).
std::string xdmf_path(const std::string& run_file);

// Writes the sidecar of `frames` (read from any file) as `out` (via out.partial), pointing at the
// HDF5 file `h5_name` relative to the sidecar's folder.
void write_xdmf(const FrameReader& frames, const std::string& h5_name, const std::string& out);

}  // namespace vibrochute
