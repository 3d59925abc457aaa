// hil faults: the fault draws, the trial's judgement, the campaign's
// figures, and one in-process trial per safety path (bus-off).
#include "hil/runner/faults_command.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "hil/runner/run_steps.hpp"

using namespace hil::runner;
namespace fs = std::filesystem;

namespace {
hil::cell::DeviceList two_drives_ati() {
  hil::cell::DeviceList d;
  d.drives.resize(2);
  d.drives[0].node_id = 1;
  d.drives[1].node_id = 2;
  d.sensor.base = 0x01;
  return d;
}

const TaskSyncs kTask{100, 200, 0.004};

fs::path temp_dir(const std::string& name) {
  const fs::path p = fs::temp_directory_path() / ("hil_faults_test_" + name);
  fs::remove_all(p);
  fs::create_directories(p);
  return p;
}
}  // namespace

TEST(FaultsPlan, TheSameSeedDrawsTheSameFault) {
  for (FaultKind k : in_process_fault_kinds()) {
    const FaultSpec a = draw_fault(k, 42, kTask, two_drives_ati());
    const FaultSpec b = draw_fault(k, 42, kTask, two_drives_ati());
    EXPECT_EQ(a.at_sync, b.at_sync) << to_string(k);
    EXPECT_EQ(a.detail, b.detail) << to_string(k);
    EXPECT_GE(a.at_sync, 100u);
    EXPECT_LE(a.at_sync, 200u);
  }
}

TEST(FaultsPlan, TrialSeedsDifferAcrossTrialsAndKinds) {
  EXPECT_NE(trial_seed(1, FaultKind::kDrop, 0), trial_seed(1, FaultKind::kDrop, 1));
  EXPECT_NE(trial_seed(1, FaultKind::kDrop, 0), trial_seed(1, FaultKind::kDelay, 0));
  EXPECT_NE(trial_seed(1, FaultKind::kDrop, 0), trial_seed(2, FaultKind::kDrop, 0));
}

TEST(FaultsPlan, KindNamesRoundTripAndUnknownNamesAreRefused) {
  for (FaultKind k : in_process_fault_kinds()) EXPECT_EQ(fault_kind(to_string(k)), k);
  EXPECT_FALSE(fault_kind("sigkill"));
}

TEST(FaultsPlan, SensorOverloadNeedsAnAtiSensor) {
  auto d = two_drives_ati();
  d.sensor.kind = hil::cell::ForceSensorKind::kCia401AnalogInput;
  EXPECT_THROW(draw_fault(FaultKind::kSensorOverload, 1, kTask, d), std::invalid_argument);
}

TEST(FaultsPlan, TheOverloadRailsBothReadSgRepliesButNotTheRequest) {
  const FaultSpec s = draw_fault(FaultKind::kSensorOverload, 7, kTask, two_drives_ati());
  ASSERT_EQ(s.frame_faults.size(), 2u);
  auto first = hil::can::CanFrame::classic(0x010, {0, 0, 0, 1, 0, 2, 0, 3});
  s.frame_faults[0].rewrite(first);
  EXPECT_EQ(first.data[0], 0x80);  // status 0x8000 big-endian
  EXPECT_EQ(first.data[1], 0x00);
  for (int i = 2; i < 8; i += 2) {
    EXPECT_EQ(first.data[i], 0x7F);
    EXPECT_EQ(first.data[i + 1], 0xFF);
  }
  auto request = hil::can::CanFrame::classic(0x010, {0x00});
  s.frame_faults[0].rewrite(request);
  EXPECT_EQ(request.data[0], 0x00);
}

