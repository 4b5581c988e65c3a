#pragma once
// Usage errors at the command line: every one exits 2 with one line in the form all bad input takes
// (README, "Units and scene keys": `error: WHAT: reason`, WHAT the file or the option), instead of
// CLI11's own exit codes (105 for a failed check, 106 a missing option, 109 an unexpected argument).
#include <CLI/CLI.hpp>
#include <cstdio>
#include <filesystem>
#include <sstream>
#include <string>

#include "scene/scene.hpp"

namespace vibrochute {

inline constexpr int kUsageExit = 2;

// The path names an existing regular file; else a SceneError naming it ("no such file", "is a
// folder"), which every command turns into exit 2. `what` says which file it should have been.
inline void require_file(const std::string& path, const std::string& what) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) throw SceneError(path, "", "is a folder, not " + what);
  if (!std::filesystem::is_regular_file(path, ec)) throw SceneError(path, "", "no such file (" + what + ")");
}

inline void require_folder(const std::string& path, const std::string& what) {
  std::error_code ec;
  if (!std::filesystem::is_directory(path, ec))
    throw SceneError(path, "",
                     (std::filesystem::exists(path, ec) ? "not a folder (" : "no such folder (") + what + ")");
}

// The deepest subcommand the command line reached, and its name: "vibrochute campaign plan".
inline const CLI::App* reached(const CLI::App& app, std::string* path) {
  *path = "vibrochute";
  const CLI::App* at = &app;
  while (!at->get_subcommands().empty()) {
    at = at->get_subcommands().front();
    *path += " " + at->get_name();
  }
  return at;
}

// CLI11's message reworded as `WHAT: reason`.
inline std::string usage_message(const CLI::App& at, const CLI::ParseError& e) {
  const std::string what = e.what();
  if (const auto colon = what.find("not expected: "); colon != std::string::npos) {
    // CLI11 lists the unexpected arguments last first.
    std::vector<std::string> words;
    std::istringstream in(what.substr(colon + 14));
    for (std::string w; in >> w;) words.insert(words.begin(), w);
    std::string args;
    for (const auto& w : words) args += (args.empty() ? "" : " ") + w;
    return args + ": not an option or argument of this command";
  }
  if (e.get_name() == "RequiredError") {  // "--makefile is required", "A subcommand is required"
    if (what.rfind("A subcommand", 0) == 0) {
      const auto left = at.remaining();
      return left.empty() ? "a subcommand is required" : left.front() + ": no such subcommand";
    }
    const auto at_required = what.rfind(" is required");
    if (at_required != std::string::npos) return what.substr(0, at_required) + ": required";
  }
  return what;  // ValidationError, ConversionError, ArgumentMismatch: already "NAME: reason"
}

// Handles an exception of CLI11's parse: --help and --version print and exit 0, a subcommand's own
// exit code (CLI::RuntimeError, its message already printed) passes through, everything else is a
// usage error: one line on stderr, exit 2.
inline int exit_on_parse_error(const CLI::App& app, const CLI::ParseError& e) {
  const std::string name = e.get_name();
  if (name == "CallForHelp" || name == "CallForAllHelp" || name == "CallForVersion" || name == "RuntimeError" ||
      e.get_exit_code() == 0)
    return app.exit(e);
  std::string cmd;
  const CLI::App* at = reached(app, &cmd);
  std::fprintf(stderr, "error: %s (`%s --help` lists the options)\n", usage_message(*at, e).c_str(), cmd.c_str());
  return kUsageExit;
}

}  // namespace vibrochute
