// Over real SocketCAN (label vcan, in the VM: tools/vcan-vm): what the
// drives do when the controller process dies without its stop sequence,
// and what Ctrl-C leaves behind (docs/safety.md).
//
// The controller is killed (SIGKILL) mid-task; `hil run` keeps the plant
// serving for the grace period (the drives' supervision bound + the margin),
// so the bus log holds each drive's fault EMCY (0x8130 heartbeat consumer or
// 0x8100 SYNC loss) and summary.json the time from the controller's last
// frame to it. What is asserted is the safety promise, against the
// configured supervision (not the machine's speed): every drive's torque is
// off within the bound + margin.
#include <gtest/gtest.h>
#include <signal.h>
#include <stdlib.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <cmath>
#include <cstdio>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "drivers/process/child_process.hpp"
#include "drivers/process/shell_quote.hpp"
#include "interrupted_run_checks.hpp"

namespace fs = std::filesystem;
using hil::process::shell_command;
using hil::process::shell_quote;
using namespace hil::test;

namespace {

const std::string kBin = HIL_BIN_DIR;
const std::string kSrc = HIL_SOURCE_DIR;

const fs::path& test_root() {
  static const fs::path root = [] {
    std::string t = (fs::temp_directory_path() / "controller_loss_vcan_XXXXXX").string();
    if (!::mkdtemp(t.data())) throw std::runtime_error("mkdtemp " + t + " failed");
    return fs::path(t);
  }();
  return root;
}

// Runs `hil run SCENARIO` on `iface` and, once the controller has brought
// the drives up and run `after_s` more seconds, SIGKILLs it (the pattern
// names the binary and its interface: only this run's controller). The
// watcher ends with the run (a bring-up that failed leaves nothing to kill).
hil::process::RunResult run_and_kill_controller(const std::string& scenario, const std::string& iface,
                                                const fs::path& out, double after_s,
                                                const std::vector<std::string>& extra = {}) {
  const std::string killer =
      "( for i in $(seq 1 1200); do if grep -q 'Operation enabled' " + shell_quote((out / "controller.log").string()) +
      " 2>/dev/null; then sleep " + std::to_string(after_s) + "; pkill -KILL -f " +
      shell_quote("^" + kBin + "/controller --can " + iface) + "; exit 0; fi; sleep 0.1; done ) & watcher=$!; ";
  std::vector<std::string> argv{kBin + "/hil", "run", scenario, "--can", iface, "--out", out.string(),
                                "--no-progress", "--no-report"};
  argv.insert(argv.end(), extra.begin(), extra.end());
  const std::string hil = shell_command(argv);
  return hil::process::run({"/bin/sh", "-c", killer + hil + "; rc=$?; kill $watcher 2>/dev/null; exit $rc"},
                           std::chrono::minutes(14));
}

// The first fault EMCY (0x080 + node, error code ≠ 0) of `node` in bus.log:
// its code, 0 when none.
unsigned first_fault_emcy(const fs::path& bus_log, unsigned node) {
  char id[8];
  std::snprintf(id, sizeof id, " %03X#", 0x080 + node);
  std::ifstream in(bus_log);
  for (std::string line; std::getline(in, line);) {
    const auto p = line.find(id);
    if (p == std::string::npos || line.size() < p + 9) continue;
    const unsigned code = std::stoul(line.substr(p + 7, 2) + line.substr(p + 5, 2), nullptr, 16);
    if (code != 0) return code;
  }
  return 0;
}

// The last truth row's cell in `column`.
double last_truth_value(const fs::path& truth, const std::string& column) {
  const std::string text = read_text(truth);
  const std::string header = text.substr(0, text.find('\n'));
  const std::string body = text.substr(0, text.size() - 1);
  const std::string last = body.substr(body.rfind('\n') + 1);
  std::vector<std::string> names, cells;
  std::stringstream hs(header), ls(last);
  for (std::string c; std::getline(hs, c, ',');) names.push_back(c);
  for (std::string c; std::getline(ls, c, ',');) cells.push_back(c);
  for (std::size_t i = 0; i < names.size() && i < cells.size(); ++i)
    if (names[i] == column) return std::stod(cells[i]);
  ADD_FAILURE() << "no column " << column << " in " << truth;
  return std::nan("");
}

void expect_both_drives_faulted(const fs::path& bus_log) {
  for (unsigned node : {1u, 2u}) {
    const unsigned code = first_fault_emcy(bus_log, node);
    EXPECT_TRUE(code == 0x8130 || code == 0x8100) << "drive " << node << ": EMCY 0x" << std::hex << code;
  }
}

}  // namespace

