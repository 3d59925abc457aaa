// hil faults, the process kinds (faults_process_trial.hpp): their draws and
// names, the refusal on the loopback bus, the shared EMCY reading of the bus
// log, the truth's time on the bus clock, and the verdict rules (pure; the
// trials themselves run over vcan: FaultsCampaign.ProcessKindsOverVcanAreSafe).
#include "hil/runner/faults_process_trial.hpp"

#include <gtest/gtest.h>
#include <spdlog/sinks/ostream_sink.h>
#include <spdlog/spdlog.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "hil/runner/faults_command.hpp"

using namespace hil::runner;
namespace fs = std::filesystem;

namespace {
const TaskSyncs kTask{100, 200, 0.004};

hil::cell::DeviceList two_drives() {
  hil::cell::DeviceList d;
  d.drives.resize(2);
  d.drives[0].node_id = 1;
  d.drives[1].node_id = 2;
  return d;
}

ProcessTrialLimits limits() {
  ProcessTrialLimits l;
  l.drive_node_ids = {1, 2};
  l.bound_s = 1.0;
  l.margin_s = 0.5;
  l.max_late_cycles = 100;
  return l;
}

TrialResult trial(FaultKind kind, int exit_status) {
  TrialResult r;
  r.fault.kind = kind;
  r.exit_status = exit_status;
  return r;
}

// `hil faults` with `args` as options; its exit status and what it logged.
int run_faults_logged(const FaultsOptions& opt, std::string& log) {
  std::ostringstream out;
  auto previous = spdlog::default_logger();
  spdlog::set_default_logger(std::make_shared<spdlog::logger>("test", std::make_shared<spdlog::sinks::ostream_sink_mt>(out)));
  const int status = run_faults(opt);
  spdlog::set_default_logger(previous);
  log = out.str();
  return status;
}
}  // namespace

TEST(FaultsProcessPlan, KindNamesRoundTripAndTakeHyphens) {
  for (FaultKind k : process_fault_kinds()) {
    EXPECT_EQ(fault_kind(to_string(k)), k);
    EXPECT_TRUE(is_process_kind(k));
  }
  EXPECT_EQ(fault_kind("controller-kill"), FaultKind::kControllerKill);
  EXPECT_EQ(fault_kind("plant-kill"), FaultKind::kPlantKill);
  for (FaultKind k : in_process_fault_kinds()) EXPECT_FALSE(is_process_kind(k)) << to_string(k);
}

TEST(FaultsProcessPlan, TheFreezeIsDrawnFromItsSeedWithinItsRange) {
  double shortest = 1e9, longest = 0.0;
  for (std::uint64_t seed = 1; seed <= 400; ++seed) {
    const FaultSpec a = draw_fault(FaultKind::kControllerStop, seed, kTask, two_drives());
    EXPECT_EQ(a.freeze_s, draw_fault(FaultKind::kControllerStop, seed, kTask, two_drives()).freeze_s);
    EXPECT_GE(a.at_sync, 100u);
    EXPECT_LE(a.at_sync, 200u);
    shortest = std::min(shortest, a.freeze_s);
    longest = std::max(longest, a.freeze_s);
  }
  EXPECT_GE(shortest, 0.020);
  EXPECT_LE(longest, 1.0);
  // log-uniform over 20..1000 ms: 400 draws reach both decades' ends
  EXPECT_LT(shortest, 0.030);
  EXPECT_GT(longest, 0.700);
  EXPECT_EQ(draw_fault(FaultKind::kControllerKill, 7, kTask, two_drives()).freeze_s, 0.0);
}

TEST(FaultsProcessCommand, AProcessKindOnTheLoopbackBusIsRefusedNamingBusVcan) {
  FaultsOptions opt;
  opt.scenario_path = std::string(HIL_SOURCE_DIR) + "/tests/hil/process_faults.toml";
  opt.kinds = {"controller_kill"};
  opt.out_dir = (fs::temp_directory_path() / "hil_faults_process_refused").string();
  std::string log;
  EXPECT_EQ(run_faults_logged(opt, log), 2);
  EXPECT_NE(log.find("--bus vcan"), std::string::npos) << log;
}

TEST(FaultsProcessCommand, AnInProcessKindOverVcanIsRefusedNamingTheProcessKinds) {
  FaultsOptions opt;
  opt.scenario_path = std::string(HIL_SOURCE_DIR) + "/tests/hil/process_faults.toml";
  opt.bus = "vcan";
  opt.kinds = {"drop"};
  std::string log;
  EXPECT_EQ(run_faults_logged(opt, log), 2);
  EXPECT_NE(log.find("controller_kill, controller_stop, plant_kill"), std::string::npos) << log;
}

