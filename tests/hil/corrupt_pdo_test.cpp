// The controller's plausibility checks against corrupted PDOs, in process
// over the loopback bus with the frames of one COB-ID altered
// (drivers/can/fault_injecting_bus.hpp): each fault here was UNSAFE in the
// committed campaign before the checks (docs/safety.md, "Corrupted PDOs":
// contact forces of 4.6 kN to 181 kN), and each must now stop the run,
// naming its check, before the contact force leaves the task's range.
#include <gtest/gtest.h>

#include <filesystem>

#include "hil/runner/faults_trial.hpp"
#include "hil/runner/run_steps.hpp"

using namespace hil::runner;
namespace fs = std::filesystem;

namespace {

struct Corruption {
  const char* name;
  std::uint32_t cob_id;
  std::uint64_t at_sync;
  std::uint64_t syncs;
  std::uint8_t byte;
  std::uint8_t mask;
};

TrialResult run_corrupted(const Corruption& c) {
  RunOptions opt;
  opt.scenario_path = std::string(HIL_SOURCE_DIR) + "/tests/hil/short_following.toml";
  opt.bus = "loopback";
  opt.pacing = "lockstep";
  opt.report = opt.progress = false;
  const Scenario scenario = prepare_scenario(opt);
  FaultSpec fault;
  fault.kind = FaultKind::kCorrupt;
  fault.at_sync = c.at_sync;
  fault.duration_syncs = c.syncs;
  hil::can::FrameFault f;
  f.cob_id = c.cob_id;
  f.action = hil::can::FrameFaultAction::kCorrupt;
  f.from_sync = c.at_sync;
  f.to_sync = c.at_sync + c.syncs;
  f.corrupt_byte = c.byte;
  f.corrupt_mask = c.mask;
  fault.frame_faults.push_back(f);
  const fs::path out = fs::temp_directory_path() / (std::string("hil_corrupt_pdo_test_") + c.name);
  fs::remove_all(out);
  fs::create_directories(out);
  return run_fault_trial(opt, scenario, fault, {1, 2}, 0.5, out, 135.0);
}

void expect_stopped_by(const Corruption& c, const char* check) {
  const TrialResult r = run_corrupted(c);
  EXPECT_EQ(r.exit_status, 1) << r.message;
  EXPECT_NE(r.message.find(check), std::string::npos) << r.message;
  EXPECT_EQ(r.verdict, "stopped") << r.message;
  ASSERT_TRUE(r.torque_zero_after_s) << r.message;
  EXPECT_LE(*r.torque_zero_after_s, 0.02);  // within a few periods, not the drives' 0.5 s
  EXPECT_LT(r.max_contact_force_after_n, 60.0);  // f_nd = 45 N; before: 7.9 kN
}

}  // namespace

// Seed 17787412105899378953: bit 27 of drive 1's velocity (+5392 rad/s):
// the law commanded ±245 / ±40 N·m and the tool hit at 0.94 m/s (7.9 kN).
TEST(CorruptPdo, AVelocityBitFlippedInTpdo1StopsOnTheMismatchCheck) {
  expect_stopped_by({"velocity", 0x181, 794, 29, 7, 0x08}, "check 'velocity against position difference'");
}

// Seed 10570960175625406499: bit 25 of drive 1's position for one SYNC
// (214 revolutions): 181 kN at 22 m/s before.
TEST(CorruptPdo, APositionBitFlippedInTpdo1StopsOnTheMismatchCheck) {
  expect_stopped_by({"position", 0x181, 176, 1, 3, 0x02}, "check 'velocity against position difference'");
}

// Seed 8584291564589919425: bit 13 of drive 2's target torque (+8192 per
// mille, clamped by the drive to 0x6072 = 40 N·m): 166 kN before.
TEST(CorruptPdo, ATargetTorqueBitFlippedInRpdo1StopsOnTheDriveStateCheck) {
  expect_stopped_by({"target", 0x202, 248, 180, 3, 0x20}, "limits a target torque this controller did not send");
}

// Seed 12283798851392868843: bit 1 of drive 1's controlword cleared
// (Disable voltage): drive 1 went limp, drive 2 pushed on; 85 kN before.
TEST(CorruptPdo, AControlwordBitFlippedInRpdo1StopsOnTheDriveStateCheck) {
  expect_stopped_by({"controlword", 0x201, 198, 64, 0, 0x02}, "left Operation enabled");
}

// Campaign seed of the re-run with the checks above: bit 8 of drive 2's
// target torque for one SYNC (+256 per mille, 10.2 N·m, within 0x6072 so
// not flagged by the drive): the task rode through with a contact force of
// 119.5 N. The drive's torque actual shows the torque nobody commanded.
TEST(CorruptPdo, ATargetTorqueAlteredWithinTheLimitStopsOnTheTorqueActualCheck) {
  expect_stopped_by({"target_in_range", 0x202, 655, 1, 3, 0x01}, "check 'torque actual against command'");
}
