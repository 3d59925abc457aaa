#include "drivers/process/child_process.hpp"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <deque>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <thread>

namespace hil::process {
namespace {

using Clock = std::chrono::steady_clock;

bool is_executable_file(const std::string& path) {
  struct stat st{};
  return ::stat(path.c_str(), &st) == 0 && S_ISREG(st.st_mode) && ::access(path.c_str(), X_OK) == 0;
}

int open_for_writing(const std::string& name, const std::string& path) {
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0)
    throw std::runtime_error(name + ": cannot create " + path + ": " + std::strerror(errno));
  return fd;
}

/// The descriptors the child gets as stdout and stderr, and the read end of
/// the pipe (or -1) this process keeps. Closes what it opened on a throw.
struct Streams {
  int out = -1, err = -1, pipe_read = -1;
  void close_child_side() {
    if (err >= 0 && err != out) ::close(err);
    if (out >= 0) ::close(out);
    out = err = -1;
  }
};

Streams open_streams(const std::string& name, const ChildOptions& o) {
  Streams s;
  try {
    if (o.inherit_output) {
      s.out = ::fcntl(STDOUT_FILENO, F_DUPFD_CLOEXEC, 0);
      s.err = ::fcntl(STDERR_FILENO, F_DUPFD_CLOEXEC, 0);
      return s;
    }
    if (o.stdout_path.empty()) {
      int fds[2];
      if (::pipe2(fds, O_CLOEXEC) != 0)
        throw std::runtime_error(name + ": pipe failed: " + std::strerror(errno));
      s.pipe_read = fds[0];
      s.out = fds[1];
    } else {
      s.out = open_for_writing(name, o.stdout_path);
    }
    if (o.stderr_path.empty() || o.stderr_path == o.stdout_path) s.err = s.out;
    else s.err = open_for_writing(name, o.stderr_path);
  } catch (...) {
    s.close_child_side();
    if (s.pipe_read >= 0) ::close(s.pipe_read);
    throw;
  }
  return s;
}

/// In the child after fork: streams, group, directory, exec. Never returns.
[[noreturn]] void exec_child(const std::string& path, std::vector<char*>& argv, const Streams& s,
                             const ChildOptions& o) {
  if (o.own_process_group) ::setpgid(0, 0);
  ::dup2(s.err, STDERR_FILENO);
  ::dup2(s.out, STDOUT_FILENO);
  const int devnull = ::open("/dev/null", O_RDONLY);
  if (devnull >= 0) ::dup2(devnull, STDIN_FILENO);
  if (!o.cwd.empty() && ::chdir(o.cwd.c_str()) != 0) {
    const char* msg = "cannot change to the working directory\n";
    (void)!::write(STDERR_FILENO, msg, std::strlen(msg));
    ::_exit(126);
  }
  ::execv(path.c_str(), argv.data());
  const char* msg = "exec failed\n";
  (void)!::write(STDERR_FILENO, msg, std::strlen(msg));
  ::_exit(127);
}

int decode_wait_status(int st) {
  if (WIFEXITED(st)) return WEXITSTATUS(st);
  if (WIFSIGNALED(st)) return 128 + WTERMSIG(st);
  return -1;
}

}  // namespace

std::string find_program(const std::string& program) {
  if (program.empty()) throw std::runtime_error("empty program name");
  if (program.find('/') != std::string::npos) {
    if (is_executable_file(program)) return program;
    throw std::runtime_error("cannot execute " + program + " (" +
                             (::access(program.c_str(), F_OK) == 0 ? "not an executable file"
                                                                   : "no such file") + ")");
  }
  const char* env = std::getenv("PATH");
  std::stringstream dirs(env ? env : "/usr/bin:/bin");
  std::string dir;
  while (std::getline(dirs, dir, ':')) {
    const std::string candidate = (dir.empty() ? "." : dir) + "/" + program;
    if (is_executable_file(candidate)) return candidate;
  }
  throw std::runtime_error("cannot find " + program + " in PATH (" + (env ? env : "") + ")");
}

ChildProcess::ChildProcess(std::string name, std::vector<std::string> argv, const ChildOptions& o)
    : name_(std::move(name)),
      stderr_path_(o.inherit_output ? std::string() : o.stderr_path.empty() ? o.stdout_path : o.stderr_path) {
  if (argv.empty()) throw std::runtime_error(name_ + ": empty command line");
  std::string path;
  try {
    path = find_program(o.search_path || argv[0].find('/') != std::string::npos ? argv[0] : "./" + argv[0]);
  } catch (const std::runtime_error& e) {
    throw std::runtime_error(name_ + ": " + e.what() +
                             (o.search_path ? "" : "; build it with `cmake --build build`"));
  }
  if (!o.cwd.empty()) path = std::filesystem::absolute(path).string();  // exec'd after chdir
  Streams s = open_streams(name_, o);
  std::vector<char*> cargv;
  for (auto& a : argv) cargv.push_back(a.data());
  cargv.push_back(nullptr);
  pid_ = ::fork();
  if (pid_ == 0) exec_child(path, cargv, s, o);
  const int fork_errno = errno;
  s.close_child_side();
  stdout_fd_ = s.pipe_read;
  if (pid_ < 0) {
    if (stdout_fd_ >= 0) ::close(stdout_fd_);
    throw std::runtime_error(name_ + ": fork failed: " + std::strerror(fork_errno));
  }
  if (stdout_fd_ >= 0) ::fcntl(stdout_fd_, F_SETFL, ::fcntl(stdout_fd_, F_GETFL) | O_NONBLOCK);
}

