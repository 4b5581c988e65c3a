#include "app/lammps_process.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <stdexcept>
#include <thread>

namespace vibrochute {

LammpsCommand lammps_command(const std::string& lmp, const std::string& mpirun, const std::string& stdbuf, int ranks,
                             bool oversubscribe, const std::string& log) {
  LammpsCommand c;
  if (ranks > 1) {
    c.argv = {mpirun, "-np", std::to_string(ranks)};
    if (oversubscribe) c.argv.push_back("--oversubscribe");
  }
  // -nocite: no log.cite beside the run; -echo none: the screen carries answers, not the commands.
  // lmp alone writes its screen fully buffered into a pipe (a `print` does not flush it), so its answers would
  // never come: stdbuf (coreutils) makes it line-buffered. Under mpirun, Open MPI forwards rank 0's lines as they come.
  if (ranks <= 1) c.argv = {stdbuf, "-oL"};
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
  in_ = to_child[1];
  out_ = from_child[0];
  // The banner ("LAMMPS (7 Jan 2022)") comes before the first answer (MPI's own notes may come first).
  execute("");
  if (version_.empty()) fail("no LAMMPS banner before its first answer");
}

LammpsProcess::~LammpsProcess() {
  if (in_ >= 0) {
    try {
      write_all("quit\n");
    } catch (...) {  // it has ended already
    }
    close(in_);  // the end of its input ends LAMMPS too
  }
  if (out_ >= 0) close(out_);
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

bool LammpsProcess::next_line(std::string& line) {
  for (;;) {
    if (const auto nl = pending_.find('\n'); nl != std::string::npos) {
      line = pending_.substr(0, nl);
      pending_.erase(0, nl + 1);
      if (!line.empty() && line.back() == '\r') line.pop_back();
      last_.push_back(line);
      if (last_.size() > 12) last_.pop_front();
      return true;
    }
    char buf[65536];
    const ssize_t n = read(out_, buf, sizeof buf);
    if (n < 0 && errno == EINTR) continue;  // a signal: the driver checkpoints after this command
    if (n <= 0) {
      if (pending_.empty()) return false;
      pending_ += '\n';  // a last line without its newline
      continue;
    }
    pending_.append(buf, static_cast<std::size_t>(n));
  }
}

std::string LammpsProcess::read_line() {
  std::string line;
  if (!next_line(line)) fail("LAMMPS ended");
  return line;
}

void LammpsProcess::write_all(const std::string& text) {
  std::size_t done = 0;
  while (done < text.size()) {
    const ssize_t n = write(in_, text.data() + done, text.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) throw std::runtime_error("lammps: cannot send commands (LAMMPS ended?)");
    done += static_cast<std::size_t>(n);
  }
}

void LammpsProcess::fail(const std::string& what) {
  // LAMMPS writes "ERROR: ..." and "Last command: ..." before it ends: read what is left of them.
  std::string line;
  for (int i = 0; i < 20 && next_line(line); ++i) {
  }
  std::string text = what + "; its last lines (log " + log_ + "):";
  for (const auto& l : last_) text += "\n    " + l;
  throw std::runtime_error("lammps: " + text);
}

void LammpsProcess::execute(const std::string& commands) { query(commands, ""); }

std::string LammpsProcess::query(const std::string& commands, const std::string& prefix) {
  const std::string marker = "@vibrochute " + std::to_string(++marker_);
  std::string text = commands;
  if (!text.empty() && text.back() != '\n') text += '\n';
  text += "print \"" + marker + "\"\n";
  try {
    write_all(text);
  } catch (const std::exception& e) {
    fail(e.what());
  }
  std::string answer;
  for (;;) {
    const std::string line = read_line();
    if (line == marker) return answer;
    if (version_.empty() && line.rfind("LAMMPS (", 0) == 0) version_ = line;
    if (!prefix.empty() && answer.empty() && line.rfind(prefix, 0) == 0) answer = line.substr(prefix.size());
    if (line.rfind("ERROR", 0) == 0) fail(line);
  }
}

}  // namespace vibrochute
