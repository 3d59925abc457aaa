// control/fivebar_kinematics.hpp: Uddin & Nasu Eq. 1–5, 9 and the path's
// singularity check.
#include "control/fivebar_kinematics.hpp"

#include <gtest/gtest.h>

#include <Eigen/LU>

#include <cmath>
#include <string>

#include "control/control_error.hpp"

namespace hil::control {
namespace {

TEST(FivebarKinematics, InverseThenForwardReturnsThePointOnTheBranchWithPositiveSine) {
  const FivebarKinematics kin;
  int checked = 0;
  for (double x = -0.45; x <= 0.45; x += 0.03)
    for (double y = -0.45; y <= 0.45; y += 0.03) {
      const Vector2 p(x, y);
      const double r = p.norm();
      if (r < 0.13 || r > 0.63) continue;
      Vector2 q;
      ASSERT_TRUE(kin.inverse(p, q)) << x << ", " << y;
      EXPECT_NEAR((kin.forward(q) - p).norm(), 0.0, 1e-12) << x << ", " << y;
      EXPECT_GT(std::sin(q[1] - q[0]), 0.0);
      ++checked;
    }
  EXPECT_GT(checked, 500);
  Vector2 q;
  EXPECT_FALSE(kin.inverse(Vector2(0.7, 0.0), q));
  EXPECT_FALSE(kin.inverse(Vector2(0.05, 0.0), q));
  EXPECT_FALSE(kin.inverse(Vector2(NAN, 0.1), q));
}

TEST(FivebarKinematics, ThePapersPointsLieOnTheBranchWithQ1InTheUpperHalf) {
  const FivebarKinematics kin;
  for (const Vector2& p : {Vector2(0.3, 0.0), Vector2(0.3, 0.1), Vector2(0.28, 0.22), Vector2(0.28, 0.26)}) {
    Vector2 q;
    ASSERT_TRUE(kin.inverse(p, q));
    EXPECT_GT(q[0], 0.0);
    EXPECT_LT(q[0], M_PI);
  }
}

TEST(FivebarKinematics, Eq3And4AsPrintedGiveTheJointAnglesOfTheReflectedPoint) {
  // The paper's Eq. 3–4, typed in literally: they satisfy Eq. 1–2 for −p.
  const double l1 = 0.26, l4 = 0.38;
  const FivebarKinematics kin;
  const Vector2 p(0.28, 0.22);
  const double r2 = p.squaredNorm(), r = std::sqrt(r2), phi = std::atan2(p[1], p[0]);
  const Vector2 q(phi + std::acos((l4 * l4 - r2 - l1 * l1) / (2 * l1 * r)),
                  phi + std::acos((l4 * l4 + r2 - l1 * l1) / (2 * l4 * r)));
  EXPECT_NEAR((kin.forward(q) + p).norm(), 0.0, 1e-12);
}

TEST(FivebarKinematics, JacobianMatchesCentralDifferencesOfTheForwardMap) {
  const FivebarKinematics kin;
  const double h = 1e-6;
  for (const Vector2& q : {Vector2(1.48, 2.39), Vector2(1.96, 3.08), Vector2(0.3, 1.9), Vector2(-0.4, 0.7)}) {
    const Matrix2 J = kin.jacobian(q);
    for (int j = 0; j < 2; ++j) {
      Vector2 dq = Vector2::Zero();
      dq[j] = h;
      const Vector2 col = (kin.forward(q + dq) - kin.forward(q - dq)) / (2 * h);
      EXPECT_NEAR((J.col(j) - col).norm(), 0.0, 1e-8);
    }
    // J̇ q̇ against the derivative of J along q(t) = q + q̇ t.
    const Vector2 qd(0.7, -1.3);
    const Matrix2 Jd = (kin.jacobian(q + qd * h) - kin.jacobian(q - qd * h)) / (2 * h);
    EXPECT_NEAR((kin.jacobian_dot(q, qd) - Jd).norm(), 0.0, 1e-8);
    // Eq. 9 is the determinant of Eq. 5 up to its sign.
    EXPECT_NEAR(J.determinant(), -kin.jacobian_determinant_eq9(q), 1e-15);
  }
}

TEST(FivebarKinematics, APathNearTheStationarySingularityIsRefusedNamingThePoint) {
  const FivebarKinematics kin;
  EXPECT_NO_THROW(kin.check_path(Vector2(0.3, 0.0), Vector2(0.3, 0.1), 0.2, "path"));
  // Along x the outer boundary r = l1 + l4 = 0.64 is the singularity sin(q2 − q1) = 0.
  try {
    kin.check_path(Vector2(0.3, 0.0), Vector2(0.639, 0.0), 0.2, "fivebar.path");
    FAIL() << "no throw";
  } catch (const ConfigError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("fivebar.path"), std::string::npos) << msg;
    EXPECT_NE(msg.find("singularity margin"), std::string::npos) << msg;
    EXPECT_NE(msg.find("0.200 rad"), std::string::npos) << msg;
    // The first refused point: |q2 − q1| = 0.2 rad at r² = l1² + l4² + 2 l1 l4 cos(0.2).
    const double r = std::sqrt(0.26 * 0.26 + 0.38 * 0.38 + 2 * 0.26 * 0.38 * std::cos(0.2));
    char expect[32];
    std::snprintf(expect, sizeof expect, "(%.3f", r);
    EXPECT_NE(msg.find(expect), std::string::npos) << msg << " expected near " << r;
  }
  EXPECT_THROW(kin.check_path(Vector2(0.3, 0.0), Vector2(0.8, 0.0), 0.0, "path"), ConfigError);  // out of reach
  FivebarGeometry bad;
  bad.l4_m = -0.1;
  EXPECT_THROW(FivebarKinematics{bad}, ConfigError);
}

}  // namespace
}  // namespace hil::control
