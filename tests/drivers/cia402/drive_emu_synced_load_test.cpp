// drive-emu's load on its drive (tools/drive-emu/synced_load.hpp), driven
// as a generic master drives it: raw NMT, RPDO1 and SYNC frames on the
// loopback bus, TPDO1 read back. The expected states are the closed forms
// of J q̈ = τ (B = 0) worked out by hand, not the load model's output.
#include "tools/drive-emu/synced_load.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "tests/drivers/cia402/drive_bench.hpp"

namespace hil::drive_emu {
namespace {

using cia402::testing::DriveBench;
using cia402::testing::find_frame;
using cia402::testing::i32_at;

constexpr std::uint8_t kNode = 1;
constexpr double kPi = 3.14159265358979323846;
constexpr double kCountsPerRad = 156'400.0 / (2.0 * kPi);  // the default 0x608F:01

struct Bench {
  DriveBench b;
  cia402::Cia402Drive& drive = b.add_drive();  // defaults: 0x1006 = 0, 100 N·m rated
  SyncedLoad load{Load{0.5, 0.0}, LoadState{0.0, 0.0}};  // J = 0.5 kg·m², B = 0

  Bench() {
    drive.set_cycle_callback([this](cia402::Cia402Drive& d, const canopen::SyncEvent&) { load.on_sync(d); });
    b.start_all();
    b.nmt(0x01, kNode);
    b.pump();
    for (std::uint16_t cw : {0x06, 0x07, 0x0F}) cycle(cw, 0, 100'000);
  }
  /// RPDO1 (applied at the next SYNC), then SYNC `spacing_us` after the last.
  std::vector<can::CanFrame> cycle(std::uint16_t cw, std::int16_t torque_permille, std::uint64_t spacing_us) {
    b.rpdo1(kNode, cw, torque_permille);
    b.pump();
    return b.sync(spacing_us);
  }
  /// {position [counts], velocity [counts/s]} of this cycle's TPDO1.
  std::pair<std::int32_t, std::int32_t> tpdo1(const std::vector<can::CanFrame>& frames) {
    const can::CanFrame* f = find_frame(frames, 0x181);
    EXPECT_NE(f, nullptr) << "TPDO1";
    return f ? std::pair{i32_at(*f, 0), i32_at(*f, 4)} : std::pair{0, 0};
  }
};

// 10 ‰ of 100 N·m = 1 N·m latched at SYNC k, the next SYNC 100 ms later:
// q̇ = τ/J · t = 1/0.5 · 0.1 = 0.2 rad/s, q = τ t² / (2J) = 0.01 rad.
TEST(DriveEmuSyncedLoad, WithoutCyclePeriodConstantTorqueFor100msGivesTheMotionOf100ms) {
  Bench x;
  ASSERT_EQ(x.drive.state(), cia402::PowerState::kOperationEnabled);
  const auto at_rest = x.tpdo1(x.cycle(0x0F, 10, 100'000));  // latched at this SYNC
  EXPECT_EQ(at_rest, (std::pair<std::int32_t, std::int32_t>{0, 0}));
  const auto after = x.tpdo1(x.cycle(0x0F, 10, 100'000));
  EXPECT_EQ(after.second, std::lround(0.2 * kCountsPerRad));   // 4979 counts/s, not 199 (4 ms)
  EXPECT_EQ(after.first, std::lround(0.01 * kCountsPerRad));   // 249 counts
  EXPECT_EQ(x.drive.statistics().faults, 0u);
}

// Uneven spacing: 1 N·m for 50 ms, then 3 N·m for 150 ms.
// q̇ = (1 · 0.05 + 3 · 0.15) / 0.5 = 1.0 rad/s;
// q = 1·0.05²/(2·0.5) + 0.1·0.15 + 3·0.15²/(2·0.5) = 0.0025 + 0.015 + 0.0675 = 0.085 rad.
TEST(DriveEmuSyncedLoad, WithoutCyclePeriodEachIntervalIsIntegratedAsItReallyPassed) {
  Bench x;
  x.cycle(0x0F, 10, 100'000);  // 1 N·m from this SYNC
  x.cycle(0x0F, 30, 50'000);   // 3 N·m from this SYNC, 50 ms later
  const auto r = x.tpdo1(x.cycle(0x0F, 30, 150'000));
  EXPECT_EQ(r.second, std::lround(1.0 * kCountsPerRad));
  EXPECT_EQ(r.first, std::lround(0.085 * kCountsPerRad));
}

// A master that writes 0x1006 = 4 ms gets 4 ms per SYNC, however it spaces
// them: q̇ = 1/0.5 · 0.004 = 0.008 rad/s after one SYNC, q = 0.004²/1 = 1.6e-5 rad.
TEST(DriveEmuSyncedLoad, WithACyclePeriodEachSyncIntegratesThatPeriod) {
  Bench x;
  ASSERT_EQ(x.drive.od().set<std::uint8_t>(0x2000, 0, 0, canopen::WriteOrigin::kSdo),
            canopen::SdoAbortCode::kOk);  // no SYNC supervision: the 100 ms gaps are the test's
  ASSERT_EQ(x.drive.od().set<std::uint32_t>(0x1006, 0, 4'000, canopen::WriteOrigin::kSdo),
            canopen::SdoAbortCode::kOk);
  x.cycle(0x0F, 10, 100'000);
  const auto r = x.tpdo1(x.cycle(0x0F, 10, 100'000));
  EXPECT_EQ(r.second, std::lround(0.008 * kCountsPerRad));  // 199 counts/s
  EXPECT_EQ(r.first, std::lround(1.6e-5 * kCountsPerRad));  // 0 counts
  EXPECT_NEAR(x.load.state().position_rad, 1.6e-5, 1e-15);
}

TEST(DriveEmuSyncedLoad, TorqueActualIsTheTorqueLatchedAtThisSync) {
  Bench x;
  x.cycle(0x0F, 250, 100'000);
  EXPECT_NEAR(x.load.held_torque_nm(), 25.0, 1e-12);
  EXPECT_EQ(x.drive.od().get<std::int16_t>(0x6077, 0), 250);
}

}  // namespace
}  // namespace hil::drive_emu
