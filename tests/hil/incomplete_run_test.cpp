// summary.json of a run that did not complete (hil/runner/incomplete_run.hpp),
// from output folders written here.
#include "hil/runner/incomplete_run.hpp"

#include <gtest/gtest.h>
#include <signal.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

using namespace hil::runner;
namespace fs = std::filesystem;

namespace {

fs::path folder(const std::string& name) {
  const auto d = fs::temp_directory_path() / ("incomplete_run_test_" + std::to_string(::getpid())) / name;
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

void write(const fs::path& p, const std::string& text) { std::ofstream(p, std::ios::binary) << text; }

Scenario scenario() {
  Scenario s;
  s.name = "demo";
  s.pacing = "realtime";
  return s;
}

bool has(const std::string& json, const std::string& text) { return json.find(text) != std::string::npos; }

}  // namespace

// Interrupted by SIGTERM 2.5 s in: the summary says so, counts the complete
// rows and takes sim_s from the last one; every log complete.
TEST(IncompleteRun, AnInterruptedRunSaysWhenAndByWhichSignal) {
  const auto out = folder("interrupted");
  write(out / "controller.csv", "k,t_s,phase\n0,0.000,tare\n1,0.004,free\n2,0.008,free\n");
  write(out / "truth.csv", "t_s,x\n0.001,1\n");
  write(out / "profile.csv", "x_m,worked\n");
  write(out / "bus.log", "(100.000000) vcan0 080#\n(100.000500) vcan0 181#0000000000000000\n");
  RunOutcome outcome;
  outcome.status = 130;
  const auto s = summarize_incomplete_run(out, scenario(), outcome, RunInterruption{SIGTERM, 2.5}, 3.0, {});
  EXPECT_EQ(s.outcome, "interrupted");
  EXPECT_EQ(s.error, "interrupted by SIGTERM");
  EXPECT_EQ(s.cycles, 3);
  EXPECT_DOUBLE_EQ(s.sim_s, 0.008);
  const std::string json = s.to_json();
  EXPECT_TRUE(has(json, "\"completed\": false")) << json;
  EXPECT_TRUE(has(json, "\"interrupted\": true")) << json;
  EXPECT_TRUE(has(json, "\"interrupted_at_s\": 2.5,")) << json;
  EXPECT_TRUE(has(json, "\"signal\": \"SIGTERM\"")) << json;
  EXPECT_TRUE(has(json, "\"logs_complete\": true")) << json;
  EXPECT_TRUE(has(json, "\"controller_lost\": false")) << json;
  EXPECT_FALSE(has(json, "force_mean_n")) << "no task figures for a partial run";
}

// A killed controller left half a row: it is not counted, and the summary
// names the file as incomplete; the missing profile is incomplete too.
TEST(IncompleteRun, APartialRowIsNotCountedAndMarksItsFileIncomplete) {
  const auto out = folder("partial");
  write(out / "controller.csv", "k,t_s,phase\n0,0.000,tare\n1,0.004,free\n2,0.0");
  write(out / "truth.csv", "t_s,x\n0.001,1\n");
  write(out / "bus.log", "(100.000000) vcan0 080#\n");
  RunOutcome outcome;
  outcome.status = 1;
  outcome.error = "controller failed (killed by SIGKILL)";
  const auto s = summarize_incomplete_run(out, scenario(), outcome, std::nullopt, 1.0, {});
  EXPECT_EQ(s.outcome, "failed");
  EXPECT_EQ(s.cycles, 2);
  EXPECT_DOUBLE_EQ(s.sim_s, 0.004);
  const std::string json = s.to_json();
  EXPECT_TRUE(has(json, "\"interrupted\": false")) << json;
  EXPECT_TRUE(has(json, "\"signal\": null")) << json;
  EXPECT_TRUE(has(json, "\"logs_complete\": false")) << json;
  EXPECT_TRUE(has(json, "{\"file\": \"controller.csv\", \"rows\": 2, \"complete\": false}")) << json;
  EXPECT_TRUE(has(json, "{\"file\": \"profile.csv\", \"rows\": 0, \"complete\": false}")) << json;
}

// The controller lost: the loss figures from bus.log and truth.csv, with the
// configured bound and grace beside them.
TEST(IncompleteRun, ALostControllerGetsTheDrivesTorqueOffTimes) {
  const auto out = folder("lost");
  write(out / "controller.csv", "k,t_s,phase\n0,0.000,free\n");
  write(out / "truth.csv", "t_s,tau1_command_nm\n0.001,2\n0.004,2\n0.600,0\n");
  write(out / "bus.log",
        "(100.000000) vcan0 080#\n(100.004000) vcan0 080#\n(100.005000) vcan0 201#0F000A00\n"
        "(100.505000) vcan0 081#3081110000000000\n");
  RunOutcome outcome;
  outcome.status = 1;
  outcome.controller_lost = true;
  outcome.plant_grace_s = 1.5;
  DriveSupervision sup;
  sup.heartbeat_consumer_s = 0.5;
  sup.sync_loss_s = 1.0;
  sup.drive_node_ids = {1};
  const std::string json = summarize_incomplete_run(out, scenario(), outcome, std::nullopt, 2.0, sup).to_json();
  EXPECT_TRUE(has(json, "\"controller_lost\": true")) << json;
  EXPECT_TRUE(has(json, "\"controller_lost_at_s\": 0.004,")) << json;  // the second SYNC: (2 − 1) · 4 ms
  EXPECT_TRUE(has(json, "\"torque_zero_after_s\": 0.5,")) << json;
  EXPECT_TRUE(has(json, "\"torque_zero_after_s_per_drive\": [0.5]")) << json;
  EXPECT_TRUE(has(json, "\"drive_fault_codes\": [\"0x8130\"]")) << json;
  EXPECT_TRUE(has(json, "\"truth_torque_zero_after_s\": 0.596,")) << json;
  EXPECT_TRUE(has(json, "\"supervision_bound_s\": 1,")) << json;
  EXPECT_TRUE(has(json, "\"plant_grace_s\": 1.5,")) << json;
}
