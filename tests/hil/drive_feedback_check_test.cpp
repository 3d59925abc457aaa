// hil/controller/drive_feedback_check.hpp: a drive's TPDO1 (position,
// velocity) checked against itself from cycle to cycle. The corrupted
// values come from a TPDO1 frame with one bit flipped, decoded as the
// master decodes it (little-endian INTEGER32 counts, 2π / 156 400 rad per
// count: the Pagilla cell's encoders).
#include "hil/controller/drive_feedback_check.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>

namespace hil::controller {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kCountsPerRev = 156400.0;
constexpr double kRadPerCount = 2.0 * kPi / kCountsPerRev;
constexpr double kT = 0.004;

// TPDO1 {0x6064 position, 0x606C velocity}, INTEGER32 little-endian each.
std::array<std::uint8_t, 8> tpdo1(std::int32_t position_counts, std::int32_t velocity_counts_s) {
  std::array<std::uint8_t, 8> d{};
  for (int i = 0; i < 4; ++i) {
    d[i] = static_cast<std::uint8_t>(static_cast<std::uint32_t>(position_counts) >> (8 * i));
    d[4 + i] = static_cast<std::uint8_t>(static_cast<std::uint32_t>(velocity_counts_s) >> (8 * i));
  }
  return d;
}
std::int32_t le32(const std::uint8_t* p) {
  std::uint32_t u = 0;
  for (int i = 0; i < 4; ++i) u |= static_cast<std::uint32_t>(p[i]) << (8 * i);
  std::int32_t s;
  std::memcpy(&s, &u, sizeof s);
  return s;
}

// A joint turning at a constant 250 counts per period (62 500 counts/s).
struct Motion {
  std::int32_t counts_per_period = 250;
  std::int32_t position(std::uint64_t k) const { return 1000 + counts_per_period * static_cast<std::int32_t>(k); }
  std::int32_t velocity() const { return static_cast<std::int32_t>(counts_per_period / kT); }
};

FeedbackVerdict feed(DriveFeedbackCheck& check, std::uint64_t k, const std::array<std::uint8_t, 8>& frame) {
  return check.check(0, k, le32(frame.data()) * kRadPerCount, le32(frame.data() + 4) * kRadPerCount, kT);
}

TEST(DriveFeedbackCheck, ConsistentFeedbackIsPlausible) {
  DriveFeedbackCheck check;
  const Motion m;
  for (std::uint64_t k = 1; k < 50; ++k)
    EXPECT_TRUE(feed(check, k, tpdo1(m.position(k), m.velocity())).plausible()) << k;
}

TEST(DriveFeedbackCheck, AFlippedVelocityBitIsAMismatch) {
  DriveFeedbackCheck check;
  const Motion m;
  for (std::uint64_t k = 1; k < 10; ++k) ASSERT_TRUE(feed(check, k, tpdo1(m.position(k), m.velocity())).plausible());
  auto frame = tpdo1(m.position(10), m.velocity());
  frame[7] ^= 0x08;  // the campaign's seed 17787412105899378953: bit 27 of the velocity
  const FeedbackVerdict v = feed(check, 10, frame);
  EXPECT_EQ(v.kind, FeedbackVerdict::Kind::kVelocityMismatch);
  EXPECT_NEAR(v.value, 134217728.0 * kRadPerCount, 1e-6);  // 2^27 counts/s = 5392.2 rad/s
  EXPECT_DOUBLE_EQ(v.limit, 1.0);
}

TEST(DriveFeedbackCheck, AFlippedPositionBitIsAMismatchInTheCycleItArrives) {
  DriveFeedbackCheck check;
  const Motion m;
  for (std::uint64_t k = 1; k < 10; ++k) ASSERT_TRUE(feed(check, k, tpdo1(m.position(k), m.velocity())).plausible());
  auto frame = tpdo1(m.position(10), m.velocity());
  frame[3] ^= 0x02;  // seed 10570960175625406499: bit 25 of the position, 214.5 revolutions
  const FeedbackVerdict v = feed(check, 10, frame);
  EXPECT_EQ(v.kind, FeedbackVerdict::Kind::kVelocityMismatch);
  EXPECT_NEAR(v.value, 33554432.0 * kRadPerCount / kT, 1e-3);
}

TEST(DriveFeedbackCheck, ThePositionStepThresholdIs128Counts) {
  // 1 rad/s · 4 ms = 4 mrad = 99.6 counts: 64 counts pass, 128 do not.
  for (const auto [bit_counts, plausible] : {std::pair{64, true}, std::pair{128, false}}) {
    DriveFeedbackCheck check;
    const Motion m;
    ASSERT_TRUE(feed(check, 1, tpdo1(m.position(1), m.velocity())).plausible());
    EXPECT_EQ(feed(check, 2, tpdo1(m.position(2) + bit_counts, m.velocity())).plausible(), plausible) << bit_counts;
  }
}

TEST(DriveFeedbackCheck, SamplesOfNonConsecutiveSyncsAreNotCompared) {
  DriveFeedbackCheck check;
  const Motion m;
  ASSERT_TRUE(feed(check, 1, tpdo1(m.position(1), m.velocity())).plausible());
  // SYNC 2's TPDO1 was lost: SYNC 3's moved two periods' worth.
  EXPECT_TRUE(feed(check, 3, tpdo1(m.position(3), m.velocity())).plausible());
  EXPECT_TRUE(feed(check, 4, tpdo1(m.position(4), m.velocity())).plausible());
  check.reset();
  EXPECT_TRUE(feed(check, 5, tpdo1(m.position(5) + 100000, m.velocity())).plausible());
}

TEST(DriveFeedbackCheck, OverSpeedOnlyWithALimit) {
  DriveFeedbackLimits limits;
  limits.max_speed_rad_s[0] = 3.0 * 2.0 * kPi;  // NSK Megatorque: 3 rev/s
  DriveFeedbackCheck check(limits);
  const Motion fast{2000};  // 2000 counts / 4 ms = 3.197 rev/s
  ASSERT_TRUE(DriveFeedbackCheck{}.check(0, 1, 0.0, fast.velocity() * kRadPerCount, kT).plausible());
  const FeedbackVerdict v = feed(check, 1, tpdo1(fast.position(1), fast.velocity()));
  EXPECT_EQ(v.kind, FeedbackVerdict::Kind::kOverSpeed);
  EXPECT_NEAR(v.value, 500000.0 * kRadPerCount, 1e-9);
  EXPECT_TRUE(feed(check, 1, tpdo1(0, Motion{1000}.velocity())).plausible());
}

}  // namespace
}  // namespace hil::controller
