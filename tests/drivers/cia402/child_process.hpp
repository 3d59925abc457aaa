// Minimal child process for the vcan integration tests: fork/exec with
// stdout/stderr to files and an optional working directory; signal; wait
// with a bound (never hangs: kills with SIGKILL when the bound passes).
#pragma once

#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <fstream>
#include <optional>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

namespace hil::cia402::testing {

class ChildProcess {
 public:
  ChildProcess(std::vector<std::string> argv, const std::string& stdout_path,
               const std::string& stderr_path, const std::string& cwd = {})
      : argv0_(argv.at(0)), stdout_path_(stdout_path) {
    pid_ = ::fork();
    if (pid_ == 0) {
      if (!cwd.empty() && ::chdir(cwd.c_str()) != 0) _exit(126);
      const int out = ::open(stdout_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      const int err = ::open(stderr_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      if (out >= 0) ::dup2(out, 1);
      if (err >= 0) ::dup2(err, 2);
      const int devnull = ::open("/dev/null", O_RDONLY);
      if (devnull >= 0) ::dup2(devnull, 0);
      std::vector<char*> args;
      for (auto& a : argv) args.push_back(a.data());
      args.push_back(nullptr);
      ::execvp(args[0], args.data());
      _exit(127);
    }
  }
  ~ChildProcess() {
    if (running()) {
      signal(SIGKILL);
      wait_for(std::chrono::seconds(5));
    }
  }
  ChildProcess(const ChildProcess&) = delete;
  ChildProcess& operator=(const ChildProcess&) = delete;

  bool started() const { return pid_ > 0; }
  bool running() {
    if (pid_ <= 0 || status_) return false;
    int st = 0;
    const pid_t r = ::waitpid(pid_, &st, WNOHANG);
    if (r == pid_) {
      status_ = st;
      return false;
    }
    return true;
  }
  void signal(int sig) {
    if (pid_ > 0 && !status_) ::kill(pid_, sig);
  }
  /// Exit code (or 128 + signal); nullopt if still running after `bound`.
  std::optional<int> wait_for(std::chrono::milliseconds bound) {
    const auto deadline = std::chrono::steady_clock::now() + bound;
    while (running()) {
      if (std::chrono::steady_clock::now() >= deadline) return std::nullopt;
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    if (!status_) return std::nullopt;
    if (WIFEXITED(*status_)) return WEXITSTATUS(*status_);
    if (WIFSIGNALED(*status_)) return 128 + WTERMSIG(*status_);
    return -1;
  }
  /// Stops the child: `sig`, then SIGKILL after `bound`. Returns the status.
  std::optional<int> stop(int sig, std::chrono::milliseconds bound) {
    signal(sig);
    auto r = wait_for(bound);
    if (!r) {
      signal(SIGKILL);
      r = wait_for(std::chrono::seconds(5));
    }
    return r;
  }
  std::string stdout_text() const { return read_text(stdout_path_); }
  static std::string read_text(const std::string& path) {
    std::ifstream in(path);
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
  }

 private:
  std::string argv0_;
  std::string stdout_path_;
  pid_t pid_ = -1;
  std::optional<int> status_;
};

}  // namespace hil::cia402::testing
