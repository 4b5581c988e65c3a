#include "app/run_checkpoint.hpp"

#include <cstdio>
#include <filesystem>
#include <stdexcept>

#include "io/checkpoint.hpp"

namespace vibrochute {
namespace {
constexpr const char* kFormat = "vibrochute-checkpoint-1";
}  // namespace

void write_run_checkpoint(const std::string& path, const std::string& scene_text, const RunCosts& costs,
                          const Simulation& sim, RunObservers& observers) {
  const std::string partial = path + ".partial";
  {
    auto f = H5File::create(partial);
    f.attr("/", "format", std::string(kFormat));
    f.attr("/", "scene", scene_text);
    f.attr("/", "wall_seconds", costs.wall_seconds);
    f.attr("/", "cpu_seconds", costs.cpu_seconds);
    write_simulation_state(f, "/state", sim);
    observers.save(f);
  }
  std::filesystem::rename(partial, path);
}

std::optional<RunCosts> resume_run(const std::string& path, const std::string& scene_text, Simulation& sim,
                                   RunObservers& observers) {
  if (!std::filesystem::exists(path)) return std::nullopt;
  std::optional<H5File> f;
  try {
    f.emplace(H5File::open(path));
    if (!f->has_attr("/", "format") || f->read_string_attr("/", "format") != kFormat) {
      std::fprintf(stderr, "warning: %s is not a checkpoint: starting over\n", path.c_str());
      return std::nullopt;
    }
    if (f->read_string_attr("/", "scene") != scene_text) {
      std::fprintf(stderr, "warning: %s belongs to another scene: starting over\n", path.c_str());
      return std::nullopt;
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "warning: unreadable checkpoint %s (%s): starting over\n", path.c_str(), e.what());
    return std::nullopt;
  }
  // From here on sim and observers change: a checkpoint that fails half-read cannot be started over from.
  RunCosts before;
  try {
    read_simulation_state(*f, "/state", sim);
    observers.load(*f);
    before.wall_seconds = f->read_double_attr("/", "wall_seconds");
    before.cpu_seconds = f->has_attr("/", "cpu_seconds") ? f->read_double_attr("/", "cpu_seconds") : 0.0;
  } catch (const std::exception& e) {
    throw std::runtime_error(path + ": a damaged checkpoint of this scene (" + e.what() +
                             "): remove it to start the run over");
  }
  observers.retime(sim);
  return before;
}

}  // namespace vibrochute
