#include "control/arm2link_kinematics.hpp"

#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "control/control_error.hpp"

namespace hil::control {
namespace {

TEST(Arm2LinkKinematics, DefaultsAreCellLinkLengths) {
  const Arm2LinkGeometry g;
  EXPECT_DOUBLE_EQ(g.l1_m, 0.50);
  EXPECT_DOUBLE_EQ(g.l2_m, 0.40);
}

TEST(Arm2LinkKinematics, ForwardMatchesHandComputedPoses) {
  const Arm2LinkKinematics k;
  // Stretched along x: (l1 + l2, 0).
  EXPECT_NEAR((k.forward({0.0, 0.0}) - Vector2(0.9, 0.0)).norm(), 0.0, 1e-15);
  // Link 1 along +y, link 2 along +x: (0.4, 0.5).
  EXPECT_NEAR((k.forward({M_PI / 2, -M_PI / 2}) - Vector2(0.4, 0.5)).norm(), 0.0, 1e-15);
  // Folded back: (l1 − l2) along x.
  EXPECT_NEAR((k.forward({0.0, M_PI}) - Vector2(0.1, 0.0)).norm(), 0.0, 1e-15);
}

TEST(Arm2LinkKinematics, InverseRoundTripsWithTheRequestedElbow) {
  const Arm2LinkKinematics k;
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> q1(-3.0, 3.0), q2(0.15, 3.0);
  for (int i = 0; i < 200; ++i) {
    for (const double sign : {1.0, -1.0}) {
      const Vector2 q(q1(rng), sign * q2(rng));
      const Vector2 x = k.forward(q);
      Vector2 q_back;
      ASSERT_TRUE(k.inverse(x, sign > 0 ? Elbow::kPositive : Elbow::kNegative, q_back));
      EXPECT_NEAR(std::remainder(q_back(0) - q(0), 2 * M_PI), 0.0, 1e-9);
      EXPECT_NEAR(q_back(1) - q(1), 0.0, 1e-9);
      EXPECT_NEAR((k.forward(q_back) - x).norm(), 0.0, 1e-12);
    }
  }
}

TEST(Arm2LinkKinematics, InverseRejectsUnreachablePointsWithoutTouchingOutput) {
  const Arm2LinkKinematics k;
  Vector2 q(1.0, 2.0);
  EXPECT_FALSE(k.inverse({0.95, 0.0}, Elbow::kPositive, q));   // beyond l1 + l2
  EXPECT_FALSE(k.inverse({0.05, 0.0}, Elbow::kPositive, q));   // inside l1 − l2
  EXPECT_FALSE(k.inverse({NAN, 0.3}, Elbow::kPositive, q));
  EXPECT_EQ(q, Vector2(1.0, 2.0));
}

TEST(Arm2LinkKinematics, JacobianMatchesCentralFiniteDifference) {
  const Arm2LinkKinematics k;
  const double h = 1e-6;
  for (const Vector2& q : {Vector2(0.3, 1.2), Vector2(-2.0, -0.7), Vector2(1.9, 2.6)}) {
    Matrix2 J_fd;
    for (int j = 0; j < 2; ++j) {
      Vector2 dq = Vector2::Zero();
      dq(j) = h;
      J_fd.col(j) = (k.forward(q + dq) - k.forward(q - dq)) / (2 * h);
    }
    EXPECT_LT((k.jacobian(q) - J_fd).norm(), 1e-8) << q.transpose();
  }
}

TEST(Arm2LinkKinematics, JacobianDotMatchesFiniteDifferenceAlongMotion) {
  const Arm2LinkKinematics k;
  const double h = 1e-6;
  const Vector2 q(0.4, 1.7), qd(-0.8, 1.3);
  const Matrix2 Jd_fd = (k.jacobian(q + h * qd) - k.jacobian(q - h * qd)) / (2 * h);
  EXPECT_LT((k.jacobian_dot(q, qd) - Jd_fd).norm(), 1e-8);
}

TEST(Arm2LinkKinematics, JointReferenceReproducesTaskPositionVelocityAcceleration) {
  const Arm2LinkKinematics k;
  const Vector2 x(-0.1, 0.52), xd(0.07, -0.02), xdd(0.3, 0.1);
  JointReference r;
  ASSERT_TRUE(k.joint_reference(x, xd, xdd, Elbow::kPositive, r));
  EXPECT_NEAR((k.forward(r.q_d_rad) - x).norm(), 0.0, 1e-12);
  const Matrix2 J = k.jacobian(r.q_d_rad);
  EXPECT_NEAR((J * r.qdot_d_rad_s - xd).norm(), 0.0, 1e-12);
  const Vector2 xdd_back =
      J * r.qddot_d_rad_s2 + k.jacobian_dot(r.q_d_rad, r.qdot_d_rad_s) * r.qdot_d_rad_s;
  EXPECT_NEAR((xdd_back - xdd).norm(), 0.0, 1e-12);
}

TEST(Arm2LinkKinematics, JointReferenceRefusesTheSingularity) {
  const Arm2LinkKinematics k;
  JointReference r;
  EXPECT_FALSE(k.joint_reference({0.9, 0.0}, {0, 0}, {0, 0}, Elbow::kPositive, r));
}

TEST(Arm2LinkKinematics, InvalidLinkLengthThrowsNamingIt) {
  Arm2LinkGeometry g;
  g.l2_m = -0.4;
  try {
    Arm2LinkKinematics k(g);
    FAIL() << "expected ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("l2_m"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace hil::control
