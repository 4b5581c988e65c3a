#include "app/progress.hpp"

#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <ctime>

namespace vibrochute {

double process_cpu_seconds() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

std::string format_duration(double s) {
  if (!std::isfinite(s) || s < 0) return "--:--";
  const long total = std::lround(s);
  char buf[32];
  if (total >= 3600)
    std::snprintf(buf, sizeof buf, "%ldh%02ldm", total / 3600, (total / 60) % 60);
  else
    std::snprintf(buf, sizeof buf, "%ldm%02lds", total / 60, total % 60);
  return buf;
}

ProgressLine::ProgressLine(const std::string& label, double total, const std::string& mode)
    : label_(label),
      total_(total),
      enabled_(mode == "on" || (mode == "auto" && isatty(STDERR_FILENO))),
      lines_(mode == "lines"),
      start_(std::chrono::steady_clock::now()),
      last_(start_) {
  if (lines_) enabled_ = true;
}

ProgressLine::~ProgressLine() {
  if (drawn_) std::fputc('\n', stderr);
}

void ProgressLine::update(double done, double steps_per_s, bool force) {
  if (!enabled_) return;
  const auto now = std::chrono::steady_clock::now();
  const double every = lines_ ? 30.0 : 0.5;  // a log under make -j gets a line every 30 s
  if (!force && std::chrono::duration<double>(now - last_).count() < every) return;
  last_ = now;
  const double elapsed = std::chrono::duration<double>(now - start_).count();
  const double frac = total_ > 0 ? done / total_ : 1.0;
  const double eta = frac > 0 ? elapsed * (1 - frac) / frac : NAN;
  std::fprintf(stderr, "%s%s t = %.2f / %.2f [%5.1f%%]  %.0f steps/s  elapsed %s  ETA %s   %s", lines_ ? "" : "\r",
               label_.c_str(), done, total_, 100 * frac, steps_per_s, format_duration(elapsed).c_str(),
               format_duration(eta).c_str(), lines_ ? "\n" : "");
  std::fflush(stderr);
  drawn_ = !lines_;
}

void ProgressLine::finish(const std::string& summary) {
  if (!enabled_) return;
  std::fprintf(stderr, "%s%s %s\n", lines_ ? "" : "\r", label_.c_str(), summary.c_str());
  drawn_ = false;
}

}  // namespace vibrochute
