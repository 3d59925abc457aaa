// control/elastic_impedance_law.hpp: I.C. and I.C.R.M. (Barasuol et al.)
// against an in-test elastic-joint arm (elastic_arm_sim.hpp), 0.5 ms period
// (docs/elastic.md), the torque of sample k applied over the next period
// (one period of transport delay).
#include "control/elastic_impedance_law.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include "control/control_error.hpp"
#include "elastic_arm_sim.hpp"

namespace hil::control {
namespace {

using testing::ElasticArmSim;

constexpr double kPeriod = 0.0005;

struct LawRun {
  std::vector<double> t;
  std::vector<CellCommand> cmds;
  std::vector<Vector2> tip_error;  ///< x_d − x of the true tip [m]
};

int signal_index(const ElasticImpedanceLaw& law, const char* name) {
  const auto s = law.signals();
  for (std::size_t i = 0; i < s.size(); ++i)
    if (std::strcmp(s[i].name, name) == 0) return static_cast<int>(i);
  ADD_FAILURE() << "no signal " << name;
  return 0;
}

LawRun run(ElasticImpedanceLaw& law, ElasticArmSim& sim, double duration_s, bool load_side = true,
           double period_s = kPeriod) {
  LawRun r;
  Vector2 applied = Vector2::Zero();
  const int cycles = static_cast<int>(std::lround(duration_s / period_s));
  const int xd = signal_index(law, "xd_m"), yd = signal_index(law, "yd_m");
  for (int k = 0; k < cycles; ++k) {
    const CellCommand c = law.step(sim.measure(k * period_s, period_s, load_side));
    if (k == 0) applied = Vector2(c.torque_nm[0], c.torque_nm[1]);  // held before the start
    sim.integrate(applied, period_s);
    applied = Vector2(c.torque_nm[0], c.torque_nm[1]);
    r.t.push_back(k * period_s);
    r.cmds.push_back(c);
    r.tip_error.push_back(Vector2(c.signals[xd], c.signals[yd]) - sim.tip());
  }
  return r;
}

ElasticImpedanceLawConfig config(ElasticLawMode mode) {
  ElasticImpedanceLawConfig c;
  c.mode = mode;
  c.path_start_m = Vector2(0.25, 0.20);
  c.path_end_m = Vector2(0.40, 0.15);
  c.cruise_speed_m_s = 0.05;
  c.ramp_s = 0.5;
  c.settle_s = 0.3;
  c.hold_s = 1.0;
  return c;
}

// The plant differs from the controller's model in its inertias (links,
// tool, rotors 5 % heavier): nothing that loads the springs at rest, so a
// static error is the elasticity's (a stiffness or mass error is another
// static error, StiffnessErrorLeavesAStaticErrorToIC).
ElasticArmParams truth() {
  ElasticArmParams p;
  p.I1_kgm2 *= 1.05;
  p.I2_kgm2 *= 1.05;
  p.tool_inertia_kgm2 *= 1.05;
  p.rotor_inertia_kgm2 *= 1.05;
  return p;
}

ElasticArmSim start_sim(const ElasticImpedanceLaw& law, const ElasticArmParams& p) {
  ElasticArmSim sim(p);
  Vector2 q;
  EXPECT_TRUE(sim.model().kinematics().inverse(law.config().path_start_m, Elbow::kPositive, q));
  sim.rest_at(q);
  return sim;
}

/// Mean |x_d − x| of the true tip over the last `window_s` of the run.
double static_error(const LawRun& r, double window_s) {
  double sum = 0.0;
  int n = 0;
  for (std::size_t k = 0; k < r.t.size(); ++k)
    if (r.t[k] > r.t.back() - window_s) sum += r.tip_error[k].norm(), ++n;
  return sum / n;
}

double max_error(const LawRun& r, double from_s, double to_s) {
  double worst = 0.0;
  for (std::size_t k = 0; k < r.t.size(); ++k)
    if (r.t[k] >= from_s && r.t[k] <= to_s) worst = std::max(worst, r.tip_error[k].norm());
  return worst;
}

/// 2 % settling time of z̃_j [s]: the time after which |z̃_j| stays within 2 % of |z̃_j(0)|.
std::array<double, 2> rotor_settling_s(double period_s, bool predict_delay = false) {
  // Plant = model; the rotors start 1 mrad behind their equilibrium, so
  // z̃(0) ≈ 1e-3 rad (z̃̇(0) = ż_d(0): the links feel the 100 N·m at once).
  ElasticImpedanceLawConfig c = config(ElasticLawMode::kElastic);
  c.predict_delay = predict_delay;
  ElasticImpedanceLaw law(c);
  ElasticArmSim sim = start_sim(law, ElasticArmParams{});
  sim.q2 -= Vector2(1e-3, 1e-3);
  const LawRun r = run(law, sim, 0.2, true, period_s);
  const int zt[2] = {signal_index(law, "zt1_rad"), signal_index(law, "zt2_rad")};
  std::array<double, 2> settled{};
  for (int j = 0; j < 2; ++j) {
    const double z0 = std::abs(r.cmds[0].signals[zt[j]]);
    EXPECT_GT(z0, 0.9e-3);
    for (std::size_t k = 0; k < r.t.size(); ++k)
      if (!(std::abs(r.cmds[k].signals[zt[j]]) <= 0.02 * z0)) settled[j] = r.t[k] + period_s;
    std::printf("T = %.2f ms%s, joint %d: z~(0) = %.3e rad, 2 %% settling time %.1f ms\n", 1e3 * period_s,
                predict_delay ? " (predicted)" : "", j + 1, z0, 1e3 * settled[j]);
  }
  return settled;
}

TEST(ElasticImpedanceLaw, RotorErrorSettlesLikeTheCriticallyDampedLoop) {
  // s² + 400 s + 40000 (Eq. 16): double pole at −200 1/s; from (z̃, 0) the 2 %
  // time is 5.83/200 = 29.2 ms ("t_r = 4/(ζω_n) = 20 ms" is the envelope's).
  for (double t : rotor_settling_s(kPeriod)) {
    EXPECT_GT(t, 0.028);
    EXPECT_LT(t, 0.036);
  }
}

TEST(ElasticImpedanceLaw, AtOneMillisecondTheDelayedRotorLoopSettlesSlower) {
  // Why 0.5 ms (docs/elastic.md): with a period of transport delay, 1 ms
  // leaves joint 2 a slow tail.
  const auto t = rotor_settling_s(0.001);
  EXPECT_GT(std::max(t[0], t[1]), 0.045);
}

TEST(ElasticImpedanceLaw, PredictingTheDelayAtOneMillisecondSettlesLikeTheUndelayedLoop) {
  // The state carried one period ahead under the command in force (plant =
  // model here): the delayed 1 ms loop settles as Eq. 16 says (29.2 ms for
  // the 2 % band), not with the slow tail the unpredicted delay leaves (> 45 ms).
  for (double t : rotor_settling_s(0.001, true)) EXPECT_LT(t, 0.036);
}

TEST(ElasticImpedanceLaw, TheRotorGainsAsPrintedDiverge) {
  ElasticImpedanceLawConfig c = config(ElasticLawMode::kElastic);
  c.rotor.k_d_1_s = Vector2(40000.0, 40000.0);  // Table 4 as printed: K_D T = 20, far above 2
  c.rotor.k_p_1_s2 = Vector2(400.0, 400.0);
  ElasticImpedanceLaw law(c);
  ElasticArmSim sim = start_sim(law, ElasticArmParams{});
  sim.q2 -= Vector2(1e-3, 1e-3);
  const LawRun r = run(law, sim, 0.03);
  const int zt = signal_index(law, "zt1_rad");
  const double last = r.cmds.back().signals[zt];
  EXPECT_TRUE(!std::isfinite(last) || std::abs(last) > 1.0 || r.cmds.back().status != LawStatus::kOk) << last;
}

TEST(ElasticImpedanceLaw, ICTracksTheSmoothLineAndRemovesTheStaticError) {
  ElasticImpedanceLaw law(config(ElasticLawMode::kElastic));
  ElasticArmSim sim = start_sim(law, truth());
  const LawRun r = run(law, sim, law.task_duration_s());
  for (const auto& c : r.cmds) ASSERT_EQ(c.status, LawStatus::kOk);
  const double moving = max_error(r, 0.3, 0.3 + law.trajectory().duration_s());
  const double stat = static_error(r, 0.3);
  std::printf("I.C.: max tracking error %.3f mm, static error %.2e mm\n", 1e3 * moving, 1e3 * stat);
  EXPECT_LT(moving, 0.1e-3);
  EXPECT_LT(stat, 0.01e-3);
}

TEST(ElasticImpedanceLaw, ICRMLeavesTheSpringsDeflectionAsAStaticError) {
  ElasticImpedanceLaw ic(config(ElasticLawMode::kElastic)), icrm(config(ElasticLawMode::kRigidModel));
  ElasticArmSim a = start_sim(ic, truth()), b = start_sim(icrm, truth());
  const LawRun ra = run(ic, a, ic.task_duration_s()), rb = run(icrm, b, icrm.task_duration_s(), false);
  for (const auto& c : rb.cmds) ASSERT_EQ(c.status, LawStatus::kOk);
  const double e_ic = static_error(ra, 0.3), e_icrm = static_error(rb, 0.3);
  // I.C.R.M. puts the motors where the links should be: the tip sags by J_A K⁻¹ g1.
  const Vector2 q = b.q1;
  const Vector2 sag = b.model().kinematics().jacobian(q) * b.model().gravity(q).cwiseQuotient(b.model().params().stiffness_nm_rad);
  std::printf("static error: I.C. %.2e mm, I.C.R.M. %.4f mm (J K^-1 g = %.4f mm); I.C.R.M. max tracking error %.3f mm\n",
              1e3 * e_ic, 1e3 * e_icrm, 1e3 * sag.norm(), 1e3 * max_error(rb, 0.3, 0.3 + icrm.trajectory().duration_s()));
  EXPECT_GT(e_icrm, 5.0 * e_ic);
  EXPECT_NEAR(e_icrm, sag.norm(), 0.3 * sag.norm());
}

TEST(ElasticImpedanceLaw, ICRMsStaticErrorGrowsWithTheReach) {
  // The paper (Sec. 6): the elastic error "increases directly with the
  // distance between the end-effector and its base".
  double err[2];
  const Vector2 ends[2] = {Vector2(0.22, 0.10), Vector2(0.44, 0.10)};
  for (int i = 0; i < 2; ++i) {
    ElasticImpedanceLawConfig c = config(ElasticLawMode::kRigidModel);
    c.path_end_m = ends[i];
    ElasticImpedanceLaw law(c);
    ElasticArmSim sim = start_sim(law, truth());
    err[i] = static_error(run(law, sim, law.task_duration_s(), false), 0.3);
    std::printf("I.C.R.M. static error at (%.2f, %.2f) m (%.3f m from the base): %.4f mm\n", ends[i][0], ends[i][1],
                ends[i].norm(), 1e3 * err[i]);
  }
  EXPECT_GT(err[1], 2.0 * err[0]);
}

TEST(ElasticImpedanceLaw, PressingOnAFloorTheImpedanceHoldsKmXTildeEqualsH) {
  // Static Eq. 12: K_m x̃ = h, h = −f the force the tool exerts. A floor
  // (k = 1e5 N/m) 2 mm above the line's end: the tip stops on it with
  // d = 2 mm · K_m/(K_m + k) and presses f_y = k d = 33.3 N with I.C.;
  // I.C.R.M. presses harder by its sag. The sensor is mounted at 0.4 rad.
  for (ElasticLawMode mode : {ElasticLawMode::kElastic, ElasticLawMode::kRigidModel}) {
    ElasticImpedanceLawConfig c = config(mode);
    c.sensor_mount_angle_rad = 0.4;
    ElasticImpedanceLaw law(c);
    ElasticArmSim sim = start_sim(law, truth());
    sim.floor = true;
    sim.floor_y_m = c.path_end_m[1] + 0.002;
    sim.sensor_mount_angle_rad = 0.4;
    const LawRun r = run(law, sim, law.task_duration_s(), mode == ElasticLawMode::kElastic);
    for (const auto& cmd : r.cmds) ASSERT_EQ(cmd.status, LawStatus::kOk);
    const double k = sim.floor_k_n_m, k_m = c.impedance.k_m_n_m[1];
    const double f_expected = k * 0.002 * k_m / (k_m + k);
    const double f_y = r.cmds.back().signals[signal_index(law, "f_y_n")];
    const double e_y = r.cmds.back().signals[signal_index(law, "e_y_m")];
    std::printf("%s on the floor: f_y = %.2f N (expected %.2f N), x~_y = %.4f mm (h/K_m = %.4f mm)\n",
                mode == ElasticLawMode::kElastic ? "I.C." : "I.C.R.M.", f_y, f_expected, 1e3 * e_y, -1e3 * f_y / k_m);
    EXPECT_NEAR(r.cmds.back().signals[signal_index(law, "f_x_n")], 0.0, 0.05);
    if (mode == ElasticLawMode::kElastic) {
      EXPECT_NEAR(f_y, f_expected, 0.05);
      EXPECT_NEAR(e_y, -f_y / k_m, 2e-6);
    } else {  // the springs' sag (~0.3 mm down here) presses it deeper: ~ +4.6 N
      EXPECT_GT(f_y, f_expected + 2.0);
      EXPECT_LT(f_y, f_expected + 8.0);
    }
  }
}

TEST(ElasticImpedanceLaw, StiffnessErrorLeavesAStaticErrorToIC) {
  // The paper's caveat (Sec. 6): I.C. compensates K with its model of K. The
  // springs 3 % stiffer than modelled: z_d's torque is delivered 3 % too
  // strong, and the jet's q̈1 (Eq. 1 at the measured z) sees a model
  // acceleration at rest, which biases ż_d and so z̃ (K_D/K_P ż_d).
  ElasticArmParams p = truth();
  p.stiffness_nm_rad *= 1.03;
  ElasticImpedanceLaw law(config(ElasticLawMode::kElastic));
  ElasticArmSim sim = start_sim(law, p);
  const LawRun r = run(law, sim, law.task_duration_s());
  for (const auto& c : r.cmds) ASSERT_EQ(c.status, LawStatus::kOk);
  const double stat = static_error(r, 0.3);
  std::printf("I.C. with K 3 %% off: static error %.4f mm\n", 1e3 * stat);
  EXPECT_GT(stat, 0.2e-3);
  EXPECT_LT(stat, 1.5e-3);
}

TEST(ElasticImpedanceLaw, TheJetDerivativeIsTheRateOfTheLoggedDesiredDeflection) {
  // Plant = model: ż_d from the jet equals the time derivative of z_d along
  // the run. (z̈_d is not compared so: it carries q⃛1 = B⁻¹K ż + ..., the
  // springs' fast motion, which a 1 ms difference does not resolve.)
  ElasticImpedanceLaw law(config(ElasticLawMode::kElastic));
  ElasticArmSim sim = start_sim(law, ElasticArmParams{});
  const LawRun r = run(law, sim, 1.2);
  for (const char* j : {"1", "2"}) {
    const int zd = signal_index(law, (std::string("zd") + j + "_rad").c_str());
    const int zdd = signal_index(law, (std::string("zdot_d") + j + "_rad_s").c_str());
    double worst = 0.0, scale = 0.0;
    for (std::size_t k = 350; k + 1 < r.t.size(); ++k) {  // moving
      const double fd = (r.cmds[k + 1].signals[zd] - r.cmds[k - 1].signals[zd]) / (2.0 * kPeriod);
      worst = std::max(worst, std::abs(fd - r.cmds[k].signals[zdd]));
      scale = std::max(scale, std::abs(r.cmds[k].signals[zdd]));
    }
    EXPECT_GT(scale, 1e-5) << "joint " << j;
    EXPECT_LT(worst, 1e-3 * scale) << "joint " << j << ", scale " << scale;
  }
}

TEST(ElasticImpedanceLaw, ICNeedsTheLoadSideEncoders) {
  ElasticImpedanceLaw law(config(ElasticLawMode::kElastic));
  ElasticArmSim sim = start_sim(law, ElasticArmParams{});
  const CellMeasurement m = sim.measure(0.0, kPeriod, false);
  EXPECT_EQ(law.step(m).status, LawStatus::kInvalidMeasurement);
  EXPECT_NE(law.check_start(m).find("load-side"), std::string::npos);
  EXPECT_EQ(law.check_start(sim.measure(0.0, kPeriod, true)), "");
  ElasticImpedanceLaw rigid(config(ElasticLawMode::kRigidModel));
  EXPECT_EQ(rigid.step(m).status, LawStatus::kOk);
}

TEST(ElasticImpedanceLaw, HoldKeepsTheArmWhereItWas) {
  ElasticImpedanceLaw law(config(ElasticLawMode::kElastic));
  ElasticArmSim sim = start_sim(law, truth());
  const Vector2 x0 = sim.tip();
  double torque[2];
  for (int k = 0; k < 500; ++k) {
    law.hold(sim.measure(-1.0 + k * kPeriod, kPeriod), torque);
    sim.integrate(Vector2(torque[0], torque[1]), kPeriod);
  }
  EXPECT_LT((sim.tip() - x0).norm(), 0.2e-3);
  EXPECT_LT(sim.q1d.norm(), 1e-3);
}

TEST(ElasticImpedanceLaw, RejectsAPathOutOfReach) {
  ElasticImpedanceLawConfig c = config(ElasticLawMode::kElastic);
  c.path_end_m = Vector2(0.60, 0.0);
  try {
    ElasticImpedanceLaw law(c);
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("path"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace hil::control
