// Cia402Drive on the loopback bus: PDO state walk, torque latch and clamp,
// unit conversion at the edge, CST-only mode, fault injection and reset,
// and the safety supervision (heartbeat timeout, NMT stop, SYNC loss).
#include "drivers/cia402/cia402_drive.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "drivers/canopen/pdo_config.hpp"
#include "drivers/canopen/sdo_client.hpp"
#include "tests/drivers/cia402/drive_bench.hpp"

namespace hil::cia402 {
namespace {

using testing::DriveBench;
using testing::find_frame;
using testing::i16_at;
using testing::i32_at;
using testing::u16_at;

constexpr std::uint8_t kNode = 1;
constexpr std::uint32_t kTpdo1 = 0x181, kTpdo2 = 0x281, kEmcy = 0x081;

// Statusword the drive reports in the TPDO2 of `frames` (asserts it is there).
std::uint16_t statusword_in(const std::vector<can::CanFrame>& frames) {
  const can::CanFrame* f = find_frame(frames, kTpdo2);
  EXPECT_NE(f, nullptr) << "no TPDO2 in this cycle";
  return f ? u16_at(*f, 0) : 0xFFFF;
}

void enable(DriveBench& b, std::uint8_t node = kNode) {
  b.nmt(0x01, node);
  b.pump();
  b.cycle(node, 0x06, 0);
  b.cycle(node, 0x07, 0);
  b.cycle(node, 0x0F, 0);
  ASSERT_EQ(b.drive().state(), PowerState::kOperationEnabled);
  b.drain();
}

TEST(Cia402Drive, BootsIntoSwitchOnDisabledWithBootUpMessage) {
  DriveBench b;
  b.add_drive();
  b.start_all();
  const auto frames = b.drain();
  const can::CanFrame* boot = find_frame(frames, 0x701);
  ASSERT_NE(boot, nullptr);
  EXPECT_EQ(boot->length, 1);
  EXPECT_EQ(boot->data[0], 0x00);
  EXPECT_EQ(b.drive().state(), PowerState::kSwitchOnDisabled);
  EXPECT_EQ(b.drive().statusword() & 0x4F, 0x40);
}

TEST(Cia402Drive, EachControlwordStepIsAnsweredInTheTpdoOfTheNextSync) {
  DriveBench b;
  b.add_drive();
  b.start_all();
  b.nmt(0x01, kNode);
  b.pump();
  EXPECT_EQ(b.drive().nmt_state(), canopen::NmtState::kOperational);
  b.sync();  // first SYNC in Operational
  EXPECT_EQ(statusword_in(b.cycle(kNode, 0x06, 0)) & 0x6F, 0x21);  // Ready to switch on
  EXPECT_EQ(statusword_in(b.cycle(kNode, 0x07, 0)) & 0x6F, 0x23);  // Switched on
  EXPECT_EQ(statusword_in(b.cycle(kNode, 0x0F, 0)) & 0x6F, 0x27);  // Operation enabled
  // An unchanged statusword sends no event TPDO2, but TPDO1 comes every SYNC.
  const auto frames = b.cycle(kNode, 0x0F, 0);
  EXPECT_NE(find_frame(frames, kTpdo1), nullptr);
  EXPECT_EQ(find_frame(frames, kTpdo2), nullptr);
}

TEST(Cia402Drive, IllegalControlwordOverPdoIsIgnored) {
  DriveBench b;
  b.add_drive();
  b.start_all();
  b.nmt(0x01, kNode);
  b.pump();
  b.cycle(kNode, 0x0F, 300);  // enable operation from Switch on disabled: illegal
  EXPECT_EQ(b.drive().state(), PowerState::kSwitchOnDisabled);
  EXPECT_EQ(b.drive().applied_torque_nm(), 0.0);
  EXPECT_GE(b.drive().statistics().ignored_controlwords, 1u);
}

TEST(Cia402Drive, TargetTorqueIsAppliedFromTheNextSyncOnlyInOperationEnabled) {
  DriveParameters p;
  p.rated_torque_mnm = 40'000;  // 40 N·m
  DriveBench b;
  b.add_drive(p);
  b.start_all();
  b.nmt(0x01, kNode);
  b.pump();
  b.cycle(kNode, 0x06, 0);
  b.cycle(kNode, 0x07, 250);
  EXPECT_EQ(b.drive().applied_torque_nm(), 0.0) << "Switched on applies no torque";
  b.rpdo1(kNode, 0x0F, 250);
  b.pump();
  EXPECT_EQ(b.drive().applied_torque_nm(), 0.0) << "not before the SYNC";
  b.sync();
  EXPECT_NEAR(b.drive().applied_torque_nm(), 250 * 40.0 / 1000.0, 1e-12);  // 10 N·m
}

TEST(Cia402Drive, TargetAboveMaxTorqueIsClampedAndFlaggedInBit11) {
  DriveParameters p;
  p.rated_torque_mnm = 100'000;
  p.max_torque_permille = 800;
  DriveBench b;
  b.add_drive(p);
  b.start_all();
  enable(b);
  auto frames = b.cycle(kNode, 0x0F, 1200);
  EXPECT_NEAR(b.drive().applied_torque_nm(), 80.0, 1e-12);
  EXPECT_TRUE(statusword_in(frames) & (1u << 11));
  EXPECT_FALSE(statusword_in(frames) & (1u << 10));
  b.cycle(kNode, 0x0F, -5000);
  EXPECT_NEAR(b.drive().applied_torque_nm(), -80.0, 1e-12);
  frames = b.cycle(kNode, 0x0F, 700);
  EXPECT_NEAR(b.drive().applied_torque_nm(), 70.0, 1e-12);
  EXPECT_FALSE(statusword_in(frames) & (1u << 11));
  EXPECT_TRUE(statusword_in(frames) & (1u << 10));
  EXPECT_EQ(b.drive().statistics().clamped_cycles, 2u);
}

// A corrupted RPDO1 (docs/safety.md, "Corrupted PDOs", seed
// 8584291564589919425): bit 5 of byte 3, the target torque's bit 13, flipped
// in a target of 7 per mille gives 7 + 8192 = 8199 per mille. The drive
// applies at most 0x6072 (the Pagilla elbow: 1000 per mille of 40 N·m) and
// says so in bit 11, which the controller checks against what it sent
// (hil/controller/drive_state_check.hpp).
TEST(Cia402Drive, ACorruptedTargetTorqueIsClampedTo0x6072AndFlagged) {
  DriveParameters p;
  p.rated_torque_mnm = 40'000;
  p.max_torque_permille = 1000;
  DriveBench b;
  b.add_drive(p);
  b.start_all();
  enable(b);
  const std::int16_t sent = 7;
  const auto corrupted = static_cast<std::int16_t>(sent ^ (0x20 << 8));
  ASSERT_EQ(corrupted, 8199);
  const auto frames = b.cycle(kNode, 0x0F, corrupted);
  EXPECT_NEAR(b.drive().applied_torque_nm(), 40.0, 1e-12);
  EXPECT_TRUE(statusword_in(frames) & (1u << 11));
  // The sign bit flipped: -32768 + 7 per mille, clamped to -40 N·m.
  b.cycle(kNode, 0x0F, static_cast<std::int16_t>(sent ^ 0x8000));
  EXPECT_NEAR(b.drive().applied_torque_nm(), -40.0, 1e-12);
}

// A corrupted controlword (seed 12283798851392868843: bit 1 of byte 0
// cleared, 0x0F -> 0x0D = Disable voltage): the drive leaves Operation
// enabled at once and stays out when the good controlword returns (CiA 402:
// 0x0F is no transition from Switch on disabled), so the controller sees
// the state in the statusword and must stop.
TEST(Cia402Drive, ACorruptedControlwordDisablesTheDriveUntilANewEnableWalk) {
  DriveBench b;
  b.add_drive();
  b.start_all();
  enable(b);
  b.cycle(kNode, 0x0F ^ 0x02, 300);
  EXPECT_EQ(b.drive().state(), PowerState::kSwitchOnDisabled);
  EXPECT_EQ(b.drive().applied_torque_nm(), 0.0);
  b.cycle(kNode, 0x0F, 300);
  EXPECT_EQ(b.drive().state(), PowerState::kSwitchOnDisabled);
  EXPECT_EQ(b.drive().applied_torque_nm(), 0.0);
}

TEST(Cia402Drive, FeedbackIsConvertedToCountsAndPermilleAtTheSyncEdge) {
  DriveParameters p;
  p.rated_torque_mnm = 40'000;
  p.encoder_increments = 156'400;
  DriveBench b;
  Cia402Drive& d = b.add_drive(p);
  const double q = 1.234, qd = -2.5, tau = 7.3;
  d.set_cycle_callback([&](Cia402Drive& drive, const canopen::SyncEvent&) {
    drive.set_feedback(q, qd, tau);
  });
  b.start_all();
  enable(b);
  const auto frames = b.cycle(kNode, 0x0F, 100);
  const can::CanFrame* t1 = find_frame(frames, kTpdo1);
  ASSERT_NE(t1, nullptr);
  ASSERT_EQ(t1->length, 8);
  const double counts_per_rad = 156400.0 / (2.0 * 3.14159265358979323846);
  EXPECT_EQ(i32_at(*t1, 0), std::lround(q * counts_per_rad));   // 30719
  EXPECT_EQ(i32_at(*t1, 4), std::lround(qd * counts_per_rad));  // -62230
  EXPECT_EQ(d.od().get<std::int16_t>(0x6077, 0), std::lround(tau / 40.0 * 1000.0));  // 183
}

TEST(Cia402Drive, OnlyCyclicSynchronousTorqueModeIsAccepted) {
  DriveBench b;
  Cia402Drive& d = b.add_drive();
  b.start_all();
  b.drain();
  testing::PumpThread pump(b);
  canopen::SdoClient sdo(*b.master_bus, kNode, std::chrono::milliseconds(1000));
  for (std::int8_t mode : {std::int8_t{1}, std::int8_t{8}, std::int8_t{9}, std::int8_t{0}}) {
    try {
      sdo.write<std::int8_t>(0x6060, 0, mode);
      ADD_FAILURE() << "mode " << int(mode) << " accepted";
    } catch (const canopen::SdoAbort& e) {
      EXPECT_EQ(e.code(), canopen::SdoAbortCode::kValueRange) << "mode " << int(mode);
    }
  }
  sdo.write<std::int8_t>(0x6060, 0, 10);
  EXPECT_EQ(sdo.read<std::int8_t>(0x6061, 0), 10);
  EXPECT_EQ(sdo.read<std::uint32_t>(0x6502, 0) & 0x200u, 0x200u);
  EXPECT_EQ(sdo.read<std::uint32_t>(0x1000, 0), 0x00020192u);
  EXPECT_EQ(sdo.read_string(0x1008, 0), "hil CiA 402 CST drive");
  (void)d;
}

TEST(Cia402Drive, InjectedFaultSendsEmcyZeroesTorqueAndEndsInFault) {
  DriveBench b;
  Cia402Drive& d = b.add_drive();
  b.start_all();
  enable(b);
  b.cycle(kNode, 0x0F, 500);
  EXPECT_GT(d.applied_torque_nm(), 0.0);
  d.raise_fault(fault_code::kOverCurrent);
  EXPECT_EQ(d.state(), PowerState::kFaultReactionActive);
  EXPECT_EQ(d.applied_torque_nm(), 0.0) << "torque zero at once in fault reaction";
  auto frames = b.drain();
  const can::CanFrame* emcy = find_frame(frames, kEmcy);
  ASSERT_NE(emcy, nullptr);
  EXPECT_EQ(u16_at(*emcy, 0), 0x2310);
  EXPECT_TRUE(emcy->data[2] & 0x02) << "error register current bit";
  ASSERT_NE(find_frame(frames, kTpdo2), nullptr);
  EXPECT_EQ(u16_at(*find_frame(frames, kTpdo2), 0) & 0x4F, 0x0F);
  EXPECT_EQ(i16_at(*find_frame(frames, kTpdo2), 2), 0) << "torque actual zero";
  frames = b.cycle(kNode, 0x0F, 500);
  EXPECT_EQ(statusword_in(frames) & 0x4F, 0x08);
  EXPECT_EQ(d.state(), PowerState::kFault);
  EXPECT_EQ(d.od().get<std::uint16_t>(0x603F, 0), 0x2310);
  EXPECT_EQ(d.applied_torque_nm(), 0.0);
}

TEST(Cia402Drive, FaultResetOnRisingEdgeOfBit7ClearsErrorAndSendsEmcyReset) {
  DriveBench b;
  Cia402Drive& d = b.add_drive();
  b.start_all();
  enable(b);
  d.raise_fault(fault_code::kEncoder);
  b.sync();
  ASSERT_EQ(d.state(), PowerState::kFault);
  b.cycle(kNode, 0x0F, 0);  // enable operation in Fault: ignored
  EXPECT_EQ(d.state(), PowerState::kFault);
  auto frames = b.cycle(kNode, 0x80, 0);
  EXPECT_EQ(d.state(), PowerState::kSwitchOnDisabled);
  EXPECT_EQ(d.od().get<std::uint16_t>(0x603F, 0), 0);
  const can::CanFrame* emcy = find_frame(frames, kEmcy);
  ASSERT_NE(emcy, nullptr);
  EXPECT_EQ(u16_at(*emcy, 0), 0x0000) << "EMCY error reset";
  // Back to operation along the normal path.
  b.cycle(kNode, 0x06, 0);
  b.cycle(kNode, 0x07, 0);
  b.cycle(kNode, 0x0F, 0);
  EXPECT_EQ(d.state(), PowerState::kOperationEnabled);
}

TEST(Cia402Drive, PersistentFaultIsNotResetUntilItsCauseIsGone) {
  DriveBench b;
  Cia402Drive& d = b.add_drive();
  b.start_all();
  enable(b);
  d.raise_fault(fault_code::kEncoder, /*cause_persists=*/true);
  b.sync();
  b.cycle(kNode, 0x00, 0);
  b.cycle(kNode, 0x80, 0);
  EXPECT_EQ(d.state(), PowerState::kFault);
  d.clear_fault_cause();
  b.cycle(kNode, 0x00, 0);
  b.cycle(kNode, 0x80, 0);
  EXPECT_EQ(d.state(), PowerState::kSwitchOnDisabled);
}

TEST(Cia402Drive, MasterHeartbeatTimeoutWhileEnabledFaultsWithEmcy8130) {
  DriveParameters p;
  p.sync_timeout_factor = 0;  // SYNC supervision off: isolate the heartbeat
  DriveBench b;
  Cia402Drive& d = b.add_drive(p);
  b.start_all();
  // 0x1016:01 = master 0x7F, 100 ms (as the master writes it over SDO).
  ASSERT_EQ(d.od().set<std::uint32_t>(0x1016, 1, (0x7Fu << 16) | 100u, canopen::WriteOrigin::kSdo),
            canopen::SdoAbortCode::kOk);
  b.master_heartbeat();
  enable(b);
  b.master_heartbeat();
  b.pump();
  b.advance_us(99'000);
  b.pump();
  EXPECT_EQ(d.state(), PowerState::kOperationEnabled) << "within the consumer time";
  b.advance_us(2'000);
  b.pump();
  EXPECT_EQ(d.state(), PowerState::kFaultReactionActive);
  EXPECT_EQ(d.applied_torque_nm(), 0.0);
  auto frames = b.drain();
  const can::CanFrame* emcy = find_frame(frames, kEmcy);
  ASSERT_NE(emcy, nullptr);
  EXPECT_EQ(u16_at(*emcy, 0), 0x8130);
  EXPECT_EQ(emcy->data[3], 0x7F) << "manufacturer byte 0 names the lost node";
  // No SYNC comes (the master is gone): the reaction completes on time.
  b.advance_us(4'000);
  b.pump();
  EXPECT_EQ(d.state(), PowerState::kFault);
  EXPECT_EQ(d.error_code(), 0x8130);
}

TEST(Cia402Drive, HeartbeatTimeoutWhileDisabledDoesNotFault) {
  DriveBench b;
  Cia402Drive& d = b.add_drive();
  b.start_all();
  d.od().set<std::uint32_t>(0x1016, 1, (0x7Fu << 16) | 100u, canopen::WriteOrigin::kSdo);
  b.master_heartbeat();
  b.pump();
  b.advance_us(500'000);
  b.pump();
  EXPECT_EQ(d.state(), PowerState::kSwitchOnDisabled);
}

TEST(Cia402Drive, NmtStopWhileEnabledFaultsWithEmcy8100) {
  DriveBench b;
  Cia402Drive& d = b.add_drive();
  b.start_all();
  enable(b);
  b.cycle(kNode, 0x0F, 400);
  b.nmt(0x02, kNode);
  b.pump();
  EXPECT_EQ(d.nmt_state(), canopen::NmtState::kStopped);
  EXPECT_EQ(d.state(), PowerState::kFaultReactionActive);
  EXPECT_EQ(d.applied_torque_nm(), 0.0);
  const auto frames = b.drain();
  const can::CanFrame* emcy = find_frame(frames, kEmcy);
  ASSERT_NE(emcy, nullptr);
  EXPECT_EQ(u16_at(*emcy, 0), 0x8100);
  EXPECT_EQ(emcy->data[3], 2) << "reason: NMT left Operational";
}

// A drive supervising SYNC at 3 x 4 ms (0x2000 = 3, 0x1006 = 4 ms), in
// Operation enabled; the last SYNC at b.now_us.
struct SupervisedDrive {
  static DriveParameters three_times_four_ms() {
    DriveParameters p;
    p.communication_cycle_period_us = 4000;
    p.sync_timeout_factor = 3;
    return p;
  }
  DriveBench b;
  Cia402Drive& d = b.add_drive(three_times_four_ms());
  SupervisedDrive() {
    b.start_all();
    enable(b);
  }
};

TEST(Cia402Drive, SyncLossWhileEnabledFaultsAfterTheConfiguredMultipleOfThePeriod) {
  SupervisedDrive sd;
  DriveBench& b = sd.b;
  Cia402Drive& d = sd.d;
  b.advance_us(11'900);  // 11.9 ms after the last SYNC: still fine
  b.pump();
  EXPECT_EQ(d.state(), PowerState::kOperationEnabled);
  b.advance_us(200);  // 12.1 ms > 3 x 4 ms
  b.pump();
  EXPECT_EQ(d.state(), PowerState::kFaultReactionActive);
  const auto frames = b.drain();
  const can::CanFrame* emcy = find_frame(frames, kEmcy);
  ASSERT_NE(emcy, nullptr);
  EXPECT_EQ(u16_at(*emcy, 0), 0x8100);
  EXPECT_EQ(emcy->data[3], 1) << "reason: SYNC loss";
}

// SYNC supervision limit (documented rule, cia402_drive.hpp): a fault once
// MORE than 0x2000 × 0x1006 passed since the last SYNC, as CiA 301's
// consumers count a message received within the time as in time. 3 × 4 ms:
// 12 000 µs after the last SYNC is in time, 12 001 µs is SYNC loss.
TEST(Cia402Drive, SyncLossLimitIsExactlyFactorTimesPeriodAndOneMicrosecondPastFaults) {
  SupervisedDrive sd;
  DriveBench& b = sd.b;
  Cia402Drive& d = sd.d;
  b.advance_us(12'000);
  b.pump();
  EXPECT_EQ(d.state(), PowerState::kOperationEnabled) << "at exactly 3 x 4 ms: in time";
  EXPECT_EQ(d.statistics().faults, 0u);
  b.advance_us(1);
  b.pump();
  EXPECT_EQ(d.state(), PowerState::kFaultReactionActive) << "12.001 ms: SYNC loss";
  const auto frames = b.drain();
  const can::CanFrame* emcy = find_frame(frames, kEmcy);
  ASSERT_NE(emcy, nullptr);
  EXPECT_EQ(u16_at(*emcy, 0), 0x8100);
}

TEST(Cia402Drive, ASyncArrivingExactlyAtTheLimitKeepsTheDriveEnabled) {
  SupervisedDrive sd;
  DriveBench& b = sd.b;
  Cia402Drive& d = sd.d;
  for (int k = 0; k < 5; ++k) {
    for (int ms = 1; ms <= 12; ++ms) {  // process() every ms, as drive-emu and the plant
      b.advance_us(1'000);
      b.pump();
    }
    b.sync(0);  // 12 000 µs after the previous SYNC, checked at 12 000 µs first
  }
  EXPECT_EQ(d.state(), PowerState::kOperationEnabled);
  EXPECT_EQ(d.statistics().faults, 0u);
}

// Issue 14: a generic master (NMT start, controlword walk over RPDO1,
// SYNC every 100 ms, never writing 0x1006) against the default drive.
// Real drives ship with 0x1006 = 0 (CiA 301: "not used"): no SYNC
// supervision until a master sets a period.
TEST(Cia402Drive, GenericMasterThatNeverWrites1006RunsWithSyncEvery100ms) {
  DriveBench b;
  Cia402Drive& d = b.add_drive();
  b.start_all();
  EXPECT_EQ(d.od().get<std::uint32_t>(0x1006, 0), 0u) << "0x1006 ships as 0";
  b.nmt(0x01, kNode);
  b.pump();
  std::vector<can::CanFrame> seen;
  auto cycle_100ms = [&](std::uint16_t cw, std::int16_t torque) {
    b.rpdo1(kNode, cw, torque);
    for (int ms = 1; ms < 100; ++ms) {  // process() every ms in between
      b.advance_us(1'000);
      b.pump();
    }
    const auto frames = b.sync(1'000);
    seen.insert(seen.end(), frames.begin(), frames.end());
  };
  cycle_100ms(0x06, 0);
  cycle_100ms(0x07, 0);
  cycle_100ms(0x0F, 0);
  ASSERT_EQ(d.state(), PowerState::kOperationEnabled);
  for (int k = 0; k < 20; ++k) cycle_100ms(0x0F, 100);  // 2 s enabled, 10 N·m
  EXPECT_EQ(d.state(), PowerState::kOperationEnabled);
  EXPECT_EQ(d.statistics().faults, 0u);
  EXPECT_NEAR(d.applied_torque_nm(), 10.0, 1e-12);
  EXPECT_EQ(find_frame(seen, kEmcy), nullptr) << "no EMCY";
}

TEST(Cia402Drive, WritingTheCyclePeriodTurnsSyncSupervisionOn) {
  DriveBench b;
  Cia402Drive& d = b.add_drive();  // 0x1006 = 0, 0x2000 = 3
  b.start_all();
  enable(b);
  b.advance_us(10'000'000);
  b.pump();
  ASSERT_EQ(d.state(), PowerState::kOperationEnabled) << "10 s without SYNC: not supervised";
  ASSERT_EQ(d.od().set<std::uint32_t>(0x1006, 0, 5'000, canopen::WriteOrigin::kSdo),
            canopen::SdoAbortCode::kOk);
  b.sync(1'000);
  b.advance_us(15'000);
  b.pump();
  EXPECT_EQ(d.state(), PowerState::kOperationEnabled) << "3 x 5 ms";
  b.advance_us(1);
  b.pump();
  EXPECT_EQ(d.state(), PowerState::kFaultReactionActive);
  EXPECT_EQ(d.error_code(), 0x8100);
}

TEST(Cia402Drive, SyncPeriodIsTheCyclePeriodOrWithoutOneTheTimeBetweenSyncs) {
  DriveBench b;
  Cia402Drive& d = b.add_drive();
  std::vector<double> period_s;
  d.set_cycle_callback([&](Cia402Drive& drive, const canopen::SyncEvent&) {
    period_s.push_back(drive.sync_period_s());
  });
  b.start_all();
  b.nmt(0x01, kNode);
  b.pump();
  b.sync(7'000);
  b.sync(100'000);
  b.sync(250'000);
  // A master sets 0x1006 = 4 ms: that is the step, whatever the spacing.
  ASSERT_EQ(d.od().set<std::uint32_t>(0x1006, 0, 4'000, canopen::WriteOrigin::kSdo),
            canopen::SdoAbortCode::kOk);
  b.sync(100'000);
  b.sync(1'000);
  // NMT reset node: 0x1006 back to 0, the SYNC stream forgotten.
  b.nmt(0x81, kNode);
  b.pump();
  b.nmt(0x01, kNode);
  b.pump();
  b.sync(30'000);
  b.sync(20'000);
  ASSERT_EQ(period_s.size(), 7u);
  const std::vector<double> expected{0.0, 0.100, 0.250, 0.004, 0.004, 0.0, 0.020};
  for (std::size_t i = 0; i < expected.size(); ++i)
    EXPECT_NEAR(period_s[i], expected[i], 1e-12) << "SYNC " << i;
}

TEST(Cia402Drive, WithoutCyclePeriodTheFaultReactionLastsTheLastSyncInterval) {
  DriveParameters p;
  p.rated_torque_mnm = 40'000;
  DriveBench b;
  Cia402Drive& d = b.add_drive(p);  // 0x1006 = 0
  b.start_all();
  b.nmt(0x01, kNode);
  b.pump();
  for (std::uint16_t cw : {0x06, 0x07, 0x0F, 0x0F}) {
    b.rpdo1(kNode, cw, 100);
    b.pump();
    b.sync(50'000);  // the master's cycle: 50 ms
  }
  ASSERT_EQ(d.state(), PowerState::kOperationEnabled);
  d.raise_fault(fault_code::kOverCurrent);
  EXPECT_EQ(d.applied_torque_nm(), 0.0);
  b.advance_us(49'999);
  b.pump();
  EXPECT_EQ(d.state(), PowerState::kFaultReactionActive);
  b.advance_us(1);
  b.pump();
  EXPECT_EQ(d.state(), PowerState::kFault) << "one 50 ms cycle at zero torque, no SYNC needed";
}

TEST(Cia402Drive, SyncLossIsNotSupervisedWhileDisabled) {
  DriveBench b;
  Cia402Drive& d = b.add_drive();
  b.start_all();
  b.nmt(0x01, kNode);
  b.pump();
  b.advance_us(1'000'000);
  b.pump();
  EXPECT_EQ(d.state(), PowerState::kSwitchOnDisabled);
  EXPECT_EQ(d.statistics().faults, 0u);
}

TEST(Cia402Drive, QuickStopZeroesTorqueForOnePeriodThenDisables) {
  DriveBench b;
  Cia402Drive& d = b.add_drive();  // 0x605A = 2
  b.start_all();
  enable(b);
  b.cycle(kNode, 0x0F, 300);
  b.cycle(kNode, 0x02, 300);
  EXPECT_EQ(d.state(), PowerState::kQuickStopActive);
  EXPECT_EQ(d.applied_torque_nm(), 0.0);
  b.cycle(kNode, 0x02, 300);
  EXPECT_EQ(d.state(), PowerState::kSwitchOnDisabled);
}

TEST(Cia402Drive, QuickStopOptionSixStaysAndResumesWithEnableOperation) {
  DriveBench b;
  Cia402Drive& d = b.add_drive();
  ASSERT_EQ(d.od().set<std::int16_t>(0x605A, 0, 6, canopen::WriteOrigin::kSdo),
            canopen::SdoAbortCode::kOk);
  EXPECT_EQ(d.od().set<std::int16_t>(0x605A, 0, 3, canopen::WriteOrigin::kSdo),
            canopen::SdoAbortCode::kValueRange);
  b.start_all();
  enable(b);
  b.cycle(kNode, 0x02, 0);
  b.cycle(kNode, 0x02, 0);
  EXPECT_EQ(d.state(), PowerState::kQuickStopActive);
  b.cycle(kNode, 0x0F, 0);
  EXPECT_EQ(d.state(), PowerState::kOperationEnabled);  // transition 16
}

// CiA 402 0x605A: 5 (slow down, stay in quick stop) stays like 6.
TEST(Cia402Drive, QuickStopOptionFiveStaysInQuickStopActive) {
  DriveBench b;
  Cia402Drive& d = b.add_drive();
  ASSERT_EQ(d.od().set<std::int16_t>(0x605A, 0, 5, canopen::WriteOrigin::kSdo),
            canopen::SdoAbortCode::kOk);
  b.start_all();
  enable(b);
  b.cycle(kNode, 0x02, 0);
  b.cycle(kNode, 0x02, 0);
  EXPECT_EQ(d.state(), PowerState::kQuickStopActive);
}

TEST(Cia402Drive, ResetNodeReturnsToSwitchOnDisabledWithZeroTorque) {
  DriveBench b;
  Cia402Drive& d = b.add_drive();
  b.start_all();
  enable(b);
  b.cycle(kNode, 0x0F, 300);
  b.nmt(0x81, kNode);
  b.pump();
  EXPECT_EQ(d.state(), PowerState::kSwitchOnDisabled);
  EXPECT_EQ(d.nmt_state(), canopen::NmtState::kPreOperational);
  EXPECT_EQ(d.applied_torque_nm(), 0.0);
  const auto frames = b.drain();
  ASSERT_NE(find_frame(frames, 0x701), nullptr) << "boot-up after reset";
}

TEST(Cia402Drive, MappingWrittenOverSdoInPreOperationalIsUsed) {
  DriveBench b;
  Cia402Drive& d = b.add_drive();
  b.start_all();
  b.drain();
  {
    testing::PumpThread pump(b);
    canopen::SdoClient sdo(*b.master_bus, kNode, std::chrono::milliseconds(1000));
    // RPDO1 with the objects swapped; TPDO1 = {statusword, torque actual,
    // position} every SYNC; TPDO2 off.
    canopen::configure_rpdo(sdo, {.number = 1, .transmission_type = 1,
                                  .mapping = {{0x6071, 0, 16}, {0x6040, 0, 16}}});
    canopen::configure_tpdo(sdo, {.number = 1, .transmission_type = 1,
                                  .mapping = {{0x6041, 0, 16}, {0x6077, 0, 16}, {0x6064, 0, 32}}});
    canopen::disable_tpdo(sdo, 2);
  }
  d.set_cycle_callback([](Cia402Drive& drive, const canopen::SyncEvent&) {
    drive.set_feedback(0.5, 0.0, drive.applied_torque_nm());
  });
  b.nmt(0x01, kNode);
  b.pump();
  auto rpdo = [&](std::uint16_t cw, std::int16_t t) {
    b.send(can::CanFrame::classic(0x201, {std::uint8_t(t), std::uint8_t(std::uint16_t(t) >> 8),
                                          std::uint8_t(cw), std::uint8_t(cw >> 8)}));
    b.pump();
    return b.sync();
  };
  rpdo(0x06, 0);
  rpdo(0x07, 0);
  rpdo(0x0F, 0);
  const auto frames = rpdo(0x0F, 250);
  EXPECT_EQ(d.state(), PowerState::kOperationEnabled);
  EXPECT_NEAR(d.applied_torque_nm(), 25.0, 1e-12);
  EXPECT_EQ(find_frame(frames, kTpdo2), nullptr);
  const can::CanFrame* t1 = find_frame(frames, kTpdo1);
  ASSERT_NE(t1, nullptr);
  ASSERT_EQ(t1->length, 8);
  EXPECT_EQ(u16_at(*t1, 0) & 0x6F, 0x27);
  EXPECT_EQ(i16_at(*t1, 2), 250);
  EXPECT_EQ(i32_at(*t1, 4), std::lround(0.5 * 156400.0 / (2.0 * 3.14159265358979323846)));
}

TEST(Cia402Drive, MappingChangeIsRefusedWhileOperational) {
  DriveBench b;
  b.add_drive();
  b.start_all();
  b.nmt(0x01, kNode);
  b.pump();
  b.drain();
  testing::PumpThread pump(b);
  canopen::SdoClient sdo(*b.master_bus, kNode, std::chrono::milliseconds(1000));
  EXPECT_THROW(canopen::configure_tpdo(sdo, {.number = 1, .mapping = {{0x6041, 0, 16}}}),
               canopen::SdoAbort);
}

}  // namespace
}  // namespace hil::cia402