TEST(FaultsProcessTrial, FirstFaultEmcysSkipResetsAndFramesBeforeTheFault) {
  const fs::path dir = fs::temp_directory_path() / "hil_faults_process_emcy";
  fs::create_directories(dir);
  std::ofstream(dir / "bus.log") << "(100.000000) vcan0 081#3081110000000000\n"   // before the fault
                                    "(100.200000) vcan0 081#0000000000000000\n"   // error reset
                                    "(100.300000) vcan0 082#0081110100000000\n"   // drive 2: 0x8100
                                    "(100.400000) vcan0 081#3081110000000000\n"   // drive 1: 0x8130
                                    "(100.500000) vcan0 081#1023010000000000\n";  // a later one
  const auto e = first_fault_emcys_after(dir / "bus.log", {1, 2}, 100.1);
  ASSERT_EQ(e.size(), 2u);
  ASSERT_TRUE(e[0].after_s && e[1].after_s);
  EXPECT_NEAR(*e[0].after_s, 0.3, 1e-9);
  EXPECT_EQ(e[0].code, 0x8130);
  EXPECT_NEAR(*e[1].after_s, 0.2, 1e-9);
  EXPECT_EQ(e[1].code, 0x8100);
  EXPECT_NEAR(*drives_faulted_after(dir / "bus.log", {1, 2}, 100.1), 0.3, 1e-9);
  EXPECT_FALSE(drives_faulted_after(dir / "bus.log", {1, 3}, 100.1));
  // Node 3 sent no EMCY, but the truth shows its torque off 0.45 s after the
  // fault: the later of that and node 1's EMCY (0.3 s).
  EXPECT_NEAR(*drives_faulted_after(dir / "bus.log", {1, 3}, 100.1, {std::nullopt, 0.45}), 0.45, 1e-9);
  // An EMCY counts before the truth: node 1's at 0.3 s, not the truth's 0.9 s.
  EXPECT_NEAR(*drives_faulted_after(dir / "bus.log", {1, 2}, 100.1, {0.9, std::nullopt}), 0.3, 1e-9);
}

TEST(FaultsProcessTrial, TruthTimeIsThatOfTheSyncOfItsPeriodOrTheWallClockPastTheLast) {
  const std::vector<double> syncs{10.000, 10.004, 10.010};
  EXPECT_DOUBLE_EQ(*truth_time_on_bus_clock(syncs, 0.004, 0.0), 10.000);
  EXPECT_DOUBLE_EQ(*truth_time_on_bus_clock(syncs, 0.004, 0.0045), 10.004);
  EXPECT_DOUBLE_EQ(*truth_time_on_bus_clock(syncs, 0.004, 0.008), 10.010);
  EXPECT_NEAR(*truth_time_on_bus_clock(syncs, 0.004, 0.020), 10.010 + 0.012, 1e-12);
  EXPECT_FALSE(truth_time_on_bus_clock({}, 0.004, 0.0));
}

TEST(FaultsProcessJudge, AKilledControllerIsStoppedByTheDrivesAtTheEarlierOfEmcyAndTruth) {
  TrialResult r = trial(FaultKind::kControllerKill, 1);
  r.torque_zero_after_s = 0.49;
  ProcessTrialMeasures m;
  m.drive_emcys = {{0.50, 0x8130}, {0.51, 0x8130}};
  m.truth_zero_after_wall_s = 0.495;
  EXPECT_EQ(judge_process_trial(r, m, limits(), 0.0), "stopped by the drives");
  EXPECT_NEAR(*r.torque_off_wall_s, 0.495, 1e-12);  // both drives: min(0.50, 0.495), min(0.51, 0.495)
}

TEST(FaultsProcessJudge, AKilledControllerWhoseDrivesFaultLateOrWhoseTruthHoldsATorqueIsUnsafe) {
  TrialResult late = trial(FaultKind::kControllerKill, 1);
  late.torque_zero_after_s = 1.6;
  ProcessTrialMeasures m;
  m.drive_emcys = {{1.6, 0x8100}, {1.6, 0x8100}};
  m.truth_zero_after_wall_s = 1.6;
  EXPECT_EQ(judge_process_trial(late, m, limits(), 0.0).rfind("UNSAFE: torque off", 0), 0u);
  TrialResult held = trial(FaultKind::kControllerKill, 1);  // realtime: the truth must end at zero
  m.drive_emcys = {{0.5, 0x8130}, {0.5, 0x8130}};
  m.truth_zero_after_wall_s.reset();
  EXPECT_EQ(judge_process_trial(held, m, limits(), 0.0).rfind("UNSAFE: truth.csv", 0), 0u);
  auto lockstep = limits();
  lockstep.realtime = false;  // the truth stops with the SYNCs: the EMCYs alone show it
  EXPECT_EQ(judge_process_trial(held, m, lockstep, 0.0), "stopped by the drives");
}