// Realtime pacing against the plant (tests/hil/realtime_plant.toml: the
// master's heartbeat consumed at 500 ms, SYNC loss after 250 × 4 ms = 1 s,
// so the bound is 1 s; the margin is the default 0.5 s). Told the master is
// gone, the plant's cell keeps time on the wall clock: the truth shows the
// torque commands going to zero and staying there. (The enable walk gets 2 s
// a step instead of 0.4 s: a loaded TCG VM stalled it past 0.4 s once.)
TEST(ControllerLoss, KilledUnderRealtimePacingTheDrivesStopThemselvesWithinTheirSupervision) {
  const double bound_s = 1.0, margin_s = 0.5;
  const auto out = test_root() / "killed_realtime";
  const auto r = run_and_kill_controller(kSrc + "/tests/hil/realtime_plant.toml", "vcan1", out, 1.0,
                                         {"--set", "pacing.enable_step_timeout_s=2.0"});
  EXPECT_EQ(r.status, 1) << r.output;
  EXPECT_NE(r.output.find("killed by SIGKILL"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("the plant serves on"), std::string::npos) << r.output;
  expect_both_drives_faulted(out / "bus.log");
  const std::string json = read_text(out / "summary.json");
  EXPECT_NE(json.find("\"controller_lost\": true"), std::string::npos) << json;
  EXPECT_NEAR(json_number(json, "supervision_bound_s"), bound_s, 1e-9) << json;
  EXPECT_NEAR(json_number(json, "plant_grace_s"), bound_s + margin_s, 1e-9) << json;
  const double torque_zero_s = json_number(json, "torque_zero_after_s");
  EXPECT_GT(torque_zero_s, 0.0) << json;
  EXPECT_LE(torque_zero_s, bound_s + margin_s) << json;
  const double truth_zero_s = json_number(json, "truth_torque_zero_after_s");
  EXPECT_GT(truth_zero_s, 0.0) << json;
  EXPECT_LE(truth_zero_s, bound_s + margin_s) << json;
  EXPECT_EQ(last_truth_value(out / "truth.csv", "tau1_command_nm"), 0.0);
  EXPECT_EQ(last_truth_value(out / "truth.csv", "tau2_command_nm"), 0.0);
  EXPECT_GT(last_truth_value(out / "truth.csv", "t_s"), json_number(json, "controller_lost_at_s") + truth_zero_s - 1e-9);
  EXPECT_NE(read_text(out / "plant.log").find("the master was lost"), std::string::npos);
  std::printf("killed under realtime pacing: torque zero %.3f s after the controller's last frame (truth: %.3f s), "
              "bound %.3f s\n", torque_zero_s, truth_zero_s, bound_s);
}

// Lockstep: the plant only advances on SYNC, so its time stops with the
// controller (the truth ends with the last SYNC's period and cannot show the
// torque going to zero); the drives' supervision runs on the wall clock all
// the same and their EMCY is on the bus within the bound (0x2000 widened to
// ceil(0.5 s / 4 ms) + 1 = 126 periods = 0.504 s; heartbeat 0.5 s) + margin.
TEST(ControllerLoss, KilledUnderLockstepPacingTheDrivesStillFaultOnTheWallClock) {
  const double bound_s = 0.504, margin_s = 0.5;
  const auto out = test_root() / "killed_lockstep";
  const auto r = run_and_kill_controller(kSrc + "/tests/hil/short_following.toml", "vcan2", out, 1.0);
  EXPECT_EQ(r.status, 1) << r.output;
  expect_both_drives_faulted(out / "bus.log");
  const std::string json = read_text(out / "summary.json");
  EXPECT_NEAR(json_number(json, "supervision_bound_s"), bound_s, 1e-9) << json;
  EXPECT_LE(json_number(json, "torque_zero_after_s"), bound_s + margin_s) << json;
  EXPECT_NE(json.find("\"truth_torque_zero_after_s\": null"), std::string::npos) << json;
  EXPECT_LE(last_truth_value(out / "truth.csv", "t_s"), json_number(json, "controller_lost_at_s") + 0.004 + 1e-6);
}

// Ctrl-C to `hil run` over vcan (plant and controller as processes): the
// controller stops the drives, the plant flushes, and nothing is lost.
TEST(ControllerLoss, CtrlCOverVcanLosesNoRowAndTheSummarySaysInterrupted) {
  const auto out = test_root() / "sigint_vcan";
  hil::process::ChildProcess hil("hil", {kBin + "/hil", "run", kSrc + "/tests/hil/short_following.toml", "--can",
                                         "vcan3", "--out", out.string(), "--no-report", "--no-progress", "--set",
                                         "pacing.extra_time_s=60"},
                                 out.string() + ".log", out.string() + ".log");
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::minutes(5);
  while (line_count(out / "controller.csv") < 300 && std::chrono::steady_clock::now() < deadline && hil.running())
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  hil.signal(SIGINT);
  const auto status = hil.wait_for(std::chrono::seconds(120));
  ASSERT_TRUE(status.has_value());
  EXPECT_EQ(*status, 130) << read_text(out.string() + ".log");
  for (const char* csv : {"controller.csv", "truth.csv", "profile.csv"}) expect_csv_ends_with_complete_row(out / csv);
  expect_bus_log_complete(out / "bus.log");
  const std::string json = read_text(out / "summary.json");
  EXPECT_NE(json.find("\"interrupted\": true"), std::string::npos) << json;
  EXPECT_NE(json.find("\"signal\": \"SIGINT\""), std::string::npos) << json;
  EXPECT_NE(json.find("\"logs_complete\": true"), std::string::npos) << json;
  EXPECT_GT(json_number(json, "interrupted_at_s"), 0.0) << json;
  EXPECT_EQ(json_number(json, "cycles"), static_cast<double>(line_count(out / "controller.csv") - 1)) << json;
}
