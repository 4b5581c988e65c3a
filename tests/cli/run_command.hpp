#pragma once
// The CLI tests' way to run the binary: `vibrochute ARGS 2>&1`, its exit code and output.
#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <string>

namespace vibrochute::testing {

struct Result {
  int code;
  std::string output;
};

inline Result run(const std::string& args) {
  const std::string cmd = std::string(VIBROCHUTE_BINARY) + " " + args + " 2>&1";
  FILE* pipe = popen(cmd.c_str(), "r");
  std::string out;
  std::array<char, 4096> buf{};
  while (pipe && fgets(buf.data(), buf.size(), pipe)) out += buf.data();
  const int status = pclose(pipe);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, out};
}

}  // namespace vibrochute::testing