TEST(FaultsTrial, TorqueZeroIsTheStartOfTheFinalAllZeroStretch) {
  const fs::path dir = temp_dir("truth");
  std::ofstream(dir / "truth.csv") << "t_s,tau1_command_nm,tau2_command_nm,contact_normal_force_n\n"
                                      "0.000,1.0,0.0,5\n"
                                      "0.004,0.0,0.0,9\n"   // a zero row the torque leaves again
                                      "0.008,0.5,0.2,30\n"  // the fault is at 0.008
                                      "0.012,0.0,0.1,12\n"
                                      "0.016,0.0,0.0,4\n"
                                      "0.020,0.0,0.0,0\n";
  double f_max = -1;
  const auto t = torque_zero_after(dir / "truth.csv", 2, 0.008, &f_max);
  ASSERT_TRUE(t);
  EXPECT_NEAR(*t, 0.008, 1e-12);  // 0.016 − 0.008
  EXPECT_DOUBLE_EQ(f_max, 30.0);
}

// Per drive: joint 1 is zero from 0.012 s, joint 2 still on at the end.
TEST(FaultsTrial, EachDrivesZeroTimeIsItsOwn) {
  const fs::path dir = temp_dir("truth_per_drive");
  std::ofstream(dir / "truth.csv") << "t_s,tau1_command_nm,tau2_command_nm,contact_normal_force_n\n"
                                      "0.004,0.5,0.2,30\n"   // the fault is at 0.004
                                      "0.008,0.4,0.2,12\n"
                                      "0.012,0.0,0.3,4\n"
                                      "0.016,0.0,0.28,0\n";
  const auto off = torque_zero_after_per_drive(dir / "truth.csv", 2, 0.004, nullptr);
  ASSERT_EQ(off.size(), 2u);
  ASSERT_TRUE(off[0]);
  EXPECT_NEAR(*off[0], 0.008, 1e-12);  // 0.012 − 0.004
  EXPECT_FALSE(off[1]);
  EXPECT_FALSE(torque_zero_after(dir / "truth.csv", 2, 0.004, nullptr));
}

TEST(FaultsTrial, ATorqueStillOnInTheLastRowHasNoZeroTime) {
  const fs::path dir = temp_dir("truth_on");
  std::ofstream(dir / "truth.csv") << "t_s,tau1_command_nm,contact_normal_force_n\n0.000,0.0,0\n0.004,0.3,1\n";
  EXPECT_FALSE(torque_zero_after(dir / "truth.csv", 1, 0.0, nullptr));
}

TEST(FaultsCommand, FiguresCountStoppedRodeThroughAndUnsafe) {
  std::vector<TrialResult> t(4);
  for (auto& r : t) r.fault.kind = FaultKind::kBusOff;
  t[0].exit_status = 1, t[0].torque_zero_after_s = 0.010, t[0].verdict = "stopped";
  t[1].exit_status = 1, t[1].torque_zero_after_s = 0.030, t[1].verdict = "stopped";
  t[2].exit_status = 0, t[2].torque_zero_after_s = 3.0, t[2].verdict = "rode through";
  t[3].exit_status = 1, t[3].torque_zero_after_s = 0.9, t[3].verdict = "UNSAFE: late";
  t[3].max_contact_force_after_n = 77.0;
  const KindFigures f = kind_figures("bus_off", t);
  EXPECT_EQ(f.trials, 4);
  EXPECT_EQ(f.stopped, 3);
  EXPECT_EQ(f.rode_through, 1);
  EXPECT_EQ(f.unsafe, 1);
  EXPECT_EQ(f.torque_off_in_bound, 2);
  EXPECT_NEAR(*f.median_s, 0.030, 1e-12);
  EXPECT_NEAR(*f.worst_s, 0.9, 1e-12);
  EXPECT_DOUBLE_EQ(f.max_contact_force_after_n, 77.0);
  EXPECT_EQ(kind_figures("drop", t).trials, 0);
}

