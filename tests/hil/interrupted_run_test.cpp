// Ctrl-C and SIGTERM mid-run lose nothing: `hil run --bus loopback` (both
// stacks in the hil process) is sent the signal while the task runs; it
// stops the controller (drives disabled), then the plant, and every CSV and
// the bus log end with their last complete row, and summary.json says the
// run was interrupted, when and by which signal (docs/safety.md). The
// process test over vcan (separate plant and controller processes) is in
// hil_vcan_test.cpp.
#include <gtest/gtest.h>
#include <signal.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <thread>

#include "drivers/process/child_process.hpp"
#include "interrupted_run_checks.hpp"

namespace fs = std::filesystem;
using namespace hil::test;

namespace {

const std::string kBin = HIL_BIN_DIR;
const std::string kSrc = HIL_SOURCE_DIR;

fs::path out_dir(const std::string& name) {
  const auto d = fs::temp_directory_path() / ("interrupted_run_test_" + std::to_string(::getpid())) / name;
  fs::remove_all(d);
  fs::create_directories(d.parent_path());
  return d;
}

// Runs the short task (with 60 s more of holding, so it cannot end first)
// in process, sends `sig` once controller.csv has 300 lines, returns the exit status.
int interrupt_loopback_run(const fs::path& out, int sig) {
  hil::process::ChildProcess hil("hil", {kBin + "/hil", "run", kSrc + "/tests/hil/short_following.toml", "--bus",
                                         "loopback", "--out", out.string(), "--no-report", "--no-progress", "--set",
                                         "pacing.extra_time_s=60"},
                                 (out.string() + ".log"), (out.string() + ".log"));
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::minutes(2);
  while (line_count(out / "controller.csv") < 300 && std::chrono::steady_clock::now() < deadline && hil.running())
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  hil.signal(sig);
  const auto status = hil.wait_for(std::chrono::seconds(60));
  return status ? *status : -1;
}

void expect_interrupted_and_complete(const fs::path& out, int sig, const char* name) {
  const int status = interrupt_loopback_run(out, sig);
  EXPECT_EQ(status, 130) << read_text(out.string() + ".log");
  for (const char* csv : {"controller.csv", "truth.csv", "profile.csv"}) expect_csv_ends_with_complete_row(out / csv);
  expect_bus_log_complete(out / "bus.log");
  const std::string json = read_text(out / "summary.json");
  EXPECT_NE(json.find("\"interrupted\": true"), std::string::npos) << json;
  EXPECT_NE(json.find(std::string("\"signal\": \"") + name + "\""), std::string::npos) << json;
  EXPECT_NE(json.find("\"logs_complete\": true"), std::string::npos) << json;
  // When: after the 300 rows were seen (at least 300 cycles of 4 ms of task
  // were simulated), within the run's wall time.
  EXPECT_GT(json_number(json, "interrupted_at_s"), 0.0) << json;
  EXPECT_LE(json_number(json, "interrupted_at_s"), json_number(json, "wall_s")) << json;
  EXPECT_GE(json_number(json, "cycles"), 299.0) << json;
  EXPECT_EQ(json_number(json, "cycles"), static_cast<double>(line_count(out / "controller.csv") - 1)) << json;
}

}  // namespace

TEST(InterruptedRun, SigtermInProcessLosesNoRowAndTheSummarySaysSo) {
  expect_interrupted_and_complete(out_dir("sigterm"), SIGTERM, "SIGTERM");
}

TEST(InterruptedRun, SigintInProcessLosesNoRowAndTheSummarySaysSo) {
  expect_interrupted_and_complete(out_dir("sigint"), SIGINT, "SIGINT");
}
