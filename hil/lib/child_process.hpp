// A child program started by the runner: argv, stderr to a file (shown when
// it dies), stdout either to a file or to a pipe the runner reads lines from.
#pragma once

#include <chrono>
#include <optional>
#include <string>
#include <vector>

namespace hil::runner {

class ChildProcess {
 public:
  /// Starts `argv[0]` (a path) with `argv`. stderr goes to `stderr_path`;
  /// stdout to `stdout_path` (the same file when the paths are equal), or to
  /// a pipe readable with read_lines() when `stdout_path` is empty. Throws std::runtime_error naming the program
  /// when it cannot be started (e.g. not built: run cmake --build build).
  ChildProcess(std::string name, std::vector<std::string> argv, const std::string& stderr_path,
               const std::string& stdout_path = {});
  ~ChildProcess();
  ChildProcess(const ChildProcess&) = delete;
  ChildProcess& operator=(const ChildProcess&) = delete;

  const std::string& name() const { return name_; }
  int pid() const { return pid_; }

  /// Non-blocking: the exit status if the child has ended (exit code, or
  /// 128 + signal number when killed by a signal).
  std::optional<int> poll();
  /// Waits up to `timeout` for the child to end.
  std::optional<int> wait_for(std::chrono::milliseconds timeout);
  /// SIGTERM, then SIGKILL if it has not ended after `grace`. Returns status.
  int terminate(std::chrono::milliseconds grace = std::chrono::milliseconds(3000));
  /// Sends a signal without waiting.
  void signal(int sig);

  /// Complete lines read so far from the stdout pipe (non-blocking).
  std::vector<std::string> read_lines();

  /// Last `max_lines` lines of the child's stderr file (for error reports).
  std::string stderr_tail(std::size_t max_lines = 15) const;

  /// Human description of an exit status ("exit 1", "killed by SIGSEGV").
  static std::string describe_status(int status);

 private:
  std::string name_;
  std::string stderr_path_;
  int pid_ = -1;
  int stdout_fd_ = -1;
  std::string partial_;
  std::optional<int> status_;
};

}  // namespace hil::runner
