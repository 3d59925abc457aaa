#include "control/straight_constraint.hpp"

#include <cmath>

#include <Eigen/LU>
#include <gtest/gtest.h>

#include "control/control_error.hpp"

namespace hil::control {
namespace {

class StraightConstraintTest : public ::testing::Test {
 protected:
  Arm2LinkKinematics kin;
  StraightConstraint c{kin};
  Vector2 q_on_surface() const {
    Vector2 q;
    EXPECT_TRUE(kin.inverse({-0.1, 0.55}, Elbow::kPositive, q));
    return q;
  }
};

TEST_F(StraightConstraintTest, CellConventionNormalTangentAndPhiSign) {
  EXPECT_EQ(c.n(), Vector2(0.0, -1.0));
  EXPECT_EQ(c.t(), Vector2(1.0, 0.0));
  EXPECT_NEAR(c.phi({0.3, 0.50}), -0.05, 1e-15);  // free side
  EXPECT_NEAR(c.phi({-0.2, 0.55}), 0.0, 1e-15);   // on the surface
  EXPECT_NEAR(c.phi({0.0, 0.56}), 0.01, 1e-15);   // inside the workpiece
}

TEST_F(StraightConstraintTest, PressingGivesPositiveNormalForceAndJointTorqueV) {
  // A spring surface pushes the tool out along n (into free space).
  const Vector2 f_on_tool = 1000.0 * 0.002 * Vector2(0.0, -1.0);  // 2 mm × 1 N/mm
  const double f_n = c.n().dot(f_on_tool);
  EXPECT_NEAR(f_n, 2.0, 1e-12);
  const Vector2 q = q_on_surface();
  EXPECT_LT((kin.jacobian(q).transpose() * f_on_tool - c.v(q) * f_n).norm(), 1e-12);
}

TEST_F(StraightConstraintTest, ProjectionsAreComplementaryOrthogonalProjectors) {
  const Vector2 q = q_on_surface();
  const Matrix2 P = c.P_phi(q), Q = c.Q_phi(q);
  const Vector2 a = c.dphi_dq(q);
  EXPECT_LT((a - kin.jacobian(q).transpose() * Vector2(0, 1)).norm(), 1e-15);
  EXPECT_LT((P * P - P).norm(), 1e-12);
  EXPECT_LT((P - P.transpose()).norm(), 1e-15);
  EXPECT_LT((P * a - a).norm(), 1e-12);
  EXPECT_LT((Q * a).norm(), 1e-12);
  EXPECT_LT((P + Q - Matrix2::Identity()).norm(), 1e-15);
  EXPECT_NEAR(P.trace(), 1.0, 1e-12);  // rank 1
}

TEST_F(StraightConstraintTest, VIsJTransposeNAndVPrimeIsJTransposeT) {
  const Vector2 q = q_on_surface();
  const Matrix2 J = kin.jacobian(q);
  EXPECT_LT((c.v(q) - J.transpose() * Vector2(0, -1)).norm(), 1e-15);
  EXPECT_LT((c.v_prime(q) - J.transpose() * Vector2(1, 0)).norm(), 1e-15);
  EXPECT_NEAR(c.v(q).dot(c.v_bar(q)), 1.0, 1e-12);
  EXPECT_LT((c.Q_phi(q) * c.v(q)).norm(), 1e-12);  // v is normal in joint space
}

TEST_F(StraightConstraintTest, TimeDerivativesMatchFiniteDifferences) {
  const Vector2 q = q_on_surface(), qd(0.6, -0.9);
  const double h = 1e-6;
  const Matrix2 Pd_fd = (c.P_phi(q + h * qd) - c.P_phi(q - h * qd)) / (2 * h);
  EXPECT_LT((c.P_phi_dot(q, qd) - Pd_fd).norm(), 1e-7);
  EXPECT_LT((c.Q_phi_dot(q, qd) + Pd_fd).norm(), 1e-7);
  const Vector2 vbd_fd = (c.v_bar(q + h * qd) - c.v_bar(q - h * qd)) / (2 * h);
  EXPECT_LT((c.v_bar_dot(q, qd) - vbd_fd).norm(), 1e-6);
}

TEST_F(StraightConstraintTest, NormalVelocityIsPositiveWhenLeavingTheSurface) {
  const Vector2 q = q_on_surface();
  const Vector2 qd_away = kin.jacobian(q).inverse() * Vector2(0.0, -0.1);  // −y: away
  EXPECT_NEAR(c.normal_velocity(q, qd_away), 0.1, 1e-12);
  EXPECT_NEAR(c.tangential_velocity(q, qd_away), 0.0, 1e-12);
}

TEST_F(StraightConstraintTest, RelocationMovesTheLineAndReportsTheOffset) {
  EXPECT_TRUE(c.set_surface_point({0.1, 0.545}));  // real part sits 5 mm closer
  EXPECT_NEAR(c.phi({-0.3, 0.545}), 0.0, 1e-15);
  EXPECT_NEAR(c.offset_from_nominal_m(), 0.005, 1e-15);
  EXPECT_LT((c.project_point({0.2, 0.50}) - Vector2(0.2, 0.545)).norm(), 1e-15);
  EXPECT_LT((c.tangential_part({0.07, 0.3}) - Vector2(0.07, 0.0)).norm(), 1e-15);
  EXPECT_FALSE(c.set_surface_point({NAN, 0.5}));
  EXPECT_NEAR(c.offset_from_nominal_m(), 0.005, 1e-15);
}

TEST(StraightConstraint, ZeroNormalIsRejected) {
  StraightConstraintParams p;
  p.normal = Vector2::Zero();
  EXPECT_THROW(StraightConstraint(Arm2LinkKinematics{}, p), ConfigError);
}

}  // namespace
}  // namespace hil::control
