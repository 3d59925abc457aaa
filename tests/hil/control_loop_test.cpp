// ControlLoop (the controller program's cycle) against the plant over the
// in-process loopback bus: no kernel CAN, no processes. The vcan tests run
// the same code as build/bin/controller.
#include "hil/controller/control_loop.hpp"

#include <gtest/gtest.h>
#include <spdlog/spdlog.h>
#include <unistd.h>

#include <atomic>
#include <cmath>
#include <cstring>
#include <fstream>
#include <string>
#include <thread>
#include <vector>
#include <cstdio>

#include "drivers/can/loopback_bus.hpp"
#include "plant/plant_config.hpp"
#include "plant/plant_host.hpp"
#include "plant/plant_loop.hpp"

namespace hil::controller {
namespace {

const std::string kScenario = std::string(HIL_SOURCE_DIR) + "/tests/hil/short_following.toml";

// The plant in its own thread on one endpoint of a loopback network; the
// controller's loop on the other.
struct Cell {
  plant::PlantConfig plant_cfg = plant::load_plant_config(kScenario);
  std::shared_ptr<can::LoopbackNetwork> net = can::LoopbackNetwork::create("control_loop_test");
  std::unique_ptr<can::CanBus> plant_bus = net->endpoint();
  std::unique_ptr<can::CanBus> ctl_bus = net->endpoint();
  plant::PlantHost host{*plant_bus, plant_cfg};
  std::atomic<bool> plant_stop{false};
  std::thread plant_thread{[this] { plant::serve_bus(host, *plant_bus, plant_stop); }};

