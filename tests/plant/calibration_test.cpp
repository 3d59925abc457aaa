// The rigidity presets against Table 1 of Pagilla & Yu (2001), direct-switch
// columns only (the transition-control columns are predictions, not tuned).
// The impact model and its assumptions: plant/impact_calibration.hpp.
#include <cstdio>

#include <gtest/gtest.h>

#include "plant/impact_calibration.hpp"
#include "plant/plant_config.hpp"

namespace hil::plant {
namespace {

struct Row {
  double zeta_m;
  double normal_v014_n, normal_v007_n, high_v007_n;  // Table 1, direct switch
};
constexpr Row kTable1[] = {{0.0, 62.3, 73.73, 67.1}, {0.0025, 101.5, 136.9, 270.6}, {0.005, 293.8, 282.8, 639.5}};

double peak_for(double zeta, Rigidity rigidity) {
  PlantConfig c;
  c.workpiece.rigidity = rigidity;
  ImpactScenario s;
  s.zeta_m = zeta;
  return impact_peak_force(s, c.contact_law());
}

TEST(RigidityCalibration, QuinticApproachSpeedIsTheTrajectorysNormalSpeed) {
  // d (1 − s(τ)) = ζ with s the rest-to-rest quintic; speed d ṡ / T.
  EXPECT_NEAR(quintic_approach_speed(0.0025, 0.05, 3.0), 0.0118, 0.0002);
  EXPECT_NEAR(quintic_approach_speed(0.005, 0.05, 3.0), 0.0173, 0.0002);
  EXPECT_DOUBLE_EQ(quintic_approach_speed(0.0, 0.05, 3.0), 0.0);
}

TEST(RigidityCalibration, DirectSwitchPeaksWithinFactorTwoOfTable1) {
  for (const Row& r : kTable1) {
    const double normal = peak_for(r.zeta_m, Rigidity::kNormal);
    const double high = peak_for(r.zeta_m, Rigidity::kHigh);
    std::printf("zeta %.4f m: normal %.1f N (paper %.1f / %.1f), high %.1f N (paper %.1f)\n", r.zeta_m, normal,
                r.normal_v014_n, r.normal_v007_n, high, r.high_v007_n);
    for (double paper : {r.normal_v014_n, r.normal_v007_n}) {
      EXPECT_GT(normal, 0.5 * paper) << "zeta " << r.zeta_m;
      EXPECT_LT(normal, 2.0 * paper) << "zeta " << r.zeta_m;
    }
    EXPECT_GT(high, 0.5 * r.high_v007_n) << "zeta " << r.zeta_m;
    EXPECT_LT(high, 2.0 * r.high_v007_n) << "zeta " << r.zeta_m;
  }
}

}  // namespace
}  // namespace hil::plant