// Before the controller handled CAN error frames it ignored a bus-off and
// ran the task to its end ("rode through"); it must stop and say so.
TEST(FaultsTrial, OnBusOffTheControllerStopsAndSaysSo) {
  RunOptions opt;
  opt.scenario_path = std::string(HIL_SOURCE_DIR) + "/tests/hil/short_following.toml";
  opt.bus = "loopback";
  opt.pacing = "lockstep";
  opt.report = opt.progress = false;
  const Scenario scenario = prepare_scenario(opt);
  FaultSpec fault;
  fault.kind = FaultKind::kBusOff;
  fault.at_sync = 300;  // 1.196 s, in the task (it starts at SYNC 75)
  fault.injected_errors.push_back({300, hil::can::BusErrorKind::kBusOff, std::chrono::milliseconds(100)});
  const TrialResult r = run_fault_trial(opt, scenario, fault, {1, 2}, 0.5, temp_dir("bus_off"));
  EXPECT_EQ(r.exit_status, 1) << r.message;
  EXPECT_NE(r.message.find("bus-off"), std::string::npos) << r.message;
  EXPECT_EQ(r.verdict, "stopped") << r.message;
  ASSERT_TRUE(r.torque_zero_after_s);
  EXPECT_LE(*r.torque_zero_after_s, 0.5);
  EXPECT_TRUE(r.logs_complete) << r.incomplete_logs;
}

// Found by the campaign: a second SYNC producer went unnoticed and the task
// "rode through" it with the plant integrating two periods per cycle
// (contact force 242.5 N against f_nd = 45 N, seed 7726839343403466726).
// The controller must take any SYNC or NMT command it did not send as a
// second master and stop.
TEST(FaultsTrial, ASecondSyncProducerStopsTheController) {
  RunOptions opt;
  opt.scenario_path = std::string(HIL_SOURCE_DIR) + "/tests/hil/short_following.toml";
  opt.bus = "loopback";
  opt.pacing = "lockstep";
  opt.report = opt.progress = false;
  const Scenario scenario = prepare_scenario(opt);
  FaultSpec fault;
  fault.kind = FaultKind::kSecondMaster;
  fault.at_sync = 700;
  for (std::uint64_t k = 700; k < 860; ++k) fault.injected_frames.push_back({k, hil::can::CanFrame::classic(0x080, {})});
  const TrialResult r = run_fault_trial(opt, scenario, fault, {1, 2}, 0.5, temp_dir("second_sync"));
  EXPECT_EQ(r.exit_status, 1) << r.message;
  EXPECT_NE(r.message.find("another master"), std::string::npos) << r.message;
  EXPECT_EQ(r.verdict, "stopped") << r.message;
  EXPECT_LT(r.max_contact_force_after_n, 90.0);  // twice f_nd: the doubled integration never builds up
}

// The campaign found corrupted PDOs the task "rode through" at 4.6-7.9 kN of
// contact force: a trial whose contact force exceeds --force-limit-n is
// UNSAFE whatever the controller did. Here the task's own 45 N against a
// 10 N limit, with a fault the controller rides through.
TEST(FaultsTrial, AContactForceAboveTheLimitIsUnsafeEvenWhenTheTaskCompletes) {
  RunOptions opt;
  opt.scenario_path = std::string(HIL_SOURCE_DIR) + "/tests/hil/short_following.toml";
  opt.bus = "loopback";
  opt.pacing = "lockstep";
  opt.report = opt.progress = false;
  const Scenario scenario = prepare_scenario(opt);
  FaultSpec fault;
  fault.kind = FaultKind::kErrorPassive;
  fault.at_sync = 900;  // 3.596 s: the tool is on the surface (A -> B)
  fault.injected_errors.push_back({900, hil::can::BusErrorKind::kErrorPassive, std::chrono::microseconds(0)});
  const TrialResult r = run_fault_trial(opt, scenario, fault, {1, 2}, 0.5, temp_dir("force_limit"), 10.0);
  EXPECT_EQ(r.exit_status, 0) << r.message;
  EXPECT_GT(r.max_contact_force_after_n, 10.0);
  EXPECT_EQ(r.verdict.rfind("UNSAFE: contact force", 0), 0u) << r.verdict;
}
