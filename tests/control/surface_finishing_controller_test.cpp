#include "control/surface_finishing_controller.hpp"

#include <cmath>
#include <cstdio>
#include <vector>

#include <gtest/gtest.h>

#include "control/control_error.hpp"
#include "tests/control/cell_md_config.hpp"
#include "tests/control/rigid_arm_sim.hpp"

namespace hil::control {
namespace {

const Vector3 kTrueBeta(3.25, 0.12, 0.20);

struct TaskRun {
  std::vector<PhaseEvent> events;
  double peak_f_n = 0.0;
  int contact_losses = 0;  // contact lost (f_n → 0) after the first contact, before B
  double max_free_error_m = 0.0;
  Vector2 final_x = Vector2::Zero();
  Vector3 beta_hat_at_A = Vector3::Zero();
  double surface_offset_m = 0.0;  // relocated − nominal, after the first switch
};

TaskRun run_task(const ControllerConfig& cfg, double zeta_m, double duration_s = 13.0,
                 double period_s = 0.004, bool one_period_delay = true) {
  SurfaceFinishingController ctl(cfg);
  testing::ContactModel cm;
  cm.enabled = true;
  cm.y_true_m = cfg.trajectory.surface_y_m - zeta_m;
  testing::RigidArmSim sim(kTrueBeta, cfg.geometry, cm);
  sim.q = ctl.home_joint_position_rad();
  TaskRun run;
  bool in_contact = false, touched = false;
  const double t_A = cfg.laps_duration_s() + ctl.trajectory().segment_start_s(Segment::kFeedAB);
  const double t_B = cfg.laps_duration_s() + ctl.trajectory().segment_start_s(Segment::kRetreatBC);
  testing::run_closed_loop(sim, period_s, static_cast<int>(std::lround(duration_s / period_s)), [&](const Measurement& m) {
    const Output o = ctl.step(m);
    EXPECT_EQ(o.status, StepStatus::kOk) << m.t_s;
    if (o.event) run.events.push_back(*o.event);
    if (o.event && run.events.size() == 1) run.surface_offset_m = o.surface_offset_m;
    run.peak_f_n = std::max(run.peak_f_n, m.f_n_n);
    const bool c = m.f_n_n > 0.0;
    if (c) touched = true;
    if (touched && in_contact && !c && m.t_s < t_B) ++run.contact_losses;
    in_contact = c;
    if (m.t_s < t_A - 0.5) run.max_free_error_m = std::max(run.max_free_error_m, (o.x_m - o.x_d_m).norm());
    if (std::fabs(m.t_s - t_A) < 1e-6) run.beta_hat_at_A = o.beta_hat;
    return o.tau_nm;
  }, {}, one_period_delay);
  run.final_x = sim.kinematics().forward(sim.q);
  return run;
}

TEST(SurfaceFinishingController, DefaultConfigIsTheDocumentedOne) {
  const ControllerConfig cfg;
  EXPECT_EQ(cfg.free_motion.F_v, Matrix2(Vector2(10, 10).asDiagonal()));
  EXPECT_EQ(cfg.free_motion.Lambda_p, Matrix2(Vector2(20, 15).asDiagonal()));
  EXPECT_EQ(cfg.free_motion.Gamma, Matrix3(Vector3(2.0, 0.2, 0.2).asDiagonal()));
  EXPECT_EQ(cfg.free_motion.beta_0, Vector3(1.0, 0.1, 0.1));
  EXPECT_DOUBLE_EQ(cfg.transition.lambda_in, 0.6);
  EXPECT_DOUBLE_EQ(cfg.transition.lambda_p, 15.0);
  EXPECT_DOUBLE_EQ(cfg.constrained.beta_f, 0.01);
  EXPECT_DOUBLE_EQ(cfg.constrained.f_nd_n, 45.0);
  EXPECT_DOUBLE_EQ(cfg.supervisor.impact_force_threshold_n, 1.0);
  EXPECT_EQ(cfg.torque_limit_nm, Vector2(245.0, 40.0));
  // The controller program's values (docs/control.md, docs/scenarios.md).
  EXPECT_DOUBLE_EQ(cfg.tangent_sign, -1.0);
  EXPECT_DOUBLE_EQ(cfg.transition.sgn_boundary_rad_s, 0.1);
}

TEST(SurfaceFinishingController, FullTaskAtZetaZeroLandsAtRestRegulatesTheForceAndReturnsHome) {
  const ControllerConfig cfg = testing::cell_md_config();
  const TaskRun run = run_task(cfg, 0.0);
  // Lands at A at rest (ζ = 0: no impact), so force control starts at once.
  ASSERT_EQ(run.events.size(), 2u);
  EXPECT_EQ(run.events[0].from, Phase::kFree);
  EXPECT_EQ(run.events[0].to, Phase::kConstrained);
  EXPECT_EQ(run.events[0].kind, SwitchCause::kLandedAtA);
  EXPECT_NEAR(run.events[0].t_s, 6.0, 0.05);  // lands at A
  EXPECT_EQ(run.events[1].to, Phase::kFree);
  EXPECT_NEAR(run.events[1].t_s, 10.0, 1e-9);
  EXPECT_EQ(run.contact_losses, 0);
  EXPECT_LT(run.peak_f_n, 1.5 * 45.0);
  EXPECT_LT(run.max_free_error_m, 0.01);
  EXPECT_LT((run.final_x - Vector2(0.20, 0.35)).norm(), 2e-3);
  std::printf("[ measured ] zeta 0: peak f_n %.1f N, max free-motion task error %.2f mm, "
              "p_hat at A (%.3f, %.3f, %.3f)\n", run.peak_f_n, 1e3 * run.max_free_error_m,
              run.beta_hat_at_A(0), run.beta_hat_at_A(1), run.beta_hat_at_A(2));
  for (const auto& e : run.events) {
    std::printf("[ measured ]   %.3f s %s -> %s: %s\n", e.t_s, to_string(e.from), to_string(e.to),
                std::string(e.cause()).c_str());
  }
}

// Free-motion laps C→D→C before the task: C→D as in the task, then the
// same path back in reverse time, rest to rest, and then the task.
TEST(SurfaceFinishingController, FreeMotionLapsRetraceCToDAndThenTheTaskStarts) {
  ControllerConfig cfg = testing::cell_md_config();
  cfg.free_motion_laps = 2;
  const double T = cfg.trajectory.t_CD_s;  // 3 s
  EXPECT_DOUBLE_EQ(cfg.laps_duration_s(), 2 * 2 * 3.0);
  SurfaceFinishingController ctl(cfg);
  const Vector2 C = ctl.trajectory().point_C(), D = ctl.trajectory().point_D();
  auto at = [&](double t_s) {
    Measurement m;
    m.t_s = t_s;
    m.q_rad = ctl.home_joint_position_rad();
    return ctl.step(m);
  };
  const Output o0 = at(0.0), oD = at(T), oC = at(2 * T), oD2 = at(3 * T), task0 = at(4 * T);
  EXPECT_EQ(o0.lap, 1);
  EXPECT_LT((o0.x_d_m - C).norm(), 1e-9);
  EXPECT_EQ(oD.lap, 1);
  EXPECT_LT((oD.x_d_m - D).norm(), 1e-9);
  EXPECT_EQ(oC.lap, 2);
  EXPECT_LT((oC.x_d_m - C).norm(), 1e-9);
  EXPECT_EQ(oD2.lap, 2);
  EXPECT_LT((oD2.x_d_m - D).norm(), 1e-9);
  EXPECT_EQ(task0.lap, 0);
  EXPECT_EQ(task0.segment, Segment::kHomeToD);
  EXPECT_LT((task0.x_d_m - C).norm(), 1e-9);
  EXPECT_LT(task0.xdot_d_m_s.norm(), 1e-9);
  // The way back is the way out reversed: same point, opposite velocity.
  const Output out = at(T - 0.7), back = at(T + 0.7);
  EXPECT_EQ(back.segment, Segment::kHomeToD);
  EXPECT_LT((back.x_d_m - out.x_d_m).norm(), 1e-12);
  EXPECT_LT((back.xdot_d_m_s + out.xdot_d_m_s).norm(), 1e-12);
  EXPECT_GT(out.xdot_d_m_s.norm(), 0.01);
  // A is reached t_CD + t_DA after the laps.
  EXPECT_EQ(at(4 * T + 3.0 + 3.0 + 0.01).segment, Segment::kFeedAB);
  EXPECT_EQ(at(4 * T + 3.0 + 3.0 - 0.01).segment, Segment::kApproachDA);
}

// p̂ at A on the task with Eq. 23 as printed (the library default), against
// the paper's (2.8, 0.15, 0.19), with and without free-motion laps and the
// bus delay. Measured and printed; the task must still be completed.
TEST(SurfaceFinishingController, PrintedEq23EstimatesAtAWithAndWithoutLapsAndDelay) {
  for (const int laps : {0, 3}) {
    for (const bool delay : {true, false}) {
      ControllerConfig cfg = testing::cell_md_config();
      cfg.free_motion.Gamma_is_rate = false;
      cfg.free_motion_laps = laps;
      const TaskRun run = run_task(cfg, 0.0, cfg.laps_duration_s() + 13.0, 0.004, delay);
      std::printf("[ measured ] Eq. 23 as printed, %d laps, %s: p_hat at A (%.3f, %.3f, %.3f), peak f_n %.1f N, "
                  "contact losses %d\n",
                  laps, delay ? "one period delay" : "no delay", run.beta_hat_at_A(0), run.beta_hat_at_A(1),
                  run.beta_hat_at_A(2), run.peak_f_n, run.contact_losses);
      EXPECT_LT((run.final_x - Vector2(0.20, 0.35)).norm(), 2e-3);
    }
  }
}

// The first constrained cycle after an impact of 10 N measured: its e_fn =
// f_n − f_nd of the constrained law, with f_nd = 45 N.
double first_constrained_e_fn(ControllerConfig cfg) {
  SurfaceFinishingController ctl(cfg);
  Measurement m;
  m.q_rad = ctl.home_joint_position_rad();
  for (int k = 0; k < 2000; ++k) {
    m.t_s = 0.004 * k;
    m.f_n_n = k < 100 ? 0.0 : 10.0;  // the impact at 0.4 s, tool at rest
    const Output o = ctl.step(m);
    if (o.phase == Phase::kConstrained) return o.e_fn_n;
  }
  ADD_FAILURE() << "never constrained";
  return 0.0;
}

// Direct switching, the paper's baseline, steps to f_nd; transition control
// ramps from the measured f_n (0.3 s); either can be set.
TEST(SurfaceFinishingController, DirectSwitchingStepsToTheDesiredForceAndTransitionControlRamps) {
  ControllerConfig direct;
  direct.supervisor.strategy = SwitchingStrategy::kDirectSwitch;
  EXPECT_DOUBLE_EQ(direct.f_nd_ramp_s_for_strategy(), 0.0);
  EXPECT_NEAR(first_constrained_e_fn(direct), 10.0 - 45.0, 1e-12);
  ControllerConfig transition;
  EXPECT_DOUBLE_EQ(transition.f_nd_ramp_s_for_strategy(), 0.3);
  // At rest when the force rises: straight to constrained, at the ramp's start.
  EXPECT_NEAR(first_constrained_e_fn(transition), 0.0, 1e-12);
  direct.f_nd_ramp_s = 0.3;
  EXPECT_NEAR(first_constrained_e_fn(direct), 0.0, 1e-12);
  transition.f_nd_ramp_s = 0.0;
  EXPECT_NEAR(first_constrained_e_fn(transition), 10.0 - 45.0, 1e-12);
}

TEST(SurfaceFinishingController, FullTaskAlsoWorksAtOneMillisecondPeriod) {
  const TaskRun run = run_task(testing::cell_md_config(), 0.0, 13.0, 0.001);
  ASSERT_EQ(run.events.size(), 2u);
  EXPECT_EQ(run.events[0].to, Phase::kConstrained);
  EXPECT_EQ(run.events[1].kind, SwitchCause::kReachedB);
  EXPECT_EQ(run.contact_losses, 0);
  EXPECT_LT(run.peak_f_n, 1.5 * 45.0);
  EXPECT_LT((run.final_x - Vector2(0.20, 0.35)).norm(), 2e-3);
  std::printf("[ measured ] 1 ms period, zeta 0: peak f_n %.1f N, settled at %.3f s\n", run.peak_f_n,
              run.events[1].t_s);
}

TEST(SurfaceFinishingController, SurfaceCloserThanExpectedIsFoundAndFollowed) {
  for (const double zeta : {0.0025, 0.005}) {
    for (const auto strategy : {SwitchingStrategy::kTransitionControl, SwitchingStrategy::kDirectSwitch}) {
      ControllerConfig cfg = testing::cell_md_config();
      cfg.supervisor.strategy = strategy;
      const TaskRun run = run_task(cfg, zeta);
      ASSERT_GE(run.events.size(), 2u);
      // The constraint is relocated to where the tool really met the part.
      EXPECT_NEAR(run.surface_offset_m, zeta, 3e-4);
      EXPECT_EQ(run.events.back().to, Phase::kFree);
      EXPECT_EQ(run.events.back().kind, SwitchCause::kReachedB);
      EXPECT_LT(run.peak_f_n, 200.0);
      EXPECT_LT((run.final_x - Vector2(0.20, 0.35)).norm(), 2e-3);
      std::printf("[ measured ] zeta %.1f mm %s: first switch %.3f s (%s), surface found at %.2f mm, "
                  "peak f_n %.1f N, contact losses %d\n",
                  1e3 * zeta, strategy == SwitchingStrategy::kDirectSwitch ? "direct switch" : "transition",
                  run.events[0].t_s, to_string(run.events[0].kind), 1e3 * run.surface_offset_m,
                  run.peak_f_n, run.contact_losses);
    }
  }
}

// A faster approach (D 10 cm below the surface, D→A in 1 s) so that the part
// sitting ζ closer is really hit: the first impact above 5 N triggers the
// switch before A, the task is completed with both strategies.
TEST(SurfaceFinishingController, FastApproachImpactIsDetectedBeforeA) {
  for (const auto strategy : {SwitchingStrategy::kTransitionControl, SwitchingStrategy::kDirectSwitch}) {
    ControllerConfig cfg = testing::cell_md_config();
    cfg.trajectory.standoff_D_m = 0.10;
    cfg.trajectory.t_CD_s = 5.0;
    cfg.trajectory.t_DA_s = 1.0;
    cfg.supervisor.strategy = strategy;
    const TaskRun run = run_task(cfg, 0.005);
    ASSERT_GE(run.events.size(), 2u);
    EXPECT_EQ(run.events[0].kind, SwitchCause::kFirstImpact);
    EXPECT_LT(run.events[0].t_s, 6.0);
    EXPECT_NEAR(run.surface_offset_m, 0.005, 3e-4);
    EXPECT_EQ(run.events.back().kind, SwitchCause::kReachedB);
    EXPECT_LT(run.peak_f_n, 200.0);
    EXPECT_LT((run.final_x - Vector2(0.20, 0.35)).norm(), 2e-3);
    std::printf("[ measured ] fast approach, zeta 5 mm, %s: impact %.3f s, peak f_n %.1f N, contact losses %d\n",
                strategy == SwitchingStrategy::kDirectSwitch ? "direct switch" : "transition",
                run.events[0].t_s, run.peak_f_n, run.contact_losses);
  }
}

TEST(SurfaceFinishingController, ConstraintIsRelocatedToTheFirstContact) {
  ControllerConfig cfg = testing::cell_md_config();
  SurfaceFinishingController ctl(cfg);
  Measurement m;
  m.t_s = 5.0;
  ASSERT_TRUE(ctl.trajectory().kinematics().inverse({-0.3, 0.546}, Elbow::kPositive, m.q_rad));
  m.f_n_n = 20.0;
  const Output o = ctl.step(m);
  ASSERT_TRUE(o.event);
  EXPECT_EQ(o.event->kind, SwitchCause::kFirstImpact);
  EXPECT_NEAR(o.surface_offset_m, 0.004, 1e-12);
  EXPECT_NEAR(o.x_d_m(1), 0.546, 1e-12);  // desired projected onto the relocated surface
  EXPECT_NEAR(o.xdot_d_m_s(1), 0.0, 1e-15);
}

TEST(SurfaceFinishingController, AtRestOffThePartTheTransitionReferenceSeeksItAtTheApproachSpeed) {
  ControllerConfig cfg = testing::cell_md_config();
  cfg.supervisor.normal_velocity_filter_s = 0.0;
  SurfaceFinishingController ctl(cfg);
  Measurement m;
  m.t_s = 5.0;
  ASSERT_TRUE(ctl.trajectory().kinematics().inverse({-0.3, 0.546}, Elbow::kPositive, m.q_rad));
  m.f_n_n = 20.0;
  Output o = ctl.step(m);  // first impact at y = 0.546: transition
  ASSERT_EQ(o.phase, Phase::kTransition);
  EXPECT_NEAR(o.x_d_m(1), 0.546, 1e-12);  // in contact: the reference stays on the surface
  // Bounced off, at rest: f_n 0. The reference goes into the part (+y, −n)
  // by v·T per cycle.
  m.f_n_n = 0.0;
  const double step_m = cfg.transition_approach_speed_m_s * m.period_s;
  for (int k = 1; k <= 10; ++k) {
    m.t_s += m.period_s;
    o = ctl.step(m);
    ASSERT_EQ(o.phase, Phase::kTransition);
    EXPECT_NEAR(o.x_d_m(1), 0.546 + k * step_m, 1e-12) << k;
  }
  // Touching again (f_n above supervisor.contact_force_n): the reference stays.
  m.f_n_n = 1.5;
  const double held = o.x_d_m(1);
  for (int k = 0; k < 5; ++k) {
    m.t_s += m.period_s;
    o = ctl.step(m);
    EXPECT_NEAR(o.x_d_m(1), held, 1e-12);
  }
}

TEST(SurfaceFinishingController, WithoutTheApproachSpeedTheTransitionReferenceIsThePapers) {
  ControllerConfig cfg = testing::cell_md_config();
  cfg.supervisor.normal_velocity_filter_s = 0.0;
  cfg.transition_approach_speed_m_s = 0.0;
  SurfaceFinishingController ctl(cfg);
  Measurement m;
  m.t_s = 5.0;
  ASSERT_TRUE(ctl.trajectory().kinematics().inverse({-0.3, 0.546}, Elbow::kPositive, m.q_rad));
  m.f_n_n = 20.0;
  ctl.step(m);
  m.f_n_n = 0.0;
  Output o;
  for (int k = 0; k < 10; ++k) {
    m.t_s += m.period_s;
    o = ctl.step(m);
  }
  EXPECT_EQ(o.phase, Phase::kTransition);
  EXPECT_NEAR(o.x_d_m(1), 0.546, 1e-12);
}

TEST(SurfaceFinishingController, InvalidMeasurementGivesZeroTorqueAndAStatus) {
  SurfaceFinishingController ctl(testing::cell_md_config());
  Measurement m;
  m.q_rad = ctl.home_joint_position_rad();
  m.qdot_rad_s(1) = NAN;
  const Output o = ctl.step(m);
  EXPECT_EQ(o.status, StepStatus::kInvalidMeasurement);
  EXPECT_EQ(o.tau_nm, Vector2::Zero());
  m.qdot_rad_s(1) = 0.0;
  m.period_s = 0.0;
  EXPECT_EQ(ctl.step(m).status, StepStatus::kInvalidMeasurement);
}

TEST(SurfaceFinishingController, TorqueIsClampedToTheDriveLimits) {
  SurfaceFinishingController ctl(testing::cell_md_config());
  Measurement m;
  m.q_rad = ctl.home_joint_position_rad() + Vector2(0.5, -0.8);  // far from q_d
  const Output o = ctl.step(m);
  EXPECT_TRUE(o.tau_saturated);
  EXPECT_LE(std::fabs(o.tau_nm(0)), 245.0);
  EXPECT_LE(std::fabs(o.tau_nm(1)), 40.0);
}

TEST(SurfaceFinishingController, BadConfigThrowsNamingTheValue) {
  ControllerConfig cfg;
  cfg.torque_limit_nm(1) = -40.0;
  try {
    SurfaceFinishingController ctl(cfg);
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("torque_limit_nm[1]"), std::string::npos) << e.what();
  }
  ControllerConfig cfg2;
  cfg2.tangent_sign = 0.5;
  EXPECT_THROW(SurfaceFinishingController{cfg2}, ConfigError);
}

TEST(SurfaceFinishingController, ResetRestartsTheTask) {
  ControllerConfig cfg = testing::cell_md_config();
  SurfaceFinishingController ctl(cfg);
  Measurement m;
  m.t_s = 5.0;
  m.q_rad = ctl.home_joint_position_rad();
  m.qdot_rad_s = Vector2(0.3, 0.2);
  m.f_n_n = 20.0;
  ctl.step(m);
  ASSERT_EQ(ctl.phase(), Phase::kTransition);
  ctl.reset();
  EXPECT_EQ(ctl.phase(), Phase::kFree);
  EXPECT_EQ(ctl.beta_hat(), Vector3(1.0, 0.1, 0.1));
  EXPECT_EQ(ctl.supervisor().event_count(), 0u);
  EXPECT_NEAR(ctl.constraint().offset_from_nominal_m(), 0.0, 0.0);
}

}  // namespace
}  // namespace hil::control
