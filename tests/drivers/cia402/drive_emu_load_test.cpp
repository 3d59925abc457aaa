// drive-emu's load J q̈ = τ − B q̇ integrated exactly over one period,
// against closed forms and a fine independent Euler integration.
#include "tools/drive-emu/load_model.hpp"

#include <gtest/gtest.h>

namespace hil::drive_emu {
namespace {

TEST(DriveEmuLoad, WithoutFrictionIsConstantAcceleration) {
  const Load load{0.5, 0.0};
  const LoadState s = load.advance({0.1, 2.0}, 3.0, 0.004);
  // q̈ = 6 rad/s²: q̇ = 2 + 6·0.004, q = 0.1 + 2·0.004 + 3·0.004²
  EXPECT_NEAR(s.velocity_rad_s, 2.024, 1e-12);
  EXPECT_NEAR(s.position_rad, 0.1 + 0.008 + 0.000048, 1e-12);
}

TEST(DriveEmuLoad, ViscousLoadMatchesAFineEulerIntegration) {
  const Load load{0.01, 0.05};
  LoadState exact{0.0, 1.0};
  LoadState euler = exact;
  const double tau = 0.7, T = 0.004;
  for (int k = 0; k < 100; ++k) exact = load.advance(exact, tau, T);
  const int n = 400000;  // 0.4 s in 1 µs steps
  for (int i = 0; i < n; ++i) {
    const double acc = (tau - load.viscous_nms * euler.velocity_rad_s) / load.inertia_kgm2;
    euler.position_rad += euler.velocity_rad_s * 1e-6;
    euler.velocity_rad_s += acc * 1e-6;
  }
  EXPECT_NEAR(exact.velocity_rad_s, euler.velocity_rad_s, 1e-4);
  EXPECT_NEAR(exact.position_rad, euler.position_rad, 1e-5);
}

TEST(DriveEmuLoad, VelocityTendsToTorqueOverFriction) {
  const Load load{0.01, 0.1};
  const LoadState s = load.advance({0.0, 0.0}, 0.5, 10.0);  // 10 s ≫ J/B = 0.1 s
  EXPECT_NEAR(s.velocity_rad_s, 5.0, 1e-9);
}

TEST(DriveEmuLoad, InvalidParametersAreRejected) {
  EXPECT_THROW((Load{0.0, 0.1}.validate()), std::invalid_argument);
  EXPECT_THROW((Load{0.1, -1.0}.validate()), std::invalid_argument);
}

}  // namespace
}  // namespace hil::drive_emu
