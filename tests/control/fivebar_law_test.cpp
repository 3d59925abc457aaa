// control/fivebar_law.hpp: Uddin & Nasu Eq. 13 against an in-test rigid
// five-bar (fivebar_sim.hpp) pressing on a spring wall.
#include "control/fivebar_law.hpp"

#include <gtest/gtest.h>

#include <Eigen/LU>

#include <cmath>
#include <cstring>
#include <string>
#include <vector>

#include "control/control_error.hpp"
#include "fivebar_sim.hpp"

namespace hil::control {
namespace {

using testing::FivebarSim;
using testing::FivebarWall;

struct LawRun {
  std::vector<CellCommand> cmds;
  std::vector<double> t;
};

// The plant differs from the controller's model: more friction, a heavier
// tool and a balancer set 0.3 N off, so the force integral has work to do.
FivebarMassParams plant_truth(const FivebarMassParams& model) {
  FivebarMassParams p = model;
  p.coulomb_nm = Vector2(0.04, 0.03);
  p.viscous_nms = Vector2(0.02, 0.015);
  p.end_mass_kg = model.end_mass_kg + 0.03;
  return p;
}

LawRun run(FivebarLaw& law, FivebarSim& sim, double period_s = 0.004) {
  LawRun r;
  Vector2 applied = Vector2::Zero();
  const int cycles = static_cast<int>(std::lround(law.task_duration_s() / period_s));
  for (int k = 0; k < cycles; ++k) {
    const CellCommand c = law.step(sim.measure(k * period_s, period_s));
    // The task starts at rest: before t = 0 the drives held the arm with the
    // law's first command (so the one-period delay does not drop the arm).
    if (k == 0) applied = Vector2(c.torque_nm[0], c.torque_nm[1]);
    sim.integrate(applied, period_s);
    applied = Vector2(c.torque_nm[0], c.torque_nm[1]);
    r.cmds.push_back(c);
    r.t.push_back(k * period_s);
  }
  return r;
}

FivebarSim start_sim(const FivebarLaw& law, double plant_lift_n, const FivebarWall& wall) {
  FivebarSim sim(plant_truth(law.config().model), plant_lift_n, wall);
  sim.sensor_mount_angle_rad = law.config().sensor_mount_angle_rad;
  EXPECT_TRUE(sim.dynamics().kinematics().inverse(law.config().path_start_m, sim.q));
  return sim;  // at the first point, touching the wall with zero force, at rest
}

int signal_index(const FivebarLaw& law, const char* name) {
  const auto s = law.signals();
  for (std::size_t i = 0; i < s.size(); ++i)
    if (std::strcmp(s[i].name, name) == 0) return static_cast<int>(i);
  ADD_FAILURE() << "no signal " << name;
  return 0;
}

void expect_tracks(const FivebarLaw& law, const LawRun& r, double f_d) {
  const int fn = signal_index(law, "f_n_n"), ep = signal_index(law, "e_t_m"), en = signal_index(law, "e_n_m");
  const auto& lim = law.config().torque_limit_nm;
  double worst_path = 0.0, worst_force = 0.0;
  for (std::size_t k = 0; k < r.cmds.size(); ++k) {
    const CellCommand& c = r.cmds[k];
    ASSERT_EQ(c.status, LawStatus::kOk) << "t = " << r.t[k];
    EXPECT_LE(std::abs(c.torque_nm[0]), lim[0]);
    EXPECT_LE(std::abs(c.torque_nm[1]), lim[1]);
    EXPECT_EQ(c.signals[signal_index(law, "sat1")] + c.signals[signal_index(law, "sat2")], 0.0) << "t = " << r.t[k];
    if (r.t[k] < 0.5) continue;  // force build-up at the start
    worst_path = std::max({worst_path, std::abs(c.signals[ep]), std::abs(c.signals[en])});
    worst_force = std::max(worst_force, std::abs(c.signals[fn] - f_d));
  }
  EXPECT_LT(worst_path, 1e-3);
  EXPECT_LT(worst_force, 0.2);
  // Steady state at the end point.
  EXPECT_NEAR(r.cmds.back().signals[fn], f_d, 0.05);
  EXPECT_STREQ(r.cmds.back().phase, "done");
}

TEST(FivebarLaw, SimulationCaseHoldsFiveNewtonsAndThePathWithinTheMotorLimits) {
  FivebarLawConfig cfg;  // paper simulation: F_b = 12 N, f_d = 5 N, (0.3, 0) -> (0.3, 0.1)
  FivebarLaw law(cfg);
  FivebarSim sim = start_sim(law, 12.3, FivebarWall{});
  const LawRun r = run(law, sim);
  expect_tracks(law, r, 5.0);
  std::vector<std::string> events;
  for (const auto& c : r.cmds)
    if (c.event) events.emplace_back(c.event->c_str());
  ASSERT_EQ(events.size(), 2u);
  EXPECT_EQ(events[0].rfind("approach -> hybrid", 0), 0u) << events[0];
  EXPECT_EQ(events[1].rfind("hybrid -> done", 0), 0u) << events[1];
}

// The guarded approach: 0.5 mm clear of the wall, the tool moves in at
// approach_speed_m_s with no force command, touches, then the force loop
// takes over (no contact before the gap is closed, contact well inside
// approach_s, and the measured force never beyond 3 f_d).
TEST(FivebarLaw, TheGuardedApproachClosesAGapSlowlyThenHoldsTheForce) {
  FivebarLawConfig cfg;
  FivebarLaw law(cfg);
  FivebarSim sim = start_sim(law, 12.3, FivebarWall{});
  Vector2 q_clear;
  ASSERT_TRUE(sim.dynamics().kinematics().inverse(cfg.path_start_m + Vector2(-5e-4, 0.0), q_clear));
  sim.q = q_clear;
  const LawRun r = run(law, sim);
  const int fn = signal_index(law, "f_n_n"), fc = signal_index(law, "f_c_n"), ic = signal_index(law, "in_contact");
  double t_contact = -1.0, peak = 0.0;
  for (std::size_t k = 0; k < r.cmds.size(); ++k) {
    const CellCommand& c = r.cmds[k];
    peak = std::max(peak, c.signals[fn]);
    if (t_contact < 0.0 && c.signals[ic] > 0.5) t_contact = r.t[k];
    if (t_contact < 0.0) {
      EXPECT_EQ(c.signals[fc], 0.0) << "no force command before contact, t = " << r.t[k];
    }
  }
  // 0.5 mm at 2 mm/s: about 0.25 s plus the reference's lag.
  EXPECT_GT(t_contact, 0.15);
  EXPECT_LT(t_contact, 0.6);
  EXPECT_LT(peak, 3.0 * cfg.f_d_n);
  EXPECT_NEAR(r.cmds.back().signals[fn], cfg.f_d_n, 0.05);
}

FivebarLawConfig experiment_config(double lift_n) {
  FivebarLawConfig cfg;
  cfg.path_start_m = Vector2(0.28, 0.22);
  cfg.path_end_m = Vector2(0.28, 0.26);
  cfg.surface_point_m = Vector2(0.28, 0.0);
  cfg.t_f_s = 8.5;  // 40 mm at 0.005 m/s with t_b = 0.5 s
  cfg.f_d_n = 2.0;
  cfg.lift_n = lift_n;
  return cfg;
}

TEST(FivebarLaw, ExperimentCaseHoldsTwoNewtonsWithTheBalancer) {
  FivebarLaw law(experiment_config(12.0));
  FivebarWall wall;
  wall.point_m = Vector2(0.28, 0.0);
  FivebarSim sim = start_sim(law, 12.0, wall);
  expect_tracks(law, run(law, sim), 2.0);
}

TEST(FivebarLaw, WithoutTheBalancerTheArmCannotHoldItselfAndTheTaskStops) {
  FivebarLaw law(experiment_config(0.0));
  FivebarWall wall;
  wall.point_m = Vector2(0.28, 0.0);
  FivebarSim sim = start_sim(law, 0.0, wall);
  const LawRun r = run(law, sim);
  std::size_t stop = r.cmds.size();
  for (std::size_t k = 0; k < r.cmds.size(); ++k)
    if (r.cmds[k].status == LawStatus::kSaturationStop) {
      stop = k;
      break;
    }
  ASSERT_LT(stop, r.cmds.size()) << "no saturation stop";
  ASSERT_TRUE(r.cmds[stop].event.has_value());
  EXPECT_NE(std::string(r.cmds[stop].event->c_str()).find("-> saturation_stop"), std::string::npos);
  // The N cycles before the stop were all saturated.
  const int n = law.config().saturation_stop_cycles;
  ASSERT_GE(static_cast<int>(stop), n - 1);
  for (std::size_t k = stop - (n - 1); k < stop; ++k) {
    const auto& c = r.cmds[k];
    EXPECT_EQ(c.signals[signal_index(law, "sat1")] + c.signals[signal_index(law, "sat2")] > 0.0, true) << k;
  }
  for (std::size_t k = stop; k < r.cmds.size(); ++k) {
    EXPECT_EQ(r.cmds[k].status, LawStatus::kSaturationStop);
    EXPECT_STREQ(r.cmds[k].phase, "saturation_stop");
    EXPECT_EQ(r.cmds[k].torque_nm[0], 0.0);
    EXPECT_EQ(r.cmds[k].torque_nm[1], 0.0);
    if (k > stop) {
      EXPECT_FALSE(r.cmds[k].event.has_value());
    }
  }
  EXPECT_STREQ(to_string(LawStatus::kSaturationStop), "saturation stop");
  law.reset();
  EXPECT_FALSE(law.stopped());
}

TEST(FivebarLaw, TheFirstCycleIsEquation13ComputedByHand) {
  FivebarLawConfig cfg;
  cfg.approach_speed_m_s = 0.0;  // the force loop from the first cycle, as printed
  FivebarLaw law(cfg);
  const FivebarDynamics dyn(cfg.model);
  Vector2 q;
  ASSERT_TRUE(dyn.kinematics().inverse(Vector2(0.301, 0.002), q));
  const Vector2 qd(0.05, -0.02);
  CellMeasurement m;
  m.joints = 2;
  m.t_s = 0.0;
  m.q_rad[0] = q[0], m.q_rad[1] = q[1];
  m.qdot_rad_s[0] = qd[0], m.qdot_rad_s[1] = qd[1];
  // f_W = (3, 0.4) N, so f_n = nᵀ f_W = −3 N with n = (−1, 0); the sensor on
  // link 4 reports it in S (x axis at q2 + π), plus 9 N out of the plane.
  m.force_S_n = testing::FivebarSim::to_sensor(Vector2(3.0, 0.4), q[1] + M_PI);
  m.force_S_n[2] = 9.0;
  const CellCommand c = law.step(m);
  // By hand: t = (0, 1), n = (−1, 0), x_d = (0.3, 0), ẋ_d = ẍ_d = 0, ∫e_f = 0 in the first cycle.
  const Matrix2 J = dyn.kinematics().jacobian(q);
  const Vector2 x = dyn.kinematics().forward(q), v = J * qd;
  const Vector2 a(-40.0 * v[0], 900.0 * (0.0 - x[1]) + 60.0 * (0.0 - v[1]));
  const double f_c = 5.0 + 0.5 * (5.0 - (-3.0));
  const Vector2 tau = dyn.mass_matrix(q) * J.inverse() * (a - dyn.kinematics().jacobian_dot(q, qd) * qd) +
                      dyn.coriolis(q, qd) + dyn.gravity(q) + dyn.friction(qd) - J.transpose() * Vector2(0, 12.0) +
                      J.transpose() * Vector2(f_c, 0.0);
  ASSERT_EQ(c.status, LawStatus::kOk);
  EXPECT_NEAR(c.signals[signal_index(law, "tau1_demand_nm")], tau[0], 1e-9);
  EXPECT_NEAR(c.signals[signal_index(law, "tau2_demand_nm")], tau[1], 1e-9);
  EXPECT_NEAR(c.torque_nm[0], std::clamp(tau[0], -2.0, 2.0), 1e-9);
  EXPECT_NEAR(c.torque_nm[1], std::clamp(tau[1], -3.9, 3.9), 1e-9);
  EXPECT_NEAR(c.signals[signal_index(law, "f_n_n")], -3.0, 1e-12);
  EXPECT_NEAR(c.signals[signal_index(law, "f_t_n")], 0.4, 1e-12);
  EXPECT_STREQ(c.phase, "approach");
}

TEST(FivebarLaw, TheSensorFrameTurnsWithLinkFourAndItsMountAngle) {
  // The same wall force f_W = (−2, 0.7) N read by a sensor whose x axis is
  // along link 4 (A -> E, angle q2 + π) turned by δ = 0.3 rad: the law gives
  // back f_n = nᵀ f_W = 2 N and f_t = tᵀ f_W = 0.7 N.
  FivebarLawConfig cfg;
  cfg.sensor_mount_angle_rad = 0.3;
  FivebarLaw law(cfg);
  Vector2 q;
  ASSERT_TRUE(law.dynamics().kinematics().inverse(Vector2(0.30, 0.0), q));
  // x axis along link 4 from A to E: E − A = −l4 (cos q2, sin q2) at angle q2 + π.
  const Vector2 A(0.26 * std::cos(q[0]), 0.26 * std::sin(q[0]));
  const Vector2 AE = Vector2(0.30, 0.0) - A;
  EXPECT_NEAR(std::remainder(std::atan2(AE[1], AE[0]) - (q[1] + M_PI), 2 * M_PI), 0.0, 1e-9);
  CellMeasurement m;
  m.joints = 2;
  m.q_rad[0] = q[0], m.q_rad[1] = q[1];
  m.force_S_n = testing::FivebarSim::to_sensor(Vector2(-2.0, 0.7), q[1] + M_PI + 0.3);
  const CellCommand c = law.step(m);
  EXPECT_NEAR(c.signals[signal_index(law, "f_n_n")], 2.0, 1e-12);
  EXPECT_NEAR(c.signals[signal_index(law, "f_t_n")], 0.7, 1e-12);
}

TEST(FivebarLaw, ANonFiniteMeasurementCommandsZeroTorque) {
  FivebarLaw law(FivebarLawConfig{});
  CellMeasurement m;
  m.joints = 2;
  m.q_rad[0] = NAN;
  const CellCommand c = law.step(m);
  EXPECT_EQ(c.status, LawStatus::kInvalidMeasurement);
  EXPECT_EQ(c.torque_nm[0], 0.0);
  EXPECT_EQ(c.torque_nm[1], 0.0);
}

TEST(FivebarLaw, AStartAwayFromThePathsFirstPointIsRefusedWithTheDistance) {
  FivebarLaw law(FivebarLawConfig{});
  Vector2 q;
  ASSERT_TRUE(law.dynamics().kinematics().inverse(Vector2(0.3, 0.0), q));
  CellMeasurement m;
  m.joints = 2;
  m.q_rad[0] = q[0], m.q_rad[1] = q[1];
  EXPECT_EQ(law.check_start(m), "");
  ASSERT_TRUE(law.dynamics().kinematics().inverse(Vector2(0.3, 0.02), q));
  m.q_rad[0] = q[0], m.q_rad[1] = q[1];
  const std::string msg = law.check_start(m);
  EXPECT_NE(msg.find("20.0 mm"), std::string::npos) << msg;
}

TEST(FivebarLaw, APathThroughTheSingularityOrOffTheSurfaceIsRefused) {
  FivebarLawConfig cfg;
  cfg.path_start_m = Vector2(0.30, 0.0);
  cfg.path_end_m = Vector2(0.639, 0.0);
  cfg.surface_point_m = Vector2(0.0, 0.0);
  cfg.surface_normal = Vector2(0.0, 1.0);
  try {
    FivebarLaw law(cfg);
    FAIL() << "no throw";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("singularity margin"), std::string::npos) << e.what();
  }
  FivebarLawConfig off;
  off.surface_point_m = Vector2(0.31, 0.0);
  EXPECT_THROW(FivebarLaw{off}, ConfigError);
}

}  // namespace
}  // namespace hil::control
