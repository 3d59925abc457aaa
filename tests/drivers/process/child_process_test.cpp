// ChildProcess against /bin/sh children: exit status, streams, timeouts,
// signals, and the errors a caller sees when the program is missing.
#include "drivers/process/child_process.hpp"

#include <signal.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

namespace hil::process {
namespace {

using namespace std::chrono_literals;
namespace fs = std::filesystem;

/// A fresh folder per test, removed afterwards.
class ChildProcessTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("child_process_test_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string path(const std::string& file) const { return (dir_ / file).string(); }

  /// `/bin/sh -c script` with stderr to err.log and stdout on the pipe.
  ChildProcess sh(const std::string& script) {
    return ChildProcess("sh", {"/bin/sh", "-c", script}, path("err.log"));
  }
  fs::path dir_;
};

TEST_F(ChildProcessTest, ReportsTheExitCode) {
  auto child = sh("exit 3");
  EXPECT_EQ(child.wait_for(5s), std::optional<int>(3));
  EXPECT_FALSE(child.running());
  EXPECT_EQ(ChildProcess::describe_status(3), "exit 3");
}

TEST_F(ChildProcessTest, ReadsStdoutLinesFromThePipe) {
  auto child = sh("echo one; echo two; printf three");
  EXPECT_EQ(child.read_line(5s), std::optional<std::string>("one"));
  EXPECT_EQ(child.read_all(5s), "two\nthree");
  EXPECT_TRUE(child.at_eof());
  EXPECT_EQ(child.wait_for(5s), std::optional<int>(0));
}

TEST_F(ChildProcessTest, StderrTailHoldsTheLastLinesOfTheErrorFile) {
  auto child = sh("for i in 1 2 3 4 5; do echo line$i >&2; done; exit 1");
  ASSERT_EQ(child.wait_for(5s), std::optional<int>(1));
  EXPECT_EQ(child.stderr_tail(2), "  | line4\n  | line5\n");
}

TEST_F(ChildProcessTest, StdoutAndStderrShareOneFileWhenThePathsAreEqual) {
  ChildProcess child("sh", {"/bin/sh", "-c", "echo out; echo err >&2"}, path("both.log"),
                     path("both.log"));
  ASSERT_EQ(child.wait_for(5s), std::optional<int>(0));
  EXPECT_EQ(read_text(path("both.log")), "out\nerr\n");
}

TEST_F(ChildProcessTest, RunsInTheGivenWorkingDirectoryWithPathSearch) {
  ChildOptions o;
  o.stdout_path = path("out.txt");
  o.stderr_path = path("err.txt");
  o.cwd = dir_.string();
  o.search_path = true;
  ChildProcess child("pwd", {"pwd", "-P"}, o);
  ASSERT_EQ(child.wait_for(5s), std::optional<int>(0)) << read_text(path("err.txt"));
  EXPECT_EQ(read_text(path("out.txt")), fs::canonical(dir_).string() + "\n");
}

TEST_F(ChildProcessTest, WaitForTimesOutAndTerminateEndsTheChild) {
  auto child = sh("sleep 30");
  const auto start = std::chrono::steady_clock::now();
  EXPECT_EQ(child.wait_for(100ms), std::nullopt);
  EXPECT_TRUE(child.running());
  EXPECT_EQ(child.terminate(2s), 128 + SIGTERM);
  EXPECT_LT(std::chrono::steady_clock::now() - start, 5s);
  EXPECT_EQ(ChildProcess::describe_status(128 + SIGTERM), "killed by SIGTERM");
}

TEST_F(ChildProcessTest, StopFallsBackToSigkillWhenTheSignalIsIgnored) {
  auto child = sh("trap '' TERM; echo ready; while :; do sleep 0.05; done");
  ASSERT_EQ(child.read_line(5s), std::optional<std::string>("ready"));
  EXPECT_EQ(child.stop(SIGTERM, 200ms), 128 + SIGKILL);
}

TEST_F(ChildProcessTest, ASignalEndsTheChildWith128PlusItsNumber) {
  auto child = sh("echo ready; exec sleep 30");  // exec: the signal reaches sleep, not a shell waiting for it
  ASSERT_EQ(child.read_line(5s), std::optional<std::string>("ready"));
  child.signal(SIGINT);
  EXPECT_EQ(child.wait_for(5s), std::optional<int>(128 + SIGINT));
}

TEST_F(ChildProcessTest, AMissingProgramThrowsNamingIt) {
  try {
    ChildProcess child("plant", {path("no-such-plant")}, path("err.log"));
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("plant: cannot execute " + path("no-such-plant")), std::string::npos) << what;
    EXPECT_NE(what.find("no such file"), std::string::npos) << what;
    EXPECT_NE(what.find("cmake --build build"), std::string::npos) << what;
  }
  try {
    ChildOptions o;
    o.search_path = true;
    ChildProcess child("x", {"no-such-program-hil"}, o);
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("x: cannot find no-such-program-hil in PATH"), std::string::npos)
        << e.what();
  }
}

TEST_F(ChildProcessTest, AFileThatIsNotExecutableIsRefused) {
  std::ofstream(path("data.txt")) << "not a program\n";
  EXPECT_THROW(ChildProcess("d", {path("data.txt")}, path("err.log")), std::runtime_error);
  EXPECT_THROW(ChildProcess("d", {dir_.string()}, path("err.log")), std::runtime_error);
}

TEST_F(ChildProcessTest, TheDestructorEndsARunningChild) {
  int pid = -1;
  {
    auto child = sh("sleep 30");
    pid = child.pid();
    ASSERT_GT(pid, 0);
  }
  EXPECT_NE(::kill(pid, 0), 0) << "child " << pid << " still exists";
}

TEST(Run, ReturnsStatusAndCombinedOutput) {
  const auto r = run({"sh", "-c", "echo out; echo err >&2; exit 4"});
  EXPECT_EQ(r.status, 4);
  EXPECT_FALSE(r.timed_out);
  EXPECT_NE(r.output.find("out\n"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("err\n"), std::string::npos) << r.output;
}

TEST(Run, TerminatesAProgramThatOutlivesTheTimeout) {
  const auto start = std::chrono::steady_clock::now();
  const auto r = run({"sh", "-c", "echo started; exec sleep 30"}, 200ms);
  EXPECT_TRUE(r.timed_out);
  EXPECT_EQ(r.status, 128 + SIGTERM);
  EXPECT_EQ(r.output.rfind("started\n", 0), 0u) << r.output;
  EXPECT_LT(std::chrono::steady_clock::now() - start, 5s);
}

}  // namespace
}  // namespace hil::process
