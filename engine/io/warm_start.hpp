#pragma once
// A run's final state (/final of the run file) and the warm start that continues from it
// (`vibrochute run --from RUN.h5`, scene key run.from).
//
// /final holds what the next step needs: the flowing grains' positions, velocities, spins, forces
// and torques, the open contacts' springs by grain id and the neighbour list's reference positions,
// with a digest of all of it. A warm start puts those flowing grains back on the same base at t = 0:
// time and base motion start afresh (z_b = A sin(omega t) of the new scene), the flowing grains
// shifted by the predecessor's last base offset so that they sit on the base as they sat at its end.
// A file on another base, grain set (ids, radii), N or box is refused (SceneError naming the file).
//
// When the predecessor and the new run both stand on a fixed base with the same forces (contact
// law, gravity, density) and skin, the start is exact: the neighbour list is rebuilt from the
// stored reference and the stored forces are kept, so the warm run continues the predecessor's
// trajectory bit for bit (the same steps as one uninterrupted run). Otherwise the list is built
// afresh and the forces are evaluated at the start, springs read and not advanced, as at any start.
#include <string>
#include <vector>

#include "core/hdf5_file.hpp"
#include "scene/scene.hpp"
#include "setup/bumpy_base.hpp"
#include "sim/simulation.hpp"

namespace vibrochute {

// Writes /final; returns its digest (also its attribute `digest`).
std::string write_final_state(H5File& f, const Simulation& sim);

struct WarmStart {
  std::string path;          // the predecessor's run file (run.from)
  std::string identity;      // its identity (root attribute `identity`)
  std::string digest;        // its /final digest: a successor whose predecessor changed is stale
  double time = 0;           // its final time
  double base_offset = 0;    // z_b at its end: the flowing grains are shifted down by it
  bool exact = false;        // list and forces restored (see above); otherwise rebuilt and evaluated
  std::string exact_reason;  // why not exact (empty when exact)
  Grains grains;             // flowing grains from the file, then the scene's base at rest
  std::vector<NeighborList::OpenContact> contacts;
  std::vector<double> x0, y0, z0;              // neighbour reference, every grain (exact only)
  std::vector<double> fx, fy, fz, tx, ty, tz;  // forces and torques of the flowing grains
};

// Reads and checks scene.run.from against the scene and its base. Throws SceneError(file, "run.from",
// reason) for a missing or foreign file and for another base, grain set, N or box.
WarmStart load_warm_start(const Scene& scene, const BumpyBase& base);

// Starts `sim` (built from w.grains and the scene's physics) from the warm state, in place of setup().
void start_warm(Simulation& sim, const WarmStart& w);

// Root attributes naming the predecessor: from, from_identity, from_digest, from_time,
// from_base_offset, from_start ("exact" or "evaluated: <reason>").
void write_warm_provenance(H5File& f, const WarmStart& w);

// The identity of what a run computes: the hash of its scene (sim/case_id.hpp) with run.from
// replaced by its predecessor's identity, so that the identity of a chain holds every link before it.
std::string run_identity(const Scene& scene, const std::string& predecessor_identity);
// The text run.from takes in an identity: "identity:<id>".
std::string predecessor_key(const std::string& identity);

}  // namespace vibrochute
