#pragma once
// A campaign manifest of a test's own: a temporary file (one folder per process and tag) beside a
// copy of the paper scene, so that its `scene = "scenes/paper.toml"` resolves.
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

inline std::string temp_manifest(const std::string& tag, const std::string& name, const std::string& body) {
  namespace fs = std::filesystem;
  const auto dir = fs::temp_directory_path() / ("vibrochute_" + tag + "_" + std::to_string(getpid()));
  fs::create_directories(dir / "scenes");
  fs::copy_file(VIBROCHUTE_SOURCE_DIR "/campaigns/scenes/paper.toml", dir / "scenes/paper.toml",
                fs::copy_options::overwrite_existing);
  const auto path = (dir / name).string();
  std::ofstream(path) << "figure = \"" << name << "\"\nscene = \"scenes/paper.toml\"\n" << body;
  return path;
}
