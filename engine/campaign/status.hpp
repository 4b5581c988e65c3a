#pragma once
// Where a campaign stands: cases done (and how many of them were sampled after a steady verdict),
// running, failed, missing, and the time left. A run lasts until its verdict plus its sampling, not
// run.duration: the time left takes each unfinished case's length from the finished cases of its kind
// (fixed or vibrated base: the mean simulated time they ran), and the speed from their particle-steps/s.
#include <string>
#include <vector>

#include "campaign/plan.hpp"

namespace vibrochute {

// stale: a chain link whose predecessor's final state is not the one it started from (the
// predecessor was rerun with another result): it runs again. waiting: a link not run yet whose
// predecessor has not finished.
enum class CaseState { done, running, failed, missing, stale, waiting };

CaseState case_state(const std::string& dir);
// With the case's chain: done links may be stale, missing ones waiting.
CaseState case_state(const ResolvedCase& c);
const char* state_name(CaseState s);
// A finished chain link whose run file records another predecessor digest than its predecessor's
// run file now holds (false when either file is missing or the case has no predecessor).
bool is_stale(const std::string& dir, const std::string& predecessor_dir);

struct CampaignStatus {
  std::string figure, tier;
  int done = 0, running = 0, failed = 0, missing = 0, stale = 0, waiting = 0;
  int steady = 0;                  // done cases sampled after a steady verdict (the rest: bound, fixed, ...)
  double wall_seconds_done = 0;    // summed cost of the finished cases
  double seconds_left = -1;        // estimated from the measured particle-steps/s; -1 if unknown
  int chains = 0;                  // chains (sub-chains) of the plan
  double chain_seconds_left = -1;  // the longest chain's work left at that speed (a lower bound of the time)
};

CampaignStatus campaign_status(const Plan& plan);

// Particle-steps a case needs: (flowing + base grains) x steps; the base count is estimated.
double particle_steps(const Scene& s);
// The same for a run that lasts `simulated_time` (sqrt(d/g)) instead of run.duration.
double particle_steps(const Scene& s, double simulated_time);

// The mean speed (particle-steps per wall second) recorded in finished run files; the files that
// cannot be read are left out, `runs` says how many counted.
struct MeasuredSpeed {
  double particle_steps_per_second = 0;
  int runs = 0;
};
MeasuredSpeed measured_speed(const std::vector<std::string>& run_files);

// Files of a case folder.
inline std::string run_file(const std::string& dir) { return dir + "/run.h5"; }
inline std::string failed_file(const std::string& dir) { return dir + "/failed.log"; }
inline std::string running_file(const std::string& dir) { return dir + "/running.pid"; }

}  // namespace vibrochute
