#include "control/task_trajectory.hpp"

#include <cmath>

#include <gtest/gtest.h>

#include "control/control_error.hpp"

namespace hil::control {
namespace {

class TaskTrajectoryTest : public ::testing::TestWithParam<double> {
 protected:
  TrajectoryParams params() const {
    TrajectoryParams p;
    p.feed_speed_m_s = GetParam();
    return p;
  }
};

TEST_P(TaskTrajectoryTest, TotalIs12SecondsWithSegmentsInOrder) {
  const TaskTrajectory tr(params(), {});
  EXPECT_DOUBLE_EQ(tr.total_duration_s(), 12.0);
  EXPECT_EQ(tr.sample(1.0).segment, Segment::kHomeToD);
  EXPECT_EQ(tr.sample(4.0).segment, Segment::kApproachDA);
  EXPECT_EQ(tr.sample(7.0).segment, Segment::kFeedAB);
  EXPECT_EQ(tr.sample(11.0).segment, Segment::kRetreatBC);
  EXPECT_EQ(tr.sample(12.5).segment, Segment::kDone);
  EXPECT_DOUBLE_EQ(tr.segment_start_s(Segment::kFeedAB), 6.0);
  EXPECT_DOUBLE_EQ(tr.segment_start_s(Segment::kRetreatBC), 10.0);
}

TEST_P(TaskTrajectoryTest, LandsAtANominalSurfaceWithZeroNormalVelocityAndAcceleration) {
  const TaskTrajectory tr(params(), {});
  const double tA = tr.segment_start_s(Segment::kFeedAB);
  const TaskSample s = tr.sample(tA);
  EXPECT_NEAR(s.x_d_m(1), 0.55, 1e-15);
  EXPECT_NEAR(s.x_d_m(0), -0.25, 1e-15);
  EXPECT_NEAR(s.xdot_d_m_s(1), 0.0, 1e-15);
  EXPECT_NEAR(s.xddot_d_m_s2(1), 0.0, 1e-15);
  // Just before A: still approaching from the free side, normal speed → 0.
  const TaskSample before = tr.sample(tA - 1e-3);
  EXPECT_LT(before.x_d_m(1), 0.55);
  EXPECT_GE(before.xdot_d_m_s(1), 0.0);
  EXPECT_LT(before.xdot_d_m_s(1), 1e-6);
  // Never on the wrong side of the nominal surface.
  for (double t = 0.0; t <= 12.0; t += 1e-3) EXPECT_LE(tr.sample(t).x_d_m(1), 0.55 + 1e-15) << t;
}

TEST_P(TaskTrajectoryTest, FeedIsConstantSpeedAlongTheSurfaceForVTimesTab) {
  const TaskTrajectory tr(params(), {});
  const double v = GetParam();
  for (double t = 6.0; t < 10.0; t += 0.01) {
    const TaskSample s = tr.sample(t);
    EXPECT_NEAR(s.xdot_d_m_s(0), v, 1e-15);
    EXPECT_NEAR(s.xdot_d_m_s(1), 0.0, 1e-15);
    EXPECT_NEAR(s.x_d_m(1), 0.55, 1e-15);
  }
  EXPECT_NEAR((tr.point_B() - tr.point_A()).norm(), v * 4.0, 1e-12);
  EXPECT_NEAR(tr.sample(10.0 - 1e-9).x_d_m(0), -0.25 + v * 4.0, 1e-9);
}

TEST_P(TaskTrajectoryTest, PositionVelocityAccelerationAreContinuousAtEveryBoundary) {
  const TaskTrajectory tr(params(), {});
  for (const double tb : {0.0, 3.0, 6.0, 10.0, 12.0}) {
    const double eps = 1e-9;
    const TaskSample a = tr.sample(tb - eps), b = tr.sample(tb + eps);
    EXPECT_LT((a.x_d_m - b.x_d_m).norm(), 1e-8) << tb;
    EXPECT_LT((a.xdot_d_m_s - b.xdot_d_m_s).norm(), 1e-7) << tb;
    EXPECT_LT((a.xddot_d_m_s2 - b.xddot_d_m_s2).norm(), 1e-6) << tb;
  }
}

TEST_P(TaskTrajectoryTest, VelocityAndAccelerationAreTheDerivatives) {
  const TaskTrajectory tr(params(), {});
  const double h = 1e-5;
  for (double t = 0.01; t < 12.0; t += 0.0537) {
    const TaskSample m = tr.sample(t - h), s = tr.sample(t), p = tr.sample(t + h);
    EXPECT_LT(((p.x_d_m - m.x_d_m) / (2 * h) - s.xdot_d_m_s).norm(), 1e-7) << t;
    EXPECT_LT(((p.xdot_d_m_s - m.xdot_d_m_s) / (2 * h) - s.xddot_d_m_s2).norm(), 1e-5) << t;
  }
}

TEST_P(TaskTrajectoryTest, StartsAndEndsAtHomeAtRest) {
  const TaskTrajectory tr(params(), {});
  for (const double t : {0.0, 12.0, 20.0}) {
    const TaskSample s = tr.sample(t);
    EXPECT_LT((s.x_d_m - tr.point_C()).norm(), 1e-12) << t;
    EXPECT_LT(s.xdot_d_m_s.norm(), 1e-12) << t;
  }
}

TEST_P(TaskTrajectoryTest, JointReferenceIsConsistentWithTheTaskSample) {
  const TaskTrajectory tr(params(), {});
  const Arm2LinkKinematics& k = tr.kinematics();
  for (double t = 0.0; t <= 12.0; t += 0.1) {
    const TaskSample s = tr.sample(t);
    JointReference r;
    ASSERT_TRUE(tr.joint_reference(s, r)) << t;
    EXPECT_LT((k.forward(r.q_d_rad) - s.x_d_m).norm(), 1e-12);
    EXPECT_LT((k.jacobian(r.q_d_rad) * r.qdot_d_rad_s - s.xdot_d_m_s).norm(), 1e-12);
    EXPECT_GT(r.q_d_rad(1), 0.0);  // default elbow
  }
}

INSTANTIATE_TEST_SUITE_P(FeedSpeeds, TaskTrajectoryTest, ::testing::Values(0.07, 0.14));

TEST(TaskTrajectory, InvalidDurationThrowsNamingIt) {
  TrajectoryParams p;
  p.t_AB_s = -1.0;
  try {
    TaskTrajectory tr(p, {});
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("t_AB_s"), std::string::npos) << e.what();
  }
}

TEST(TaskTrajectory, UnreachablePathThrowsWithThePoint) {
  TrajectoryParams p;
  p.feed_speed_m_s = 0.5;  // B would be at x = 1.75 m
  try {
    TaskTrajectory tr(p, {});
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("not reachable"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace hil::control
