// Drive and F/T sensor physics: quantisation, saturation, lag, velocity,
// filtering, noise, offset, overload.
#include <cmath>

#include <gtest/gtest.h>

#include "plant/drive_physics.hpp"
#include "plant/ft_sensor_physics.hpp"
#include "plant/plant_error.hpp"

namespace hil::plant {
namespace {

constexpr double kTwoPi = 6.283185307179586;

TEST(DrivePhysics, PositionIsQuantisedTo156400CountsPerRev) {
  DrivePhysics d(DriveParams{245.0, 0.001, 156400.0, 0.0});
  const double count = kTwoPi / 156400.0;
  EXPECT_EQ(d.counts_of(0.0), 0);
  EXPECT_EQ(d.counts_of(0.4 * count), 0);
  EXPECT_EQ(d.counts_of(1.0001 * count), 1);
  EXPECT_EQ(d.counts_of(-0.4 * count), -1);  // floor: the last line passed
  EXPECT_EQ(d.counts_of(kTwoPi), 156400);
  const DriveSample s = d.sample(1000.5 * count, 0.004);
  EXPECT_EQ(s.position_counts, 1000);
  EXPECT_NEAR(s.position_rad, 1000 * count, 1e-15);
}

TEST(DrivePhysics, VelocityIsTheCountDifferencePerPeriod) {
  DrivePhysics d(DriveParams{245.0, 0.001, 156400.0, 0.0});
  const double count = kTwoPi / 156400.0, T = 0.004;
  d.prime(0.0);
  const DriveSample s = d.sample(37.7 * count, T);  // 37 counts in one period
  EXPECT_DOUBLE_EQ(s.velocity_counts_per_s, 37.0 / T);
  EXPECT_NEAR(s.velocity_rad_s, 37.0 / T * count, 1e-12);
}

TEST(DrivePhysics, VelocityFilterIsFirstOrder) {
  const double T = 0.004, Tv = 0.01;
  DrivePhysics d(DriveParams{245.0, 0.001, 156400.0, Tv});
  d.prime(0.0);
  const double count = kTwoPi / 156400.0;
  const DriveSample s = d.sample(100 * count + 1e-12, T);
  EXPECT_NEAR(s.velocity_counts_per_s, (1.0 - std::exp(-T / Tv)) * 100.0 / T, 1e-9);
}

TEST(DrivePhysics, TorqueSaturatesAtTheMegatorqueLimits) {
  DrivePhysics base(DriveParams{245.0, 0.0, 156400.0, 0.0}), elbow(DriveParams{40.0, 0.0, 156400.0, 0.0});
  base.command(300.0);
  elbow.command(-55.0);
  EXPECT_DOUBLE_EQ(base.step(1e-4), 245.0);
  EXPECT_DOUBLE_EQ(elbow.step(1e-4), -40.0);
  EXPECT_TRUE(base.saturated());
  base.command(100.0);
  EXPECT_FALSE(base.saturated());
  EXPECT_DOUBLE_EQ(base.step(1e-4), 100.0);
}

TEST(DrivePhysics, TorqueFollowsAFirstOrderLag) {
  const double tau_c = 0.001, h = 1e-4;
  DrivePhysics d(DriveParams{245.0, tau_c, 156400.0, 0.0});
  d.command(10.0);
  double t = 0.0, applied = 0.0;
  for (int i = 0; i < 10; ++i, t += h) applied = d.step(h);
  EXPECT_NEAR(applied, 10.0 * (1.0 - std::exp(-0.001 / tau_c)), 1e-12);  // 63 % after one time constant
  for (int i = 0; i < 100; ++i) applied = d.step(h);
  EXPECT_NEAR(applied, 10.0, 10.0 * std::exp(-11.0) + 1e-12);
}

FtSensorParams quiet_sensor() {
  FtSensorParams p;
  p.noise_n = p.noise_nm = 0.0;
  return p;
}

TEST(FtSensorPhysics, SampleIsTheWindowMeanAndTheFilterHasUnitDcGain) {
  FtSensorParams p = quiet_sensor();
  FtSensorPhysics s(p);
  // 0.5 ms window: 4 steps of 10 N and one of 60 N -> mean 20 N.
  for (int i = 0; i < 4; ++i) s.accumulate({10, 0, 0, 0, 0, 0}, 1e-4);
  s.accumulate({60, 0, 0, 0, 0, 0}, 1e-4);
  EXPECT_NEAR(s.take_sample().wrench[0], 20.0, 1e-12);  // the filter starts at rest on its first value
  for (int k = 0; k < 200; ++k) {
    s.accumulate({-5, 3, 45, 0.1, 0, -0.2}, 5e-4);
    s.take_sample();
  }
  const auto w = s.latest().wrench;
  EXPECT_NEAR(w[0], -5, 1e-9);
  EXPECT_NEAR(w[2], 45, 1e-9);
  EXPECT_NEAR(w[5], -0.2, 1e-9);
}

TEST(FtSensorPhysics, FilterAttenuatesAtTheCutoffByThreeDecibels) {
  FtSensorParams p = quiet_sensor();
  p.cutoff_hz = 200.0;
  FtSensorPhysics s(p);
  const double fs = 1.0 / p.sample_period_s;
  double peak = 0.0;
  for (int k = 0; k < 4000; ++k) {
    const double t = k / fs;
    s.accumulate({std::sin(2 * M_PI * 200.0 * t), 0, 0, 0, 0, 0}, 1.0);  // one value per sample
    const double y = s.take_sample().wrench[0];
    if (k > 2000) peak = std::max(peak, std::abs(y));
  }
  EXPECT_NEAR(peak, std::sqrt(0.5), 0.02);
}

TEST(FtSensorPhysics, OffsetAndNoiseAreAddedDeterministically) {
  FtSensorParams p;
  p.cutoff_hz = 0.0;
  p.noise_n = 0.5;
  p.offset_n = {1.0, -2.0, 0.0};
  FtSensorPhysics a(p), b(p);
  double sum = 0, sum2 = 0;
  const int n = 20000;
  for (int k = 0; k < n; ++k) {
    a.accumulate({0, 0, 0, 0, 0, 0}, 5e-4);
    b.accumulate({0, 0, 0, 0, 0, 0}, 5e-4);
    const double ya = a.take_sample().wrench[0], yb = b.take_sample().wrench[0];
    ASSERT_EQ(ya, yb) << "same seed, same noise";
    sum += ya;
    sum2 += (ya - 1.0) * (ya - 1.0);
  }
  EXPECT_NEAR(sum / n, 1.0, 0.02);                 // offset
  EXPECT_NEAR(std::sqrt(sum2 / n), 0.5, 0.02);     // σ
}

TEST(FtSensorPhysics, OverloadFlagAboveRange) {
  FtSensorParams p = quiet_sensor();
  p.range_n = 100.0;
  p.range_nm = 5.0;
  FtSensorPhysics s(p);
  s.accumulate({0, 99.0, 0, 0, 0, 0}, 5e-4);
  EXPECT_FALSE(s.take_sample().overload);
  s.accumulate({0, -101.0, 0, 0, 0, 0}, 5e-4);
  EXPECT_TRUE(s.take_sample().overload);
  s.accumulate({0, 0, 0, 0, 0, 5.5}, 5e-4);
  EXPECT_TRUE(s.take_sample().overload);
  s.accumulate({0, 10, 0, 0, 0, 0}, 5e-4);
  EXPECT_FALSE(s.take_sample().overload);
}

TEST(FtSensorPhysics, CutoffAtOrAboveNyquistIsAConfigError) {
  FtSensorParams p;
  p.cutoff_hz = 1000.0;  // 2 kHz sampling
  EXPECT_THROW(FtSensorPhysics{p}, PlantConfigError);
}

}  // namespace
}  // namespace hil::plant
