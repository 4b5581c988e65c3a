#pragma once
// LAMMPS as a co-process (app/lammps_run.cpp drives it): `lmp` (or `mpirun -np R lmp`) reading its
// commands from a pipe on stdin, its screen on a pipe to us. Open MPI hands stdin to rank 0, which
// reads and broadcasts each command line (LAMMPS's Input::file), so the driver speaks to every rank.
// A command is answered by a marker line the driver asks LAMMPS to print after it (`print`), so the
// driver knows when LAMMPS has done what it was told; an ERROR line or the end of the pipe is a failure
// carrying LAMMPS's last lines. The co-process runs in its own process group, so a Ctrl-C or a stop
// signal reaches the driver only, which checkpoints and then ends LAMMPS itself.
#include <deque>
#include <string>
#include <vector>

namespace vibrochute {

struct LammpsCommand {
  std::vector<std::string> argv;  // the program and its arguments
  std::string log;                // LAMMPS's log file
};

// `mpirun -np R [--oversubscribe] lmp ...` (R > 1), else `stdbuf -oL lmp ...`. `lmp`, `mpirun`, `stdbuf`: paths.
LammpsCommand lammps_command(const std::string& lmp, const std::string& mpirun, const std::string& stdbuf, int ranks,
                             bool oversubscribe, const std::string& log);

class LammpsProcess {
 public:
  // Starts the co-process in `dir` and waits for its first answer and LAMMPS's banner (its version line).
  LammpsProcess(const LammpsCommand& command, const std::string& dir);
  ~LammpsProcess();  // ends it: `quit` on stdin, then SIGTERM to its group if it lingers
  LammpsProcess(const LammpsProcess&) = delete;
  LammpsProcess& operator=(const LammpsProcess&) = delete;

  // Sends one or more command lines and waits until LAMMPS has run them all. Throws std::runtime_error
  // with LAMMPS's last lines when it reports an ERROR or ends.
  void execute(const std::string& commands);
  // The same, returning the first screen line that starts with `prefix` (a `print` among the commands).
  std::string query(const std::string& commands, const std::string& prefix);
  // The banner's version, e.g. "LAMMPS (7 Jan 2022)".
  const std::string& version() const { return version_; }

 private:
  // The next screen line; throws at the end of the pipe. Raw reads that retry when a signal interrupts
  // them: a stop signal arrives while the driver waits for LAMMPS, and the run must go on to checkpoint.
  std::string read_line();
  bool next_line(std::string& line);  // false at the end of the pipe
  void write_all(const std::string& text);
  [[noreturn]] void fail(const std::string& what);
  int pid_ = -1;
  int in_ = -1;          // LAMMPS's stdin
  int out_ = -1;         // LAMMPS's screen
  std::string pending_;  // read from the screen, not yet a whole line
  std::string version_, log_;
  std::deque<std::string> last_;  // the screen's last lines, for errors
  long marker_ = 0;
};

}  // namespace vibrochute