  ~Cell() { stop_plant(); }
  void stop_plant() {
    plant_stop = true;
    if (plant_thread.joinable()) plant_thread.join();
  }
};

ControllerProgramConfig lockstep_config() {
  auto cfg = load_controller_config(kScenario);
  cfg.pacing.realtime = false;
  return cfg;
}

TEST(ControlLoop, RunsTheFollowingTaskAgainstThePlantAndLogsEveryCycle) {
  spdlog::set_level(spdlog::level::warn);
  Cell cell;
  const auto cfg = lockstep_config();
  ControlLoop loop(*cell.ctl_bus, cfg, "loopback");
  loop.bring_up();
  EXPECT_NE(loop.sensor_identity().find("serial 'FTEMU001'"), std::string::npos) << loop.sensor_identity();
  const std::string log_path = "/tmp/control_loop_test_" + std::to_string(::getpid()) + ".csv";
  CycleLog log(log_path, loop.log_layout());
  std::size_t f_n_index = 0;
  while (std::strcmp(loop.log_layout().signals[f_n_index].name, "f_n_n") != 0) ++f_n_index;
  double f_n_sum = 0.0, last_task_t = -1.0;
  long f_n_count = 0, observed = 0;
  bool monotonic = true;
  const std::atomic<bool> stop{false};
  const auto res = loop.run(stop, &log, [&](const CycleRecord& r, double task_t_s) {
    ++observed;
    if (task_t_s < last_task_t) monotonic = false;
    last_task_t = task_t_s;
    if (std::strcmp(r.phase, "constrained") == 0 && task_t_s > 3.5 && task_t_s < 4.8) {
      f_n_sum += r.signals[f_n_index];
      ++f_n_count;
    }
  });
  ASSERT_EQ(exit_code(res), 0) << res.fault;
  EXPECT_TRUE(res.fault.empty());
  // The law's phase switches come back with the result (no logging in the cycle).
  ASSERT_FALSE(res.events.empty());
  EXPECT_NE(std::string(res.events.front().c_str()).find("->"), std::string::npos) << res.events.front().c_str();
  EXPECT_EQ(res.cycles, res.total_cycles);
  EXPECT_EQ(observed, res.cycles);
  EXPECT_TRUE(monotonic);
  EXPECT_EQ(res.overruns, 0);  // lockstep: no deadline but the feedback's
  ASSERT_GT(f_n_count, 200);
  // Measured 43.77 N (2026-12-21): with ξ̂ the paper's constant (0 without a
  // process) the probe's Coulomb friction (workpiece.friction_mu 0.1) is no
  // longer compensated by a learnt ξ̂, and the slow force integral has not
  // closed that gap this early in the feed (docs/results/README.md, issue 13).
  EXPECT_NEAR(f_n_sum / static_cast<double>(f_n_count), cfg.pagilla.controller.constrained.f_nd_n, 1.5);
  // Every cycle is in the log behind the header (the run closed it).
  std::ifstream in(log_path);
  long lines = 0;
  for (std::string line; std::getline(in, line);) ++lines;
  EXPECT_EQ(lines, res.cycles + 1);
  ::unlink(log_path.c_str());
  // The drives were disabled and put in NMT Stopped at the end.
  cell.stop_plant();
  EXPECT_TRUE(cell.host.drives_stopped());
}

// The columns of a cycle log row that are physics (not wall-clock timing).
std::string physics_columns(const std::string& row) {
  // compute_us, cycle_us, overrun and wall_s are the last four columns.
  std::size_t cut = row.size();
  for (int i = 0; i < 4; ++i) cut = row.rfind(',', cut - 1);
  return row.substr(0, cut);
}

TEST(ControlLoop, LockstepRunsOfAScenarioAreIdenticalCycleForCycle) {
  spdlog::set_level(spdlog::level::warn);
  std::vector<std::string> runs[2];
  for (auto& rows : runs) {
    Cell cell;
    const auto cfg = lockstep_config();
    ControlLoop loop(*cell.ctl_bus, cfg, "loopback");
    loop.bring_up();
    const std::atomic<bool> stop{false};
    const auto layout = loop.log_layout();
    const auto res = loop.run(stop, nullptr, [&](const CycleRecord& r, double) {
      rows.push_back(physics_columns(layout.format(r)));
    });
    ASSERT_EQ(exit_code(res), 0) << res.fault;
    // The task's first cycle answers SYNC number lockstep_start_sync, however
    // many SYNCs the bring-up took: t_s = (that number - 1) T.
    ASSERT_FALSE(rows.empty());
    const double t0_s = (cfg.pacing.lockstep_start_sync - 1) * cfg.pacing.period_s;
    EXPECT_EQ(rows.front().substr(0, rows.front().find(',', 2)), "0," + std::string(
        [&] { char b[32]; std::snprintf(b, sizeof b, "%.6f", t0_s); return std::string(b); }()));
  }
  ASSERT_EQ(runs[0].size(), runs[1].size());
  for (std::size_t i = 0; i < runs[0].size(); ++i) ASSERT_EQ(runs[0][i], runs[1][i]) << "cycle " << i;
}

TEST(ControlLoop, APlantThatStopsAnsweringIsAFaultNamingTheDrives) {
  spdlog::set_level(spdlog::level::off);
  Cell cell;
  auto cfg = lockstep_config();
  cfg.pacing.lockstep_timeout_s = 0.05;
  ControlLoop loop(*cell.ctl_bus, cfg, "loopback");
  loop.bring_up();
  const std::atomic<bool> stop{false};
  const auto res = loop.run(stop, nullptr, [&](const CycleRecord&, double task_t_s) {
    if (task_t_s >= 1.0 && !cell.plant_stop) cell.plant_stop = true;  // the plant dies at t = 1 s
  });
  EXPECT_EQ(exit_code(res), 1);
  EXPECT_NE(res.fault.find("no TPDO from drive(s) 1 2"), std::string::npos) << res.fault;
  EXPECT_NE(res.fault.find("loopback"), std::string::npos) << res.fault;
  EXPECT_LT(res.cycles, res.total_cycles);
  EXPECT_EQ(res.late_cycles, cfg.pacing.max_late_cycles);  // tolerated, then the fault
}

TEST(ControlLoop, StopEndsTheRunCleanly) {
  spdlog::set_level(spdlog::level::off);
  Cell cell;
  const auto cfg = lockstep_config();
  ControlLoop loop(*cell.ctl_bus, cfg, "loopback");
  loop.bring_up();
  std::atomic<bool> stop{false};
  const auto res = loop.run(stop, nullptr, [&](const CycleRecord&, double task_t_s) {
    if (task_t_s >= 0.5) stop = true;  // SIGINT, as the program's handler sets it
  });
  EXPECT_EQ(exit_code(res), 130);
  EXPECT_NE(res.fault.find("interrupted"), std::string::npos) << res.fault;
  cell.stop_plant();
  EXPECT_TRUE(cell.host.drives_stopped());
}

TEST(ControlLoop, RunningWithoutBringUpIsAFaultNotACrash) {
  spdlog::set_level(spdlog::level::off);
  auto net = can::LoopbackNetwork::create("control_loop_test_nobody");
  auto bus = net->endpoint();
  ControlLoop loop(*bus, lockstep_config(), "loopback");
  const std::atomic<bool> stop{false};
  const auto res = loop.run(stop, nullptr);
  EXPECT_EQ(exit_code(res), 1);
  EXPECT_NE(res.fault.find("bring_up"), std::string::npos) << res.fault;
}

}  // namespace
}  // namespace hil::controller
