#include "campaign/status.hpp"

#include <signal.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>

#include "core/hdf5_file.hpp"

namespace vibrochute {
namespace fs = std::filesystem;

CaseState case_state(const std::string& dir) {
  if (fs::exists(run_file(dir))) return CaseState::done;
  if (fs::exists(running_file(dir))) {
    std::ifstream in(running_file(dir));
    long pid = 0;
    if (in >> pid && pid > 0 && kill(static_cast<pid_t>(pid), 0) == 0) return CaseState::running;
  }
  if (fs::exists(failed_file(dir))) return CaseState::failed;
  return CaseState::missing;
}

bool is_stale(const std::string& dir, const std::string& predecessor_dir) {
  if (predecessor_dir.empty() || !fs::exists(run_file(dir)) || !fs::exists(run_file(predecessor_dir))) return false;
  try {
    const auto f = H5File::open(run_file(dir)), p = H5File::open(run_file(predecessor_dir));
    const std::string from = f.has_attr("/", "from_digest") ? f.read_string_attr("/", "from_digest") : "";
    return from != p.read_string_attr("/final", "digest");
  } catch (const std::exception&) {
    return true;  // unreadable: run it again
  }
}

CaseState case_state(const ResolvedCase& c) {
  const CaseState s = case_state(c.dir);
  if (c.predecessor.empty()) return s;
  if (s == CaseState::done && is_stale(c.dir, c.predecessor)) return CaseState::stale;
  if (s == CaseState::missing && !fs::exists(run_file(c.predecessor))) return CaseState::waiting;
  return s;
}

const char* state_name(CaseState s) {
  switch (s) {
    case CaseState::done:
      return "done";
    case CaseState::running:
      return "running";
    case CaseState::failed:
      return "failed";
    case CaseState::stale:
      return "stale";
    case CaseState::waiting:
      return "waiting";
    default:
      return "missing";
  }
}

double particle_steps(const Scene& s) { return particle_steps(s, s.run.duration); }

double particle_steps(const Scene& s, double simulated_time) {
  return (static_cast<double>(s.grains.count) + 105.0) * std::ceil(std::min(simulated_time, s.run.duration) / s.run.dt);
}

MeasuredSpeed measured_speed(const std::vector<std::string>& run_files) {
  double sum = 0;
  MeasuredSpeed m;
  for (const auto& path : run_files) {
    try {
      auto f = H5File::open(path);
      const double v = f.read_double_attr("/", "particle_steps_per_second");
      if (!(v > 0)) continue;
      sum += v;
      ++m.runs;
    } catch (const std::exception&) {
    }
  }
  if (m.runs > 0) m.particle_steps_per_second = sum / m.runs;
  return m;
}

CampaignStatus campaign_status(const Plan& plan) {
  CampaignStatus st;
  st.figure = plan.manifest.figure;
  st.tier = plan.tier.name;
  std::vector<std::string> finished;
  // Simulated time the finished runs lasted, by kind (0 fixed, 1 vibrated): their verdict + sampling.
  double lasted[2] = {0, 0};
  int counted[2] = {0, 0};
  std::vector<const ResolvedCase*> open;
  std::vector<CaseState> open_state;
  for (const ResolvedCase* cp : cases_to_run(plan)) {
    const ResolvedCase& c = *cp;
    const CaseState s = case_state(c);
    switch (s) {
      case CaseState::done: {
        ++st.done;
        try {
          auto f = H5File::open(run_file(c.dir));
          st.wall_seconds_done += f.read_double_attr("/", "wall_seconds");
          if (f.has_attr("/steady", "verdict") && f.read_string_attr("/steady", "verdict") == "steady") ++st.steady;
          const int kind = c.scene.vibrated() ? 1 : 0;
          lasted[kind] += f.read_double_attr("/final", "time");
          ++counted[kind];
        } catch (const std::exception&) {
        }
        finished.push_back(run_file(c.dir));
        break;
      }
      case CaseState::running:
        ++st.running;
        break;
      case CaseState::failed:
        ++st.failed;
        break;
      case CaseState::missing:
        ++st.missing;
        break;
      case CaseState::stale:
        ++st.stale;
        break;
      case CaseState::waiting:
        ++st.waiting;
        break;
    }
    if (s != CaseState::done) open.push_back(&c), open_state.push_back(s);
  }
  double work_left = 0;
  std::map<std::string, double> left_of;  // case folder -> its work left (0 when done)
  for (std::size_t k = 0; k < open.size(); ++k) {
    const Scene& scene = open[k]->scene;
    const int kind = scene.vibrated() ? 1 : 0;
    const double length = counted[kind] ? lasted[kind] / counted[kind] : scene.run.duration;
    const double w = (open_state[k] == CaseState::running ? 0.5 : 1.0) * particle_steps(scene, length);
    work_left += w;
    left_of[open[k]->dir] = w;
  }
  // A chain runs one link after another: its work left bounds the time from below, however many cores.
  double chain_left = 0;
  for (const auto& chain : plan.chains) {
    double w = 0;
    for (const auto& dir : chain) w += left_of[dir];
    chain_left = std::max(chain_left, w);
  }
  st.chains = static_cast<int>(plan.chains.size());
  if (const auto speed = measured_speed(finished); speed.runs > 0) {
    st.seconds_left = work_left / speed.particle_steps_per_second;
    if (st.chains > 0) st.chain_seconds_left = chain_left / speed.particle_steps_per_second;
  } else if (work_left == 0) {
    st.seconds_left = 0;
    if (st.chains > 0) st.chain_seconds_left = 0;
  }
  return st;
}

}  // namespace vibrochute
