// `hil run --bus loopback` through run_scenario(): both stacks in this
// process over the in-process bus, the same outputs as a vcan run. No
// kernel CAN needed (the vcan comparison is in hil_vcan_test.cpp).
#include "hil/runner/loopback_run.hpp"

#include <gtest/gtest.h>
#include <spdlog/spdlog.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>

#include "drivers/can/candump_format.hpp"
#include "hil/lib/csv_table.hpp"
#include "hil/runner/run_command.hpp"

using namespace hil::runner;
namespace fs = std::filesystem;

namespace {
const std::string kShort = std::string(HIL_SOURCE_DIR) + "/tests/hil/short_following.toml";

fs::path out_dir(const std::string& name) {
  const auto d = fs::temp_directory_path() / ("loopback_run_test_" + std::to_string(::getpid())) / name;
  fs::remove_all(d);
  return d;
}

RunOptions loopback_run(const fs::path& out) {
  RunOptions opt;
  opt.scenario_path = kShort;
  opt.bus = "loopback";
  opt.out_dir = out.string();
  opt.report = false;
  opt.progress = false;
  opt.source_dir = HIL_SOURCE_DIR;
  return opt;
}

std::string read_file(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

double number(const std::string& json, const std::string& key) {
  std::smatch m;
  if (!std::regex_search(json, m, std::regex("\"" + key + "\": (-?[0-9.eE+-]+)"))) {
    ADD_FAILURE() << "no key " << key << " in " << json;
    return std::nan("");
  }
  return std::stod(m[1]);
}
}  // namespace

TEST(LoopbackRun, RunsTheFollowingTaskInProcessWithTheVcanOutputs) {
  spdlog::set_level(spdlog::level::info);  // the stacks' logs take the runner's level
  const auto out = out_dir("following");
  ASSERT_EQ(run_scenario(loopback_run(out)), 0);
  for (const char* f : {"scenario.toml", "controller.csv", "truth.csv", "profile.csv", "bus.log", "summary.json",
                        "plant.log", "controller.log"})
    EXPECT_TRUE(fs::exists(out / f)) << f;
  const auto json = read_file(out / "summary.json");
  // The same physics checks as the vcan test (HilRun.SurfaceFollowingRegulatesTheNormalForce).
  EXPECT_NEAR(number(json, "force_mean_n"), 45.0, 3.0) << json;
  EXPECT_LT(number(json, "force_rms_error_n"), 5.0) << json;
  EXPECT_LE(number(json, "bounces"), 1.0) << json;
  EXPECT_GT(number(json, "peak_normal_force_n"), 40.0) << json;
  EXPECT_LT(number(json, "peak_normal_force_n"), 70.0) << json;
  EXPECT_EQ(number(json, "cycles"), 1500.0 + 25.0) << json;  // 6 s task + 25 tare cycles at 4 ms
  EXPECT_GT(number(json, "wall_s"), 0.0) << json;
  // The controller's log has one row per cycle; the plant's truth covers the run.
  const auto ctl = CsvTable::read((out / "controller.csv").string());
  EXPECT_EQ(ctl.rows(), 1525u);
  EXPECT_GT(CsvTable::read((out / "truth.csv").string()).rows(), 1500u);
  // bus.log is candump -l text: every line parses, SYNCs and both drives' TPDO1 are in it.
  std::ifstream log(out / "bus.log");
  std::string line;
  long frames = 0, syncs = 0, tpdo1 = 0;
  double previous_s = 0.0;
  while (std::getline(log, line)) {
    const auto entry = hil::can::parse_log_line(line);
    EXPECT_EQ(entry.interface, kLoopbackBusName);
    EXPECT_GE(entry.timestamp_s, previous_s) << line;
    previous_s = entry.timestamp_s;
    ++frames;
    syncs += entry.frame.id == 0x080;
    tpdo1 += entry.frame.id == 0x181 || entry.frame.id == 0x182;
  }
  EXPECT_GT(frames, 5 * 1525);
  EXPECT_GE(syncs, 1525);
  EXPECT_GE(tpdo1, 2 * 1525);
  EXPECT_GT(previous_s, 1.7e9);  // wall-clock timestamps (seconds since the epoch), as candump -l writes
  EXPECT_NE(read_file(out / "controller.log").find("task done: 1525 cycles"), std::string::npos);
  EXPECT_NE(read_file(out / "plant.log").find("stopped after"), std::string::npos);
}

TEST(LoopbackRun, ARefusedConfigurationIsBadInput) {
  spdlog::set_level(spdlog::level::off);
  auto opt = loopback_run(out_dir("refused"));
  opt.overrides = {"controller.lamda_in_nm=0.6"};  // the controller checks its keys
  EXPECT_EQ(run_scenario(opt), 2);
  opt.overrides = {"plant.step_s=-1.0"};
  EXPECT_EQ(run_scenario(opt), 2);
}

TEST(LoopbackRun, ARunPastItsTimeoutIsStoppedControllerFirstAndFails) {
  spdlog::set_level(spdlog::level::off);
  const auto out = out_dir("timeout");
  auto opt = loopback_run(out);
  opt.overrides = {"scenario.timeout_s=0.2"};
  EXPECT_EQ(run_scenario(opt), 1);
  // The controller stopped cleanly (its stop sequence ran and closed its log),
  // then the plant flushed its truth. The summary says the run failed and
  // why, with none of the task's figures (docs/safety.md).
  const auto json = read_file(out / "summary.json");
  EXPECT_NE(json.find("\"completed\": false"), std::string::npos) << json;
  EXPECT_NE(json.find("\"outcome\": \"failed\""), std::string::npos) << json;
  EXPECT_NE(json.find("scenario.timeout_s = 0.2 s"), std::string::npos) << json;
  EXPECT_NE(json.find("\"interrupted\": false"), std::string::npos) << json;
  EXPECT_NE(json.find("\"logs_complete\": true"), std::string::npos) << json;
  EXPECT_EQ(json.find("force_mean_n"), std::string::npos) << json;
  const auto ctl = CsvTable::read((out / "controller.csv").string());
  EXPECT_LT(ctl.rows(), 1525u);
  EXPECT_TRUE(fs::exists(out / "truth.csv"));
}

TEST(LoopbackRun, AnUnknownBusIsBadInput) {
  spdlog::set_level(spdlog::level::off);
  auto opt = loopback_run(out_dir("unknown_bus"));
  opt.bus = "ethercat";
  EXPECT_EQ(run_scenario(opt), 2);
}

// The second cell through the same loop: Uddin & Nasu's five-bar on its
// balancer, two CiA 402 drives and the 3-axis sensor behind a CiA 401
// module, hybrid control along the wall (hil/scenarios/fivebar_simulation.toml).
TEST(LoopbackRun, TheFivebarCellHoldsTheForceAlongTheWall) {
  spdlog::set_level(spdlog::level::warn);
  const auto out = out_dir("fivebar");
  RunOptions opt = loopback_run(out);
  opt.scenario_path = std::string(HIL_SOURCE_DIR) + "/hil/scenarios/fivebar_simulation.toml";
  ASSERT_EQ(run_scenario(opt), 0) << read_file(out / "controller.log");
  const std::string json = read_file(out / "summary.json");
  EXPECT_DOUBLE_EQ(number(json, "f_nd_n"), 5.0);
  // The paper's simulation: f_n held at 5 N, the path followed within 1 mm.
  EXPECT_NEAR(number(json, "force_mean_n"), 5.0, 0.1) << json;
  EXPECT_LT(number(json, "force_rms_error_n"), 0.2) << json;
  EXPECT_LT(number(json, "tangential_rms_error_m"), 1e-3) << json;
  EXPECT_NE(json.find("approach->hybrid"), std::string::npos) << json;
  EXPECT_NE(json.find("hybrid->done"), std::string::npos) << json;
  // One torque column per drive, limits from the device list (2.0, 3.9 N·m).
  EXPECT_NE(json.find("\"torque_limit_nm\": [2, 3.9]"), std::string::npos) << json;
  const auto ctl = CsvTable::read((out / "controller.csv").string());
  EXPECT_TRUE(ctl.has("tau2_nm"));
  EXPECT_FALSE(ctl.has("tau3_nm"));
  // The truth has the balancer's lift (the five-bar's own columns).
  const auto truth = CsvTable::read((out / "truth.csv").string());
  EXPECT_TRUE(truth.has("lift_y_n"));
}

// The elastic-joint cell end to end in one process: two geared drives with
// motor and load-side encoders (TPDO3), the ATI sensor, the ODE elastic arm
// cutting the weld bead under I.C.: the pass runs to its end, removes the
// bead down to at most 1 mm (Table 3), inside the motors' limits; the
// summary has the cell's keys.
TEST(LoopbackRun, TheElasticCellCutsTheBeadDownToOneMillimetre) {
  spdlog::set_level(spdlog::level::warn);
  const auto out = out_dir("elastic");
  RunOptions opt = loopback_run(out);
  opt.scenario_path = std::string(HIL_SOURCE_DIR) + "/hil/scenarios/elastic_ic.toml";
  ASSERT_EQ(run_scenario(opt), 0) << read_file(out / "controller.log");
  const std::string json = read_file(out / "summary.json");
  EXPECT_GT(number(json, "removed_volume_m3"), 5e-6) << json;
  EXPECT_LE(number(json, "remaining_height_max_m"), 1e-3) << json;
  EXPECT_GT(number(json, "remaining_height_max_m"), 0.0) << json;
  EXPECT_EQ(number(json, "saturated_cycles"), 0) << json;
  EXPECT_GT(number(json, "oscillation_rms_n"), 0.0) << json;
  // At rest before the cut I.C. leaves no static error (the springs' sag
  // is compensated; I.C.R.M. leaves 0.015 mm here, docs/results/barasuol.md).
  EXPECT_LT(number(json, "static_position_error_m"), 1e-5) << json;
  // Joint-side limits: 3.9 N·m motor side through the 100:1 reduction.
  EXPECT_NE(json.find("\"torque_limit_nm\": [390, 390]"), std::string::npos) << json;
  // The load-side encoders were on the bus (TPDO3 of nodes 1 and 2).
  const std::string bus = read_file(out / "bus.log");
  EXPECT_NE(bus.find(" 381#"), std::string::npos);
  EXPECT_NE(bus.find(" 382#"), std::string::npos);
}

// The lab's cell (hil/scenarios/elastic_ic_lab.toml: 1 ms, CAN FD, the
// sensor streaming, the delay prediction), its first 5 cm of bead run in
// lockstep: it cuts inside the limits (the remaining height of a pass
// stopped on the bead is not the cell's: the full pass is in
// docs/results/barasuol.md), leaves no static error, and its
// steady cycle is the bits docs/bus.md counts for it: SYNC 55, per drive
// a 16-byte FD TPDO1 72.6, TPDO2 48.6 (every SYNC in lockstep) and RPDO1
// 48.6, the sensor's two classic replies 135 + 115, and no READ_SG
// request: 644.6 bits, 64 % of a 1 ms period at 1 Mbit/s.
TEST(LoopbackRun, TheLabElasticCellRunsAtOneMillisecondOnCanFd) {
  spdlog::set_level(spdlog::level::warn);
  const auto out = out_dir("elastic_lab_short");
  RunOptions opt = loopback_run(out);
  opt.scenario_path = std::string(HIL_SOURCE_DIR) + "/hil/scenarios/elastic_ic_lab.toml";
  opt.pacing = "lockstep";
  opt.overrides = {"trajectory.path_end_m=[0.20, 0.0]"};
  ASSERT_EQ(run_scenario(opt), 0) << read_file(out / "controller.log");
  const std::string json = read_file(out / "summary.json");
  EXPECT_GT(number(json, "removed_volume_m3"), 0.0) << json;
  EXPECT_EQ(number(json, "saturated_cycles"), 0) << json;
  EXPECT_LT(number(json, "static_position_error_m"), 1e-5) << json;
  EXPECT_NEAR(number(json, "bits_per_cycle_median"), 55 + 2 * (72.6 + 48.6 + 48.6) + 135 + 115, 0.05) << json;
  const std::string bus = read_file(out / "bus.log");
  EXPECT_NE(bus.find(" 181##1"), std::string::npos);
  EXPECT_EQ(bus.find(" 381#"), std::string::npos);
}

// CAN FD (devices.can_fd) changes the bus, not the physics: the elastic
// cell's shortened pass (the first 5 cm of the bead) on FD has the classic
// run's truth.csv and summary (wall time and the bus load aside), and its
// bus carries each drive's 16-byte FD TPDO1 and no TPDO3.
TEST(LoopbackRun, TheElasticCellOnCanFdHasTheSamePhysicsAsOnClassicCan) {
  spdlog::set_level(spdlog::level::warn);
  const auto classic = out_dir("elastic_short_classic"), fd = out_dir("elastic_short_fd");
  for (const auto& out : {classic, fd}) {
    RunOptions opt = loopback_run(out);
    opt.scenario_path = std::string(HIL_SOURCE_DIR) + "/hil/scenarios/elastic_ic.toml";
    opt.overrides = {"trajectory.path_end_m=[0.20, 0.0]"};
    if (out == fd) opt.overrides.push_back("devices.can_fd=true");
    ASSERT_EQ(run_scenario(opt), 0) << read_file(out / "controller.log");
  }
  EXPECT_TRUE(read_file(classic / "truth.csv") == read_file(fd / "truth.csv")) << "truth.csv differs";
  auto physics = [](std::string json) {
    for (const char* key : {"wall_s", "max_cycle_compute_us", "overruns", "bus_load_worst_case"})
      json = std::regex_replace(json, std::regex(std::string("\"") + key + "\": [^\n]*\n"), "");
    json = std::regex_replace(json, std::regex(",?\n *\"cycle_timing\": [^\n]*"), "");
    return json;
  };
  const std::string jc = read_file(classic / "summary.json"), jf = read_file(fd / "summary.json");
  EXPECT_EQ(physics(jc), physics(jf));
  EXPECT_GT(number(jc, "removed_volume_m3"), 0.0) << jc;  // the short pass cuts
  const std::string bus = read_file(fd / "bus.log");
  for (const char* id : {" 181##1", " 182##1"}) {
    const auto at = bus.find(id);
    ASSERT_NE(at, std::string::npos) << id;
    const auto end = bus.find('\n', at);
    EXPECT_EQ(end - (at + std::string(id).size()), 32u) << "16 bytes: " << bus.substr(at, end - at);
  }
  EXPECT_EQ(bus.find(" 381#"), std::string::npos);
  EXPECT_EQ(bus.find(" 382#"), std::string::npos);
  EXPECT_NE(read_file(classic / "bus.log").find(" 381#"), std::string::npos);
  // The FD cycle is shorter on the wire than the classic one.
  EXPECT_LT(number(jf, "bits_per_cycle_median"), number(jc, "bits_per_cycle_median"));
}
