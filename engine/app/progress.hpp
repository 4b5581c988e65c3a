#pragma once
// A one-line progress report on stderr (simulated time, speed, ETA), redrawn at most twice a second;
// and what a run costs.
#include <chrono>
#include <string>

namespace vibrochute {

class ProgressLine {
 public:
  // mode: "auto" (only when stderr is a terminal), "on", "off", "lines" (a full line every 30 s,
  // for logs and parallel campaigns).
  ProgressLine(const std::string& label, double total, const std::string& mode);
  ~ProgressLine();
  void update(double done, double steps_per_s, bool force = false);
  void finish(const std::string& summary);
  bool enabled() const { return enabled_; }

 private:
  std::string label_;
  double total_;
  bool enabled_;
  bool drawn_ = false;
  bool lines_ = false;
  std::chrono::steady_clock::time_point start_, last_;
};

std::string format_duration(double seconds);

// CPU time of the process (every thread): the cost measure that other jobs on the machine do not inflate.
double process_cpu_seconds();
// What a run has cost so far, carried across its checkpoints.
struct RunCosts {
  double wall_seconds = 0, cpu_seconds = 0;
};

}  // namespace vibrochute