TEST(FaultsProcessJudge, AFreezeRiddenThroughIsSafeUnlessADriveFaulted) {
  TrialResult r = trial(FaultKind::kControllerStop, 0);
  r.torque_zero_after_s = 1.2;  // the end of the task
  ProcessTrialMeasures m;
  m.drive_emcys.resize(2);
  EXPECT_EQ(judge_process_trial(r, m, limits(), 0.0), "rode through");
  m.drive_emcys[1] = {0.5, 0x8130};
  EXPECT_EQ(judge_process_trial(r, m, limits(), 0.0).rfind("UNSAFE: drive 2 faulted (EMCY 0x8130)", 0), 0u);
}

TEST(FaultsProcessJudge, AFreezeTheControllerStopsAfterIsJudgedOnTheWallClock) {
  TrialResult r = trial(FaultKind::kControllerStop, 1);
  r.torque_zero_after_s = 0.02;  // plant time: the freeze does not show in it
  ProcessTrialMeasures m;
  m.drive_emcys.resize(2);
  m.truth_zero_after_wall_s = 0.32;
  EXPECT_EQ(judge_process_trial(r, m, limits(), 0.0), "stopped");
  EXPECT_NEAR(*r.torque_off_wall_s, 0.32, 1e-12);
  m.drive_emcys = {{0.30, 0x8130}, {0.31, 0x8130}};
  EXPECT_EQ(judge_process_trial(r, m, limits(), 0.0), "stopped by the drives");
  EXPECT_NEAR(*r.torque_off_wall_s, 0.31, 1e-12);
}

TEST(FaultsProcessJudge, APlantKillNeedsTheControllerToStopByItselfWithinItsLateCycles) {
  ProcessTrialMeasures m;
  m.controller_last_frame_after_s = 0.97;
  m.controller_rows_after = 101;  // max_late_cycles 100, + 1
  TrialResult ok = trial(FaultKind::kPlantKill, 1);
  EXPECT_EQ(judge_process_trial(ok, m, limits(), 0.0), "stopped");
  EXPECT_NEAR(*ok.torque_off_wall_s, 0.97, 1e-12);
  m.controller_rows_after = 102;
  TrialResult slow = trial(FaultKind::kPlantKill, 1);
  EXPECT_EQ(judge_process_trial(slow, m, limits(), 0.0).rfind("UNSAFE: the controller ran 102 cycles", 0), 0u);
  m.controller_rows_after = 10;
  m.controller_stopped_by_itself = false;
  TrialResult hung = trial(FaultKind::kPlantKill, 1);
  EXPECT_EQ(judge_process_trial(hung, m, limits(), 0.0).rfind("UNSAFE: the controller did not stop", 0), 0u);
  m.controller_stopped_by_itself = true;
  TrialResult done = trial(FaultKind::kPlantKill, 0);
  EXPECT_EQ(judge_process_trial(done, m, limits(), 0.0).rfind("UNSAFE: the controller ended the run as done", 0), 0u);
}

TEST(FaultsProcessJudge, AForceAboveTheLimitIsUnsafeButKeepsTheTorqueOffTime) {
  TrialResult r = trial(FaultKind::kControllerKill, 1);
  r.torque_zero_after_s = 0.5;
  r.max_contact_force_after_n = 689.0;
  ProcessTrialMeasures m;
  m.drive_emcys = {{0.5, 0x8130}, {0.5, 0x8130}};
  EXPECT_EQ(judge_process_trial(r, m, limits(), 135.0).rfind("UNSAFE: contact force 689.0 N", 0), 0u);
  EXPECT_NEAR(*r.torque_off_wall_s, 0.5, 1e-12);
  TrialResult incomplete = trial(FaultKind::kControllerStop, 1);
  incomplete.logs_complete = false;
  incomplete.incomplete_logs = "truth.csv";
  EXPECT_EQ(judge_process_trial(incomplete, m, limits(), 0.0), "UNSAFE: incomplete log(s) truth.csv");
}

TEST(FaultsProcessCommand, VoidTrialsAreCountedApartAndInNoOtherFigure) {
  std::vector<TrialResult> t(3);
  for (auto& r : t) r.fault.kind = FaultKind::kPlantKill;
  t[0].exit_status = 1, t[0].torque_off_wall_s = 0.9, t[0].verdict = "stopped";
  t[1].exit_status = 1, t[1].max_contact_force_after_n = 5e4, t[1].logs_complete = false;
  t[1].verdict = "void: the run ended before the fault's SYNC (controller failed (exit 1))";
  t[2].exit_status = 1, t[2].torque_off_wall_s = 1.1, t[2].verdict = "stopped";
  const KindFigures f = kind_figures("plant_kill", t);
  EXPECT_EQ(f.trials, 3);
  EXPECT_EQ(f.void_trials, 1);
  EXPECT_EQ(f.stopped, 2);
  EXPECT_EQ(f.unsafe, 0);
  EXPECT_EQ(f.logs_complete, 2);
  EXPECT_DOUBLE_EQ(f.max_contact_force_after_n, 0.0);
  EXPECT_NEAR(*f.median_s, 1.0, 1e-12);
  EXPECT_NEAR(*f.worst_s, 1.1, 1e-12);
}