namespace {
ChildOptions runner_options(const std::string& stderr_path, const std::string& stdout_path) {
  ChildOptions o;
  o.stdout_path = stdout_path;
  o.stderr_path = stderr_path;
  return o;
}
}  // namespace

ChildProcess::ChildProcess(std::string name, std::vector<std::string> argv,
                           const std::string& stderr_path, const std::string& stdout_path)
    : ChildProcess(std::move(name), std::move(argv), runner_options(stderr_path, stdout_path)) {}

ChildProcess::~ChildProcess() {
  if (!status_ && pid_ > 0) terminate(std::chrono::milliseconds(1000));
  if (stdout_fd_ >= 0) ::close(stdout_fd_);
}

std::optional<int> ChildProcess::poll() {
  if (status_ || pid_ <= 0) return status_;
  int st = 0;
  const pid_t r = ::waitpid(pid_, &st, WNOHANG);
  if (r == pid_) status_ = decode_wait_status(st);
  else if (r < 0 && errno == ECHILD) status_ = -1;  // reaped elsewhere: status unknown
  return status_;
}

std::optional<int> ChildProcess::wait_for(std::chrono::milliseconds timeout) {
  const auto deadline = Clock::now() + timeout;
  while (!poll()) {
    if (Clock::now() >= deadline) return std::nullopt;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return status_;
}

void ChildProcess::signal(int sig) {
  if (!poll() && pid_ > 0) ::kill(pid_, sig);
}

int ChildProcess::stop(int sig, std::chrono::milliseconds grace) {
  if (poll()) return *status_;
  signal(sig);
  if (auto s = wait_for(grace)) return *s;
  signal(SIGKILL);
  return wait_for(std::chrono::milliseconds(2000)).value_or(-1);
}

int ChildProcess::terminate(std::chrono::milliseconds grace) { return stop(SIGTERM, grace); }

bool ChildProcess::fill_buffer() {
  if (stdout_fd_ < 0) {
    eof_ = true;
    return false;
  }
  bool got = false;
  char buf[4096];
  for (;;) {
    const ssize_t n = ::read(stdout_fd_, buf, sizeof buf);
    if (n > 0) {
      partial_.append(buf, static_cast<std::size_t>(n));
      got = true;
      continue;
    }
    if (n == 0) eof_ = true;
    else if (errno == EINTR) continue;
    return got;
  }
}

std::optional<std::string> ChildProcess::take_line() {
  const auto pos = partial_.find('\n');
  if (pos == std::string::npos) return std::nullopt;
  std::string line = partial_.substr(0, pos);
  partial_.erase(0, pos + 1);
  return line;
}

std::vector<std::string> ChildProcess::read_lines() {
  std::vector<std::string> lines;
  if (!eof_) fill_buffer();
  while (auto line = take_line()) lines.push_back(std::move(*line));
  return lines;
}

std::optional<std::string> ChildProcess::read_line(std::chrono::milliseconds timeout) {
  const auto deadline = Clock::now() + timeout;
  for (;;) {
    if (auto line = take_line()) return line;
    if (eof_ || stdout_fd_ < 0) return std::nullopt;
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - Clock::now());
    if (left.count() < 0) return std::nullopt;
    pollfd p{stdout_fd_, POLLIN, 0};
    if (::poll(&p, 1, static_cast<int>(left.count())) > 0) fill_buffer();
    else if (left.count() == 0) return std::nullopt;
  }
}

std::string ChildProcess::read_all(std::chrono::milliseconds timeout) {
  const auto deadline = Clock::now() + timeout;
  std::string all;
  while (auto line = read_line(std::chrono::duration_cast<std::chrono::milliseconds>(
             std::max(deadline - Clock::now(), Clock::duration::zero()))))
    all += *line + "\n";
  if (eof_) {
    all += partial_;
    partial_.clear();
  }
  return all;
}

std::string ChildProcess::stderr_tail(std::size_t max_lines) const {
  if (stderr_path_.empty()) return {};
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

RunResult run(std::vector<std::string> argv, std::chrono::milliseconds timeout) {
  const std::string name = argv.empty() ? std::string("run") : argv[0];
  ChildOptions o;
  o.search_path = true;
  o.own_process_group = false;  // a test's helper: Ctrl-C may reach it too
  ChildProcess child(name, std::move(argv), o);
  RunResult r;
  r.output = child.read_all(timeout);
  if (!child.at_eof()) {
    r.timed_out = true;
    r.output += "\n[terminated after " + std::to_string(timeout.count()) + " ms]";
    r.status = child.terminate(std::chrono::milliseconds(2000));
    return r;
  }
  // The pipe closed; the program normally ends right after.
  if (auto st = child.wait_for(timeout)) {
    r.status = *st;
  } else {
    r.timed_out = true;
    r.status = child.terminate(std::chrono::milliseconds(2000));
  }
  return r;
}

std::string read_text(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

}  // namespace hil::process
