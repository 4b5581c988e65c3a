#pragma once
// The physics version: which trajectories this engine computes. It changes whenever any trajectory
// changes a bit (a law, the integrator, the order of a sum, the base pour, the initial packing),
// and only then. tests/cli/physics_version_test.cpp keeps it honest: it reruns two short reference
// runs and compares their final-state digests with tests/data/physics-version.txt, so a change that
// alters trajectories fails there until this number is bumped and the digests stored anew. Run files
// carry it (`/` physics_version), figure tables name the versions of their runs, and the published
// results (results/paper/PROVENANCE) must match it (`make test`, results.published).
namespace vibrochute {
inline constexpr int kPhysicsVersion = 1;
}  // namespace vibrochute
