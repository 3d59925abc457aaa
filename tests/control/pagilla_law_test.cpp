// control/pagilla_law.hpp: Pagilla & Yu's controller behind the CellLaw
// interface, and the sensor-to-world force map of its cell.
#include "control/pagilla_law.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <string>

#include "control/control_error.hpp"

namespace hil::control {
namespace {

TEST(PlanarForceInWorld, TheForceTurnsWithLinkTwoAndTheMount) {
  // q1 + q2 = 60°, mount 30°: the sensor's x points along world y.
  const Vector2 f = planar_force_in_world(Vector3(2.0, 0.0, 7.0), M_PI / 6, M_PI / 6, M_PI / 6);
  EXPECT_NEAR(f[0], 0.0, 1e-12);
  EXPECT_NEAR(f[1], 2.0, 1e-12);
  // sensor y at θ = 0 stays world y; z (out of the plane) is dropped.
  const Vector2 g = planar_force_in_world(Vector3(0.0, 3.0, 5.0), 0.4, -0.4, 0.0);
  EXPECT_NEAR(g[0], 0.0, 1e-12);
  EXPECT_NEAR(g[1], 3.0, 1e-12);
  // θ = 90°: sensor y points along world −x (R(θ) [0, 3] = [−3, 0] by hand).
  const Vector2 h = planar_force_in_world(Vector3(0.0, 3.0, 0.0), M_PI / 2, 0.0, 0.0);
  EXPECT_NEAR(h[0], -3.0, 1e-12);
  EXPECT_NEAR(h[1], 0.0, 1e-12);
}

CellMeasurement at_home(const PagillaLaw& law, const Vector3& force_S_n = Vector3::Zero()) {
  const Vector2 q = law.controller().home_joint_position_rad();
  CellMeasurement m;
  m.joints = 2;
  m.q_rad[0] = q[0];
  m.q_rad[1] = q[1];
  m.force_S_n = force_S_n;
  return m;
}

TEST(PagillaLaw, StepsTheSurfaceFinishingControllerWithTheForceAlongTheConstraint) {
  PagillaLawConfig cfg;
  cfg.sensor_mount_angle_rad = 0.3;
  PagillaLaw law(cfg);
  SurfaceFinishingController reference(PagillaLaw::centre_config(cfg));
  for (int k = 0; k < 50; ++k) {
    CellMeasurement m = at_home(law, Vector3(1.0 + 0.1 * k, -2.0, 0.5));
    m.t_s = 0.004 * k;
    m.qdot_rad_s[0] = 0.01 * k;
    Measurement r;
    r.t_s = m.t_s;
    r.period_s = m.period_s;
    r.q_rad = Vector2(m.q_rad[0], m.q_rad[1]);
    r.qdot_rad_s = Vector2(m.qdot_rad_s[0], m.qdot_rad_s[1]);
    const Vector2 f_W = planar_force_in_world(m.force_S_n, m.q_rad[0], m.q_rad[1], 0.3);
    r.f_n_n = reference.constraint().n().dot(f_W);
    r.f_t_n = reference.constraint().t().dot(f_W);
    const Output expected = reference.step(r);
    const CellCommand got = law.step(m);
    ASSERT_EQ(got.status, LawStatus::kOk);
    EXPECT_EQ(got.torque_nm[0], expected.tau_nm[0]) << "cycle " << k;
    EXPECT_EQ(got.torque_nm[1], expected.tau_nm[1]) << "cycle " << k;
    EXPECT_STREQ(got.phase, to_string(expected.phase));
    // The signals are the columns the metrics read, in order.
    const auto names = law.signals();
    ASSERT_EQ(names.size(), 18u);
    EXPECT_STREQ(names[10].name, "f_n_n");
    EXPECT_EQ(got.signals[10], r.f_n_n);
    EXPECT_STREQ(names[17].name, "xi_hat");
    EXPECT_EQ(got.signals[17], expected.xi_hat);
  }
}

TEST(PagillaLaw, TheToolCentreFollowsTheNominalSurfaceOffsetByTheModelsRadius) {
  PagillaLawConfig cfg;
  cfg.tool_radius_m = 0.008;
  EXPECT_NEAR(PagillaLaw::centre_config(cfg).trajectory.surface_y_m, 0.55 - 0.008, 1e-15);
  PagillaLaw law(cfg);
  EXPECT_NEAR(law.controller().constraint().surface_point_m().y(), 0.55 - 0.008, 1e-15);
  cfg.tool_radius_m = -0.001;
  EXPECT_THROW(PagillaLaw{cfg}, ConfigError);
}

TEST(PagillaLaw, AStartAwayFromHomeIsRefusedWithTheDistance) {
  PagillaLaw law(PagillaLawConfig{});
  EXPECT_EQ(law.check_start(at_home(law)), "");
  CellMeasurement m = at_home(law);
  m.q_rad[0] += 0.2;  // ~0.2 rad × 0.40 m at the tool
  const std::string why = law.check_start(m);
  EXPECT_NE(why.find("from home C"), std::string::npos) << why;
  EXPECT_NE(why.find("trajectory.home_m"), std::string::npos) << why;
}

// Free-motion laps come before the task: the run is longer by 2·t_CD each,
// and the log names them apart from the task's C→D.
TEST(PagillaLaw, FreeMotionLapsLengthenTheRunAndAreNamedInTheLog) {
  PagillaLawConfig cfg;
  EXPECT_DOUBLE_EQ(PagillaLaw(cfg).task_duration_s(), 12.0);  // 3 + 3 + 4 + 2 s
  cfg.controller.free_motion_laps = 3;
  PagillaLaw law(cfg);
  EXPECT_DOUBLE_EQ(law.task_duration_s(), 3 * 2 * 3.0 + 12.0);
  CellMeasurement m = at_home(law);
  m.t_s = 17.9;  // the third lap's way back
  EXPECT_STREQ(law.step(m).segment, "free_motion_lap");
  m.t_s = 18.1;  // the task's C→D
  EXPECT_STREQ(law.step(m).segment, "home_to_d");
}

TEST(PagillaLaw, ReportsAPhaseSwitchAsAnEventWithItsCause) {
  PagillaLaw law(PagillaLawConfig{});
  bool seen = false;
  // Press on the part while the trajectory runs: the first impact switches phase.
  for (int k = 0; k < 3000 && !seen; ++k) {
    CellMeasurement m = at_home(law, k > 10 ? Vector3(0.0, 50.0, 0.0) : Vector3::Zero());
    m.t_s = 0.004 * k;
    const CellCommand c = law.step(m);
    if (c.event) {
      seen = true;
      EXPECT_NE(std::string(c.event->c_str()).find("free -> "), std::string::npos) << c.event->c_str();
    }
  }
  EXPECT_TRUE(seen);
}

}  // namespace
}  // namespace hil::control
