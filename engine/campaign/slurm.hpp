#pragma once
// A campaign on a Slurm cluster: the cases of one or more manifests at a tier as one job array
// (sbatch(1) `--array=1-N%K`) whose task i runs the i-th unfinished case with the very command
// `make fig-N` runs, `vibrochute campaign run-case runs/<tier>/<id>`, into the same result path.
// So the cluster and the workstation share one description of the cases, one identity per case
// and one rule for "finished" (runs/<tier>/<id>/run.h5 exists: written as .partial, renamed).
//
// Each task: takes a lock on its case (a case already running in another task or array is left to
// it), pours its bumpy base if it is missing (under a lock, into a temporary file renamed when
// complete), runs the case in the background and forwards the stop signals to it. Slurm sends
// SIGUSR1 to the batch shell `stop_before` seconds before the time limit (`--signal=B:USR1@…`); the
// run then writes its checkpoint and exits 75, and the task requeues itself (`scontrol requeue`,
// at most `requeue` times); the requeued task resumes from the checkpoint. A cancelled task
// (`scancel`: SIGTERM to every process) checkpoints too and is not requeued: resubmitting the
// campaign resumes it.
#include <string>
#include <vector>

#include "campaign/plan.hpp"

namespace vibrochute {

struct SlurmOptions {
  std::string name;                 // job and folder name; default: the figures and the tier
  std::string out_dir;              // default <root>/slurm/<name>
  int max_running = 0;              // the array's %K; 0: no limit
  std::string partition, account;   // empty: the site's defaults
  std::string time = "auto";        // time limit per task (a Slurm time), or "auto"
  int stop_before = 120;            // seconds before the limit the run is told to checkpoint and stop
  int requeue = 3;                  // automatic requeues of a task stopped by its time limit
  std::vector<std::string> sbatch;  // more sbatch options, one per #SBATCH line (e.g. --mem=2G)
  std::vector<std::string> setup;   // shell lines each task runs first (e.g. module load hdf5)
  std::string binary;               // the vibrochute the tasks run (absolute)
  std::string workdir;              // absolute folder the case paths are relative to (--chdir)
  std::string resubmit;             // the command that resubmits what is left, printed by tasks
};

struct SlurmTask {
  std::string dir;   // runs/<tier>/<id>
  std::string base;  // runs/bases/<id>.h5
};

// Chains (campaign/plan.hpp) go to Slurm as one array per link position: stage 0 runs every chain's
// first case (its fixed-base start, or its first link) and every case of no chain; stage p runs
// every chain's p-th case, with --dependency=aftercorr on stage p - 1: task i (chain i) starts when
// task i of the stage before has succeeded, so chains advance independently and a failed link stops
// only its own chain (--kill-on-invalid-dep=yes cancels the links after it). A chain with an
// unfinished link takes part in every stage up to its length, its finished links as tasks that
// skip at once. A case shared by two chains (their fixed-base start) is run by the first task that
// locks it; the other waits for the lock and then finds it done.
struct SlurmStage {
  std::vector<std::pair<int, SlurmTask>> tasks;  // array index (chain i is index i, from 1), its case
  std::string script_path, script;
};

struct SlurmArray {
  std::string name, job_name;
  std::string out_dir, script_path, cases_path, jobs_path, log_dir;  // absolute
  std::vector<SlurmStage> stages;  // chains: the arrays in order (stage 0's script is script_path)
  std::vector<SlurmTask> tasks;    // the unfinished cases, in manifest order, each case once
  int cases = 0, done = 0;         // distinct cases of the manifests; of those, finished
  long time_seconds = 0;           // the time limit of a task
  std::int64_t ntasks = 1;         // Slurm tasks per array task: the most run.ranks of a case (run.engine = lammps)
  std::string time_note;           // where the time limit comes from
  std::string script;              // the job script
};

// A Slurm time limit ("M", "M:S", "H:M:S", "D-H", "D-H:M", "D-H:M:S", as sbatch --time reads it) in
// seconds, rounded up to whole minutes as Slurm does; throws SceneError naming `option` otherwise.
long parse_slurm_time(const std::string& text, const std::string& option = "--time");
// Seconds as [D-]HH:MM:SS.
std::string format_slurm_time(long seconds);

// Speed assumed when no finished run can be measured (particle-steps per second): about a fifth
// of what one core of the development machine gives, so the first estimate errs long.
inline constexpr double kAssumedParticleStepsPerSecond = 2e6;
// Walltime per task = kTimeSafety x (the largest case's particle-steps / measured speed)
//                     + kTimeOverheadSeconds (start, base pour, file writes) + stop_before.
inline constexpr double kTimeSafety = 2.0;
inline constexpr double kTimeOverheadSeconds = 300.0;

// The array for the plans' unfinished cases; throws SceneError for bad options.
SlurmArray make_slurm_array(const std::vector<Plan>& plans, const SlurmOptions& options);
// Writes the plans' case files, the case list and the script (and creates the log folder).
void write_slurm_array(const std::vector<Plan>& plans, const SlurmArray& array);
// `sbatch --parsable` the script (with chains, each stage's, each after the one before); appends
// "<job id> <UTC time> <tasks> <script>" to jobs.txt per array and returns the job id (with chains,
// the stages' ids separated by blanks). Throws std::runtime_error when sbatch is missing or refuses.
std::string submit_slurm_array(const SlurmArray& array);

}  // namespace vibrochute
