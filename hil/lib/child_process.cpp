#include "hil/lib/child_process.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <deque>
#include <fstream>
#include <stdexcept>
#include <thread>

namespace hil::runner {

ChildProcess::ChildProcess(std::string name, std::vector<std::string> argv,
                           const std::string& stderr_path, const std::string& stdout_path)
    : name_(std::move(name)), stderr_path_(stderr_path) {
  if (argv.empty()) throw std::runtime_error(name_ + ": empty command line");
  if (::access(argv[0].c_str(), X_OK) != 0)
    throw std::runtime_error(name_ + ": cannot execute " + argv[0] + " (" + std::strerror(errno) +
                             "); build it with `cmake --build build`");
  int err_fd = ::open(stderr_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (err_fd < 0)
    throw std::runtime_error(name_ + ": cannot create " + stderr_path + ": " + std::strerror(errno));
  int out_fd = -1;
  int pipe_fds[2] = {-1, -1};
  if (stdout_path.empty()) {
    if (::pipe2(pipe_fds, O_CLOEXEC) != 0) {
      ::close(err_fd);
      throw std::runtime_error(name_ + ": pipe failed: " + std::strerror(errno));
    }
  } else if (stdout_path == stderr_path) {
    out_fd = ::dup(err_fd);  // one log for both streams
  } else {
    out_fd = ::open(stdout_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
    if (out_fd < 0) {
      ::close(err_fd);
      throw std::runtime_error(name_ + ": cannot create " + stdout_path + ": " +
                               std::strerror(errno));
    }
  }
  std::vector<char*> cargv;
  for (auto& a : argv) cargv.push_back(a.data());
  cargv.push_back(nullptr);
  pid_ = ::fork();
  if (pid_ < 0) throw std::runtime_error(name_ + ": fork failed: " + std::strerror(errno));
  if (pid_ == 0) {
    ::setpgid(0, 0);  // own process group: Ctrl-C reaches only the runner
    ::dup2(err_fd, STDERR_FILENO);
    ::dup2(stdout_path.empty() ? pipe_fds[1] : out_fd, STDOUT_FILENO);
    int devnull = ::open("/dev/null", O_RDONLY);
    if (devnull >= 0) ::dup2(devnull, STDIN_FILENO);
    ::execv(cargv[0], cargv.data());
    const char* msg = "exec failed\n";
    (void)!::write(STDERR_FILENO, msg, std::strlen(msg));
    ::_exit(127);
  }
  ::close(err_fd);
  if (out_fd >= 0) ::close(out_fd);
  if (pipe_fds[1] >= 0) ::close(pipe_fds[1]);
  stdout_fd_ = pipe_fds[0];
  if (stdout_fd_ >= 0) ::fcntl(stdout_fd_, F_SETFL, ::fcntl(stdout_fd_, F_GETFL) | O_NONBLOCK);
}

ChildProcess::~ChildProcess() {
  if (!status_ && pid_ > 0) terminate(std::chrono::milliseconds(1000));
  if (stdout_fd_ >= 0) ::close(stdout_fd_);
}

std::optional<int> ChildProcess::poll() {
  if (status_) return status_;
  int st = 0;
  const pid_t r = ::waitpid(pid_, &st, WNOHANG);
  if (r == pid_) {
    if (WIFEXITED(st)) status_ = WEXITSTATUS(st);
    else if (WIFSIGNALED(st)) status_ = 128 + WTERMSIG(st);
    else status_ = -1;
  }
  return status_;
}

std::optional<int> ChildProcess::wait_for(std::chrono::milliseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (!poll()) {
    if (std::chrono::steady_clock::now() >= deadline) return std::nullopt;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return status_;
}

void ChildProcess::signal(int sig) {
  if (!status_ && pid_ > 0) ::kill(pid_, sig);
}

int ChildProcess::terminate(std::chrono::milliseconds grace) {
  if (poll()) return *status_;
  signal(SIGTERM);
  if (auto s = wait_for(grace)) return *s;
  signal(SIGKILL);
  return wait_for(std::chrono::milliseconds(2000)).value_or(-1);
}

std::vector<std::string> ChildProcess::read_lines() {
  std::vector<std::string> lines;
  if (stdout_fd_ < 0) return lines;
  char buf[4096];
  for (;;) {
    const ssize_t n = ::read(stdout_fd_, buf, sizeof buf);
    if (n <= 0) break;
    partial_.append(buf, static_cast<std::size_t>(n));
  }
  std::size_t pos;
  while ((pos = partial_.find('\n')) != std::string::npos) {
    lines.push_back(partial_.substr(0, pos));
    partial_.erase(0, pos + 1);
  }
  return lines;
}

std::string ChildProcess::stderr_tail(std::size_t max_lines) const {
  std::ifstream in(stderr_path_);
  std::deque<std::string> tail;
  std::string line;
  while (std::getline(in, line)) {
    tail.push_back(line);
    if (tail.size() > max_lines) tail.pop_front();
  }
  std::string out;
  for (auto& l : tail) out += "  | " + l + "\n";
  return out;
}

std::string ChildProcess::describe_status(int status) {
  if (status > 128 && status < 128 + 65) {
    const int sig = status - 128;
    const char* name = ::sigabbrev_np(sig);
    return std::string("killed by SIG") + (name ? name : std::to_string(sig).c_str());
  }
  return "exit " + std::to_string(status);
}

}  // namespace hil::runner
