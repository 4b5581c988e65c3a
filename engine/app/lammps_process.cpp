#include "app/lammps_process.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstdlib>
#include <cstring>
#include <stdexcept>
#include <thread>

namespace vibrochute {

LammpsCommand lammps_command(const std::string& lmp, const std::string& mpirun, int ranks, bool oversubscribe,
                             const std::string& log) {
  LammpsCommand c;
  if (ranks > 1) {
    c.argv = {mpirun, "-np", std::to_string(ranks)};
    if (oversubscribe) c.argv.push_back("--oversubscribe");
  }
  // -nocite: no log.cite beside the run; -echo none: the screen carries answers, not the commands.
  c.argv.push_back(lmp);
  for (const char* a : {"-nocite", "-echo", "none", "-log"}) c.argv.emplace_back(a);
  c.argv.push_back(log);
  c.log = log;
  return c;
}

LammpsProcess::LammpsProcess(const LammpsCommand& command, const std::string& dir) : log_(command.log) {
  std::signal(SIGPIPE, SIG_IGN);  // a co-process that died is reported by a failed write, not a dead driver
  int to_child[2], from_child[2];
  if (pipe2(to_child, O_CLOEXEC) != 0 || pipe2(from_child, O_CLOEXEC) != 0)
    throw std::runtime_error(std::string("lammps: pipe: ") + std::strerror(errno));
  std::vector<char*> argv;
  for (const auto& a : command.argv) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  pid_ = fork();
  if (pid_ < 0) throw std::runtime_error(std::string("lammps: fork: ") + std::strerror(errno));
  if (pid_ == 0) {
    setpgid(0, 0);  // its own group: the terminal's Ctrl-C and the driver's stop signals stay with the driver
    dup2(to_child[0], 0);
    dup2(from_child[1], 1);
    dup2(from_child[1], 2);
    if (chdir(dir.c_str()) != 0) _exit(126);
    // Open MPI refuses root unless told (containers, CI machines run as root); other MPIs ignore these.
    if (geteuid() == 0) {
      setenv("OMPI_ALLOW_RUN_AS_ROOT", "1", 0);
      setenv("OMPI_ALLOW_RUN_AS_ROOT_CONFIRM", "1", 0);
    }
    execvp(argv[0], argv.data());
    std::fprintf(stderr, "ERROR: cannot start %s: %s\n", argv[0], std::strerror(errno));
    _exit(127);
  }
  setpgid(pid_, pid_);
  close(to_child[0]);
  close(from_child[1]);
  in_ = fdopen(to_child[1], "w");
  out_ = fdopen(from_child[0], "r");
  // The banner: "LAMMPS (7 Jan 2022)" (MPI's own notes may come first).
  for (;;) {
    const std::string line = read_line();
    if (line.rfind("LAMMPS (", 0) == 0) {
      version_ = line;
      break;
    }
    if (line.rfind("ERROR", 0) == 0) fail(line);
  }
}

LammpsProcess::~LammpsProcess() {
  if (in_) {
    std::fputs("quit\n", in_);
    std::fclose(in_);  // the end of its input ends LAMMPS too
  }
  if (out_) std::fclose(out_);
  if (pid_ <= 0) return;
  for (int i = 0; i < 200; ++i) {  // 10 s to finish, then its whole group is ended
    if (waitpid(pid_, nullptr, WNOHANG) == pid_) return;
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  kill(-pid_, SIGTERM);
  std::this_thread::sleep_for(std::chrono::seconds(1));
  kill(-pid_, SIGKILL);
  waitpid(pid_, nullptr, 0);
}

std::string LammpsProcess::read_line() {
  char* buf = nullptr;
  std::size_t cap = 0;
  const ssize_t n = getline(&buf, &cap, out_);
  if (n < 0) {
    std::free(buf);
    fail("LAMMPS ended");
  }
  std::string line(buf, static_cast<std::size_t>(n));
  std::free(buf);
  while (!line.empty() && (line.back() == '\n' || line.back() == '\r')) line.pop_back();
  last_.push_back(line);
  if (last_.size() > 12) last_.pop_front();
  return line;
}

void LammpsProcess::fail(const std::string& what) {
  // LAMMPS writes "ERROR: ..." and "Last command: ..." before it ends: read what is left of them.
  std::string text = what;
  char* buf = nullptr;
  std::size_t cap = 0;
  for (int i = 0; i < 20 && out_ && getline(&buf, &cap, out_) >= 0; ++i) {
    last_.push_back(buf);
    while (!last_.back().empty() && last_.back().back() == '\n') last_.back().pop_back();
    if (last_.size() > 12) last_.pop_front();
  }
  std::free(buf);
  text += "; its last lines (log " + log_ + "):";
  for (const auto& l : last_) text += "\n    " + l;
  throw std::runtime_error("lammps: " + text);
}

void LammpsProcess::execute(const std::string& commands) {
  const std::string marker = "@vibrochute " + std::to_string(++marker_);
  std::string text = commands;
  if (!text.empty() && text.back() != '\n') text += '\n';
  text += "print \"" + marker + "\"\n";
  if (std::fputs(text.c_str(), in_) < 0 || std::fflush(in_) != 0) fail("cannot send commands (LAMMPS ended?)");
  for (;;) {
    const std::string line = read_line();
    if (line == marker) return;
    if (line.rfind("ERROR", 0) == 0) fail(line);
  }
}

}  // namespace vibrochute
