// Contact with the workpiece: static press, restitution (Fig. 1 of Pagilla &
// Yu), and the impact peak against the 1-DOF calibration model.
#include <cmath>
#include <string>

#include <gtest/gtest.h>

#include "plant/cell.hpp"
#include "plant/impact_calibration.hpp"
#include "plant/plant_error.hpp"
#include "cell_test_support.hpp"

namespace hil::plant {
namespace {

using testing::quiet_config;
using testing::torque_for_tool_force;

// Presses with a constant tool force and a little joint damping (a stand-in
// for a controller) until the contact has settled.
void press(Cell& cell, double force_n, double seconds) {
  const int periods = static_cast<int>(seconds / 0.004);
  for (int k = 0; k < periods; ++k) {
    auto tau = torque_for_tool_force(cell, 0.0, force_n);  // along +y = −n: into the surface
    const auto qd = cell.robot().joint_velocities();
    tau[0] -= 2.0 * qd[0];
    tau[1] -= 1.0 * qd[1];
    cell.set_torque_commands(tau);
    cell.advance_period();
  }
}

class StaticPress : public ::testing::TestWithParam<const char*> {};

TEST_P(StaticPress, SettlesWhereForceIsStiffnessTimesPenetration) {
  PlantConfig c = quiet_config(0.0, 0.0);
  c.workpiece.rigidity = std::string(GetParam()) == "high" ? Rigidity::kHigh : Rigidity::kNormal;
  c.workpiece.friction_mu = 0.0;
  Cell cell(c);
  press(cell, 45.0, 0.5);
  const double k = c.contact_law().stiffness_n_per_m;  // workpiece and tool in series
  const double f = cell.normal_contact_force_n();
  const double x = cell.penetration_m();
  EXPECT_NEAR(f, 45.0, 0.45) << "1 % of the pressing force";
  EXPECT_NEAR(k * x, f, 0.01 * f) << "penetration " << x << " m, k " << k << " N/m";
  EXPECT_EQ(cell.contact_law().phase(), ContactPhase::kSettled);
  // The truth splits the penetration into the workpiece's and the tool's share.
  const TruthSample t = cell.truth_now();
  EXPECT_NEAR(t.surface_penetration_m + t.tool_deflection_m, x, 0.01 * x);
}

INSTANTIATE_TEST_SUITE_P(Rigidity, StaticPress, ::testing::Values("normal", "high"));

struct ImpactCase {
  double v_in_m_s;
  bool high;
};

/// Test name of a case, e.g. "v_0p0118_m_s_high" (gtest would print the
/// struct's bytes, padding included, which differ from build to build).
std::string impact_case_name(const ::testing::TestParamInfo<ImpactCase>& info) {
  std::string v = std::to_string(info.param.v_in_m_s);
  for (char& ch : v)
    if (ch == '.') ch = 'p';
  return "v_" + v + "_m_s_" + (info.param.high ? "high" : "normal");
}

class Restitution : public ::testing::TestWithParam<ImpactCase> {};

// A free arm (no torque) thrown at the surface: the rebound speed after
// separation is the Fig. 1 value e (v− − δ_nv), and zero below δ_nv.
TEST_P(Restitution, ReboundSpeedFollowsFig1) {
  const auto [v_in, high] = GetParam();
  PlantConfig c = quiet_config(-0.25, 0.0002, v_in);
  c.workpiece.rigidity = high ? Rigidity::kHigh : Rigidity::kNormal;
  c.workpiece.friction_mu = 0.0;
  Cell cell(c);
  const RestitutionLaw law = c.contact_law().restitution;
  double v_out = 0.0, v_touch = 0.0;
  bool touched = false, left = false;
  for (int i = 0; i < 20000 && !left; ++i) {  // up to 2 s in steps
    cell.advance_steps(1);
    const auto ph = cell.contact_law().phase();
    if (!touched && cell.contact_law().episodes() > 0) {
      touched = true;
      v_touch = cell.contact_law().impact_speed_m_s();
    }
    if (touched && ph == ContactPhase::kFree) {  // an impact may start and end inside one step
      left = true;
      v_out = -cell.robot().tool_state().v_WT_W.y();  // moving away along n
    }
  }
  ASSERT_TRUE(touched);
  EXPECT_NEAR(v_touch, v_in, 0.01 * v_in);
  // Fig. 1 with the defaults written out (e = 0.6, δ_nv = 0.003 m/s, docs/plant.md),
  // not taken from RestitutionLaw, so a law that drops δ_nv fails here.
  ASSERT_EQ(law.coefficient, 0.6);
  ASSERT_EQ(law.threshold_m_s, 0.003);
  const double expected = v_touch <= 0.003 ? 0.0 : 0.6 * (v_touch - 0.003);
  if (expected == 0.0) {
    // No rebound: the tool stays (within 1 % of the impact speed) on the surface.
    if (left) {
      EXPECT_LT(v_out, 0.01 * v_in);
    }
    EXPECT_LT(std::abs(cell.robot().tool_state().v_WT_W.y()), 0.01 * v_in);
  } else {
    ASSERT_TRUE(left);
    EXPECT_NEAR(v_out, expected, 0.03 * expected + 0.002 * v_in)
        << "v− " << v_touch << " m/s, k_u/k " << cell.contact_law().unloading_ratio();
  }
}

INSTANTIATE_TEST_SUITE_P(Speeds, Restitution,
                         ::testing::Values(ImpactCase{0.002, false}, ImpactCase{0.01, false},
                                           ImpactCase{0.05, false}, ImpactCase{0.2, false},
                                           ImpactCase{0.002, true}, ImpactCase{0.02, true},
                                           ImpactCase{0.1, true}),
                         impact_case_name);

// Fig. 1, v+ = 0 for v− <= δ_nv and e (v− − δ_nv) above: the expected
// speeds are worked out by hand from the formula.
TEST(RestitutionLaw, ReboundSpeedIsZeroUpToTheThresholdAndShiftedAbove) {
  const RestitutionLaw law{0.6, 0.003};
  EXPECT_EQ(law.rebound_speed(0.0), 0.0);
  EXPECT_EQ(law.rebound_speed(0.002), 0.0);
  EXPECT_EQ(law.rebound_speed(0.003), 0.0) << "v− = δ_nv is still no rebound";
  EXPECT_NEAR(law.rebound_speed(0.01), 0.0042, 1e-12);   // 0.6 · 0.007
  EXPECT_NEAR(law.rebound_speed(0.05), 0.0282, 1e-12);   // 0.6 · 0.047
  EXPECT_NEAR(law.rebound_speed(0.2), 0.1182, 1e-12);    // 0.6 · 0.197
  const RestitutionLaw other{0.5, 0.01};
  EXPECT_EQ(other.rebound_speed(0.0099), 0.0);
  EXPECT_NEAR(other.rebound_speed(0.03), 0.01, 1e-12);   // 0.5 · 0.02
  const RestitutionLaw plastic{0.0, 0.003};
  EXPECT_EQ(plastic.rebound_speed(1.0), 0.0);
}

TEST(RestitutionLaw, ValidateRejectsCoefficientOutsideUnitIntervalAndNegativeThreshold) {
  EXPECT_NO_THROW((RestitutionLaw{0.0, 0.0}.validate()));
  EXPECT_NO_THROW((RestitutionLaw{1.0, 0.0}.validate()));
  EXPECT_THROW((RestitutionLaw{1.01, 0.003}.validate()), PlantConfigError);
  EXPECT_THROW((RestitutionLaw{-0.01, 0.003}.validate()), PlantConfigError);
  EXPECT_THROW((RestitutionLaw{0.6, -1e-6}.validate()), PlantConfigError);
}

// The settled contact's damper is d_s = 2 ζ_s √(k m) (critical damping
// scaled by ζ_s). Walked into the settled phase (touch, turn back, push in
// again), the step's CFM = 1 / (θ h k + d_s) gives d_s back. By hand:
// k = 1e6 N/m, m = 2 kg, ζ_s = 0.2: d_s = 0.4 × √(2e6) = 565.685 N·s/m.
TEST(ContactLaw, TheSettledDamperIsTwiceZetaTimesRootOfStiffnessTimesMass) {
  ContactLawParams params;
  params.stiffness_n_per_m = 1e6;
  params.settled_damping_ratio = 0.2;
  params.theta = 1.0;
  ContactLaw law(params);
  const double m = 2.0, h = 1e-4;
  law.update(1e-4, 0.1, m, h);    // touch: loading
  law.update(2e-4, -0.01, m, h);  // turning back: unloading
  const SoftContact s = law.update(2e-4, 0.01, m, h);  // pushed in again: settled
  ASSERT_EQ(law.phase(), ContactPhase::kSettled);
  ASSERT_TRUE(s.active);
  EXPECT_NEAR(1.0 / s.cfm - 1.0 * h * 1e6, 565.685, 0.01);
}

TEST(ContactLaw, DiscreteReboundMatchesTheLawItWasSolvedFor) {
  ContactLawParams p;
  for (double v : {0.005, 0.02, 0.1}) {
    const double r = ContactLaw::find_unloading_ratio(p, 0.8, v, 1e-5);
    EXPECT_NEAR(ContactLaw::simulate_rebound(p, 0.8, v, r, 1e-5), p.restitution.rebound_speed(v),
                1e-6 * v);
  }
}

struct PeakSink : TruthSink {
  double peak = 0.0;
  void record(const TruthSample& t) noexcept override { peak = std::max(peak, t.contact_normal_force_n); }
};

// The ODE cell reproduces the 1-DOF impact the rigidity presets were
// calibrated on (pressing force only, no controller terms).
class ImpactPeak : public ::testing::TestWithParam<ImpactCase> {};

TEST_P(ImpactPeak, OdeCellMatchesOneDofModel) {
  const auto [v_in, high] = GetParam();
  PlantConfig c = quiet_config(-0.25, 0.0, v_in);  // touching, moving in at v_in
  c.workpiece.rigidity = high ? Rigidity::kHigh : Rigidity::kNormal;
  c.workpiece.friction_mu = 0.0;
  c.sim.truth_period_s = c.sim.step_s;  // the truth row's window max sees every sub-step
  c.devices.torque_time_constant_s = 0.0;  // the push acts at once, as in the model
  Cell cell(c);
  PeakSink sink;
  cell.set_truth_sink(&sink);
  for (int i = 0; i < 300; ++i) {  // 30 ms
    cell.set_torque_commands(torque_for_tool_force(cell, 0.0, 45.0));
    cell.advance_steps(1);
  }
  const double peak = sink.peak;
  ImpactScenario s;
  s.approach_speed_m_s = v_in;
  s.effective_mass_kg = cell.robot().tool_effective_mass_kg(cell.surface_normal_W());
  s.controller_stiffness_n_per_m = 0.0;
  s.controller_damping_n_s_per_m = 0.0;
  const double model = impact_peak_force(s, c.contact_law());
  EXPECT_NEAR(peak, model, 0.1 * model) << "v " << v_in << " m/s";
}

INSTANTIATE_TEST_SUITE_P(Speeds, ImpactPeak,
                         ::testing::Values(ImpactCase{0.0118, false}, ImpactCase{0.0173, false},
                                           ImpactCase{0.0118, true}, ImpactCase{0.0173, true}),
                         impact_case_name);

}  // namespace
}  // namespace hil::plant
