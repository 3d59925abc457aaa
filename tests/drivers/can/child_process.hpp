// Test support: run a program (candump, cansend, ip, tc) as a child process
// with its stdout on a pipe, read it line by line with a timeout, and make
// sure it is gone when the test ends. POSIX fork/exec; no shell.
#pragma once

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace hil::can::test {

class ChildProcess {
 public:
  /// Start argv[0] (searched in PATH) with stdout on a pipe and stderr
  /// merged into it unless `keep_stderr`. Throws std::runtime_error if the
  /// pipe or fork fails.
  explicit ChildProcess(std::vector<std::string> argv, bool keep_stderr = false) : argv_(std::move(argv)) {
    int fds[2];
    if (::pipe2(fds, O_CLOEXEC) != 0) throw std::runtime_error("pipe2 failed");
    pid_ = ::fork();
    if (pid_ < 0) throw std::runtime_error("fork failed");
    if (pid_ == 0) {
      ::dup2(fds[1], STDOUT_FILENO);
      if (!keep_stderr) ::dup2(fds[1], STDERR_FILENO);
      std::vector<char*> args;
      for (auto& a : argv_) args.push_back(a.data());
      args.push_back(nullptr);
      ::execvp(args[0], args.data());
      ::_exit(127);
    }
    ::close(fds[1]);
    out_ = fds[0];
  }
  ChildProcess(const ChildProcess&) = delete;
  ChildProcess& operator=(const ChildProcess&) = delete;
  ~ChildProcess() {
    if (pid_ > 0) {
      ::kill(pid_, SIGKILL);
      wait();
    }
    if (out_ >= 0) ::close(out_);
  }

  /// Next line of output (without '\n'), or nullopt at EOF or when no full
  /// line arrived within `timeout`.
  std::optional<std::string> read_line(std::chrono::milliseconds timeout) {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    for (;;) {
      const auto nl = buffer_.find('\n');
      if (nl != std::string::npos) {
        std::string line = buffer_.substr(0, nl);
        buffer_.erase(0, nl + 1);
        return line;
      }
      if (eof_) return std::nullopt;
      const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
          deadline - std::chrono::steady_clock::now());
      if (left.count() <= 0) return std::nullopt;
      pollfd p{out_, POLLIN, 0};
      if (::poll(&p, 1, static_cast<int>(left.count())) <= 0) continue;
      char chunk[4096];
      const ssize_t n = ::read(out_, chunk, sizeof chunk);
      if (n <= 0) eof_ = true;
      else buffer_.append(chunk, static_cast<std::size_t>(n));
    }
  }

  /// Everything the child prints until it exits (or `timeout`).
  std::string read_all(std::chrono::milliseconds timeout) {
    std::string all;
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    while (auto line = read_line(std::chrono::duration_cast<std::chrono::milliseconds>(
               deadline - std::chrono::steady_clock::now())))
      all += *line + "\n";
    return all + buffer_;
  }

  /// Wait for the child to exit; its exit status, or 128+signal.
  int wait() {
    if (pid_ <= 0) return status_;
    int st = 0;
    while (::waitpid(pid_, &st, 0) < 0 && errno == EINTR) {}
    pid_ = -1;
    status_ = WIFEXITED(st) ? WEXITSTATUS(st) : 128 + WTERMSIG(st);
    return status_;
  }

  /// SIGKILL the child (wait() then reaps it).
  void terminate() {
    if (pid_ > 0) ::kill(pid_, SIGKILL);
  }
  bool at_eof() const { return eof_; }
  const std::vector<std::string>& argv() const { return argv_; }

 private:
  std::vector<std::string> argv_;
  pid_t pid_ = -1;
  int out_ = -1;
  int status_ = -1;
  bool eof_ = false;
  std::string buffer_;
};

/// Run a program to completion; returns {exit status, combined output}.
inline std::pair<int, std::string> run(std::vector<std::string> argv,
                                       std::chrono::milliseconds timeout = std::chrono::seconds(20)) {
  ChildProcess child(std::move(argv));
  std::string out = child.read_all(timeout);
  if (!child.at_eof()) {
    child.terminate();
    out += "\n[killed after " + std::to_string(timeout.count()) + " ms]";
  }
  return {child.wait(), out};
}

}  // namespace hil::can::test
