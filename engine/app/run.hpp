#pragma once
// `vibrochute run`: base, initial packing, the flow, observers, and the run file.
#include <stdexcept>
#include <string>

#include "scene/scene.hpp"

namespace vibrochute {

struct RunOptions {
  std::string out = "run.h5";
  std::string command_line;
  std::string label = "run";        // prefix of the progress line
  double checkpoint_seconds = 300;  // wall time between checkpoints (OUT.checkpoint); 0: none
  bool ledger = true;               // keep the energy ledger (sim/energy_ledger.hpp): /timeseries columns
  int threads = 1;                  // cores for this case (Simulation::set_threads): the same bits for any count
  bool oversubscribe = false;       // run.engine = lammps: allow more ranks than cores (mpirun --oversubscribe)
  std::string identity = "";        // the run file's `identity` (a campaign's case id); empty: run_identity()
};

// A guard tripped (observe/guards.hpp): the run stopped, OUT was not written.
struct GuardError : std::runtime_error {
  using std::runtime_error::runtime_error;
};
// A stop signal arrived: the checkpoint was written, the same command resumes the run.
struct RunInterrupted : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct RunSummary {
  std::int64_t steps = 0;
  double wall_seconds = 0;
  double steps_per_second = 0;
  double particle_steps_per_second = 0;
  std::size_t n_flowing = 0, n_base = 0;
  std::string kernel;
  std::string steady;         // the sampler's verdict (observe/flow_sampler.hpp)
  std::size_t snapshots = 0;  // depth-profile snapshots taken
};

// Runs the scene and writes OUT (via OUT.partial, renamed when complete). Throws on error; a failed
// run never leaves OUT behind.
RunSummary run_scene(const Scene& scene, const RunOptions& options);

// `vibrochute base`: builds the bumpy base and writes it.
void build_base_file(const Scene& scene, const std::string& out, const std::string& command_line);

}  // namespace vibrochute
