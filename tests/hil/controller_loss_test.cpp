// What the drives did after the controller was lost, from a bus log and a
// truth written here (hil/lib/controller_loss.hpp).
#include "hil/lib/controller_loss.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>

using namespace hil::runner;
using hil::can::CanFrame;
using hil::can::LogEntry;

namespace {

const ControllerLossLayout kCell{0x7F, {1, 2}, 0.004};

LogEntry at(double t_s, std::uint32_t id, std::initializer_list<std::uint8_t> data) {
  return LogEntry{t_s, "vcan0", CanFrame::classic(id, data)};
}

// Ten cycles from t = 100 s (SYNC, the drives' TPDO1, the RPDOs), the
// master's heartbeat every 20 ms; the controller dies after the tenth
// cycle's RPDOs (100.0375 s); the drives' heartbeats go on, drive 1 sends
// EMCY 0x8130 at 100.5375 s, drive 2 EMCY 0x8100 at 100.6 s.
std::vector<LogEntry> killed_run_log(bool drive2_faults = true) {
  std::vector<LogEntry> log;
  for (int k = 0; k < 10; ++k) {
    const double t = 100.0 + 0.004 * k;
    log.push_back(at(t, 0x080, {}));
    log.push_back(at(t + 0.0005, 0x181, {0, 0, 0, 0, 0, 0, 0, 0}));
    log.push_back(at(t + 0.0035, 0x201, {0x0F, 0, 10, 0}));
    log.push_back(at(t + 0.0035, 0x202, {0x0F, 0, 20, 0}));
    if (k % 5 == 0) log.push_back(at(t + 0.001, 0x77F, {0x05}));
  }
  log.push_back(at(100.010, 0x081, {0x30, 0x81, 0x11, 0, 0, 0, 0, 0}));  // before the loss: not its reaction
  for (double t = 100.05; t < 100.7; t += 0.05) log.push_back(at(t, 0x701, {0x05}));
  log.push_back(at(100.5375, 0x081, {0x30, 0x81, 0x11, 0, 0, 0, 0, 0}));
  if (drive2_faults) log.push_back(at(100.6, 0x082, {0x00, 0x81, 0x11, 0x01, 0, 0, 0, 0}));
  std::stable_sort(log.begin(), log.end(), [](const LogEntry& a, const LogEntry& b) { return a.timestamp_s < b.timestamp_s; });
  return log;
}

}  // namespace

TEST(ControllerLoss, TheMastersFramesAreTheOnesOnlyAMasterSends) {
  EXPECT_TRUE(is_master_frame(CanFrame::classic(0x080, {}), kCell)) << "SYNC";
  EXPECT_TRUE(is_master_frame(CanFrame::classic(0x000, {0x02, 0x00}), kCell)) << "NMT";
  EXPECT_TRUE(is_master_frame(CanFrame::classic(0x77F, {0x05}), kCell)) << "master heartbeat";
  EXPECT_TRUE(is_master_frame(CanFrame::classic(0x201, {0x0F, 0, 0, 0}), kCell)) << "RPDO1 of drive 1";
  EXPECT_TRUE(is_master_frame(CanFrame::classic(0x602, {0x40, 0, 0x10, 0, 0, 0, 0, 0}), kCell)) << "SDO request";
  EXPECT_FALSE(is_master_frame(CanFrame::classic(0x081, {0x30, 0x81}), kCell)) << "a drive's EMCY";
  EXPECT_FALSE(is_master_frame(CanFrame::classic(0x181, {0}), kCell)) << "a drive's TPDO1";
  EXPECT_FALSE(is_master_frame(CanFrame::classic(0x701, {0x05}), kCell)) << "a drive's heartbeat";
  EXPECT_FALSE(is_master_frame(CanFrame::classic(0x582, {0x60}), kCell)) << "an SDO response";
  EXPECT_FALSE(is_master_frame(CanFrame::classic(0x203, {0}), kCell)) << "node 3 is no drive of this cell";
}

TEST(ControllerLoss, TorqueZeroIsTheTimeFromTheLastMasterFrameToEachDrivesFaultEmcy) {
  const auto log = killed_run_log();
  const ControllerLoss loss = measure_controller_loss(log, nullptr, kCell);
  ASSERT_TRUE(loss.master_seen);
  EXPECT_NEAR(loss.last_master_frame_s, 100.0395, 1e-9);  // the tenth cycle's RPDOs: 100.036 + 0.0035
  EXPECT_EQ(loss.syncs, 10u);
  EXPECT_NEAR(loss.lost_at_s, 9 * 0.004, 1e-12);
  ASSERT_EQ(loss.drives.size(), 2u);
  EXPECT_EQ(loss.drives[0].emcy_code, 0x8130);
  EXPECT_NEAR(*loss.drives[0].torque_zero_after_s, 100.5375 - 100.0395, 1e-9);
  EXPECT_EQ(loss.drives[1].emcy_code, 0x8100);
  EXPECT_NEAR(*loss.drives[1].torque_zero_after_s, 100.6 - 100.0395, 1e-9);
  ASSERT_TRUE(loss.torque_zero_after_s);
  EXPECT_NEAR(*loss.torque_zero_after_s, 100.6 - 100.0395, 1e-9) << "the worst drive";
  EXPECT_FALSE(loss.truth_torque_zero_after_s) << "no truth given";
}

TEST(ControllerLoss, ADriveThatNeverFaultedLeavesNoWorstFigure) {
  const auto log = killed_run_log(false);
  const ControllerLoss loss = measure_controller_loss(log, nullptr, kCell);
  EXPECT_TRUE(loss.drives[0].torque_zero_after_s);
  EXPECT_FALSE(loss.drives[1].torque_zero_after_s);
  EXPECT_EQ(loss.drives[1].emcy_code, 0);
  EXPECT_FALSE(loss.torque_zero_after_s);
}

// The truth: the first row after the last SYNC's plant time (0.036 s) in
// which both commands are 0; a row at zero before it (the start) does not count.
TEST(ControllerLoss, TheTruthGivesTheFirstRowWithEveryTorqueCommandAtZero) {
  const auto path = (std::filesystem::temp_directory_path() / (std::to_string(::getpid()) + "_loss_truth.csv")).string();
  {
    std::ofstream f(path);
    f << "t_s,tau1_command_nm,tau2_command_nm,tau1_nm,tau2_nm\n0.000,0,0,0,0\n";
    for (int i = 1; i <= 700; ++i) {
      const double t = 0.001 * i;
      f << t << "," << (t < 0.5405 ? 3.0 : 0.0) << "," << (t < 0.6015 ? -1.0 : 0.0) << ",2.9,-0.9\n";
    }
  }
  const auto truth = CsvTable::read(path);
  const auto log = killed_run_log();
  const ControllerLoss loss = measure_controller_loss(log, &truth, kCell);
  ASSERT_TRUE(loss.truth_torque_zero_after_s);
  EXPECT_NEAR(*loss.truth_torque_zero_after_s, 0.602 - 0.036, 1e-9);
  std::remove(path.c_str());
}
