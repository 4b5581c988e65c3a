#pragma once
// Where a campaign stands: cases done, running, failed, missing, and the time left from the
// measured speed of the finished runs.
#include <string>
#include <vector>

#include "campaign/plan.hpp"

namespace vibrochute {

enum class CaseState { done, running, failed, missing };

CaseState case_state(const std::string& dir);
const char* state_name(CaseState s);

struct CampaignStatus {
  std::string figure, tier;
  int done = 0, running = 0, failed = 0, missing = 0;
  double wall_seconds_done = 0;     // summed cost of the finished cases
  double seconds_left = -1;         // estimated from the measured particle-steps/s; -1 if unknown
};

CampaignStatus campaign_status(const Plan& plan);

// Files of a case folder.
inline std::string run_file(const std::string& dir) { return dir + "/run.h5"; }
inline std::string failed_file(const std::string& dir) { return dir + "/failed.log"; }
inline std::string running_file(const std::string& dir) { return dir + "/running.pid"; }

}  // namespace vibrochute
