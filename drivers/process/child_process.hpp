// A child program: argv, where its stdout and stderr go (files, or a pipe
// this process reads lines from), its exit status, and making sure it is
// gone when the object is. POSIX fork/exec, no shell (see shell_quote.hpp
// for building a `/bin/sh -c` line). Used by the runner (plant, controller,
// sweep cells) and by the vcan tests (candump, cansend, ip, emulators).
// Nothing here may run in the cycle: it allocates, forks and sleeps.
#pragma once

#include <chrono>
#include <optional>
#include <string>
#include <vector>

namespace hil::process {

/// Where a child's streams go and how it is started.
struct ChildOptions {
  /// stdout to this file (truncated); empty: a pipe read with read_line(s).
  std::string stdout_path;
  /// stderr to this file (truncated; the same file as stdout when the paths
  /// are equal); empty: wherever stdout goes.
  std::string stderr_path;
  /// stdout and stderr stay this process's (the paths above are ignored).
  bool inherit_output = false;
  /// Working directory of the child; empty: this process's.
  std::string cwd;
  /// Look argv[0] up in PATH when it has no '/' (like execvp).
  bool search_path = false;
  /// The child leads its own process group, so a Ctrl-C at the terminal
  /// reaches only this process, which then stops its children in order.
  bool own_process_group = true;
};

class ChildProcess {
 public:
  /// Starts argv[0] with `argv` as `options` says. `name` labels errors.
  /// Throws std::runtime_error naming the program when it cannot be found
  /// or executed, or when a file, pipe or fork fails.
  ChildProcess(std::string name, std::vector<std::string> argv, const ChildOptions& options);
  /// The runner's form: argv[0] is a path; stderr to `stderr_path`, stdout
  /// to `stdout_path` (the same file when equal) or to a pipe when empty.
  ChildProcess(std::string name, std::vector<std::string> argv, const std::string& stderr_path,
               const std::string& stdout_path = {});
  /// A still running child gets terminate(1 s).
  ~ChildProcess();
  ChildProcess(const ChildProcess&) = delete;
  ChildProcess& operator=(const ChildProcess&) = delete;

  const std::string& name() const { return name_; }
  int pid() const { return pid_; }

  /// Non-blocking: the exit status if the child has ended (exit code, or
  /// 128 + signal number when killed by a signal).
  std::optional<int> poll();
  /// True while the child has not ended (reaps it when it has).
  bool running() { return !poll(); }
  /// Waits up to `timeout` for the child to end; nullopt if it has not.
  std::optional<int> wait_for(std::chrono::milliseconds timeout);
  /// Sends `sig`; if the child has not ended after `grace`, SIGKILL. Returns
  /// the exit status (-1 if even SIGKILL did not end it within 2 s).
  int stop(int sig, std::chrono::milliseconds grace);
  /// stop(SIGTERM, grace).
  int terminate(std::chrono::milliseconds grace = std::chrono::milliseconds(3000));
  /// Sends a signal without waiting (nothing once the child has ended).
  void signal(int sig);

  /// Complete lines read so far from the stdout pipe (non-blocking).
  std::vector<std::string> read_lines();
  /// The next line from the stdout pipe (without '\n'), or nullopt at end of
  /// file or when no full line arrived within `timeout`.
  std::optional<std::string> read_line(std::chrono::milliseconds timeout);
  /// Everything on the stdout pipe until end of file or `timeout`,
  /// including a last line without '\n'.
  std::string read_all(std::chrono::milliseconds timeout);
  /// True once the stdout pipe reached end of file (every writer closed it).
  bool at_eof() const { return eof_; }

  /// Last `max_lines` lines of the child's stderr file, each prefixed with
  /// "  | " (for error reports); empty when stderr is not a file.
  std::string stderr_tail(std::size_t max_lines = 15) const;

  /// Human description of an exit status ("exit 1", "killed by SIGSEGV").
  static std::string describe_status(int status);

 private:
  bool fill_buffer();
  std::optional<std::string> take_line();

  std::string name_;
  std::string stderr_path_;
  int pid_ = -1;
  int stdout_fd_ = -1;
  bool eof_ = false;
  std::string partial_;
  std::optional<int> status_;
};

/// What run() saw: the exit status and everything the program printed.
struct RunResult {
  int status = -1;
  std::string output;  ///< stdout and stderr together
  bool timed_out = false;
};

/// Runs `argv` (argv[0] searched in PATH) to completion with stdout and
/// stderr on one pipe; after `timeout` it is terminated and `timed_out` is
/// set. Throws std::runtime_error when the program cannot be started.
RunResult run(std::vector<std::string> argv,
              std::chrono::milliseconds timeout = std::chrono::seconds(20));

/// The whole text of a file ("" when it cannot be read).
std::string read_text(const std::string& path);

/// The path of `program`: itself when it contains '/', else the first
/// executable PATH entry. Throws std::runtime_error saying which.
std::string find_program(const std::string& program);

}  // namespace hil::process

namespace hil::runner {
using process::ChildProcess;  // the runner's name for it
}  // namespace hil::runner
