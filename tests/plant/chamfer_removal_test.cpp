// The grinding-energy removal (plant/removal_model.hpp): Q = |F_t| v_s / u,
// Q h per sub-step spread over the tool's footprint as a 45° chamfer
// (leg √(2A)), alone, in the profile and in the cell; the geometric mode
// as before.
#include <cmath>
#include <numbers>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "plant/cell.hpp"
#include "plant/material_profile.hpp"
#include "plant/plant_error.hpp"
#include "plant/removal_model.hpp"
#include "cell_test_support.hpp"

namespace hil::plant {
namespace {

TEST(GrindingEnergy, RemovalRateIsTangentialForceTimesSurfaceSpeedOverSpecificEnergy) {
  const GrindingEnergyParams g;  // Uddin & Nasu's wheel, Malkin's steel
  EXPECT_DOUBLE_EQ(g.wheel_diameter_m, 0.016);
  EXPECT_DOUBLE_EQ(g.wheel_speed_rpm, 30000.0);
  EXPECT_DOUBLE_EQ(g.specific_energy_j_per_m3, 4.0e10);
  // v_s = π · 0.016 m · 30000 / 60 s = 8π m/s = 25.133 m/s.
  EXPECT_NEAR(g.surface_speed_m_s(), 25.132741228718345, 1e-12);
  // 1 N: Q = 25.1327 / 4e10 = 6.2832e-10 m³/s; the sign of F_t does not matter.
  EXPECT_NEAR(g.removal_rate_m3_per_s(1.0), 6.283185307179586e-10, 1e-22);
  EXPECT_NEAR(g.removal_rate_m3_per_s(-1.0), 6.283185307179586e-10, 1e-22);
  GrindingEnergyParams h;
  h.wheel_diameter_m = 0.01;
  h.wheel_speed_rpm = 6000.0;  // v_s = π m/s
  h.specific_energy_j_per_m3 = 2.0e10;
  EXPECT_NEAR(h.removal_rate_m3_per_s(4.0), 4.0 * std::numbers::pi / 2.0e10, 1e-24);
  EXPECT_DOUBLE_EQ(h.removal_rate_m3_per_s(0.0), 0.0);
}

TEST(GrindingEnergy, ValidateNamesTheKey) {
  auto error_of = [](GrindingEnergyParams g) -> std::string {
    try {
      g.validate();
    } catch (const PlantConfigError& e) {
      return e.what();
    }
    return "";
  };
  EXPECT_EQ(error_of({}), "");
  EXPECT_NE(error_of({0.016, 30000.0, -4.0e10}).find("process.specific_energy_j_per_m3"), std::string::npos);
  EXPECT_NE(error_of({0.016, 0.0, 4.0e10}).find("process.wheel_speed_rpm"), std::string::npos);
  EXPECT_NE(error_of({0.0, 30000.0, 4.0e10}).find("process.wheel_diameter_m"), std::string::npos);
  EXPECT_NE(error_of({0.016, NAN, 4.0e10}).find("process.wheel_speed_rpm"), std::string::npos);
}

// 20 cells of 0.5 mm on s in [0, 0.01) m, no stock: centres 0.25, 0.75, ... mm.
MaterialProfile edge() { return MaterialProfile(0.0, 0.0005, std::vector<double>(20, 0.0), RemovalModel::kGrindingEnergy); }

TEST(ChamferProfile, VolumeIsSpreadOverTheFootprintAndTheLegIsSqrtTwoA) {
  MaterialProfile m = edge();
  // r = 1 mm at s = 5 mm: centres 4.25, 4.75, 5.25, 5.75 mm (cells 8..11) are
  // within 1 mm. V = 1e-9 m³ -> ΔA = 1e-9 / (4 · 5e-4) = 5e-7 m² each,
  // leg √(2 · 5e-7) = 1 mm.
  EXPECT_DOUBLE_EQ(m.grind_chamfer(0.005, 0.001, 1e-9), 1e-9);
  for (std::size_t i = 0; i < m.size(); ++i) {
    const bool under = i >= 8 && i <= 11;
    EXPECT_NEAR(m.chamfer_area_m2()[i], under ? 5e-7 : 0.0, 1e-22) << "cell " << i;
    EXPECT_NEAR(m.heights_m()[i], under ? -0.001 : 0.0, 1e-15) << "cell " << i << ": h0 − √(2A)";
    EXPECT_EQ(m.worked()[i], under) << "cell " << i;
    EXPECT_DOUBLE_EQ(m.initial_heights_m()[i], 0.0);
  }
  EXPECT_NEAR(m.removed_volume_m3(0.005), 1e-9, 1e-24) << "Σ A ds; the sheet thickness does not enter";
  EXPECT_NEAR(m.chamfer_leg_at(0.0051), 0.001, 1e-15);
  // Again: A = 1e-6 m², leg √(2e-6) = 1.41421 mm (the area, not the leg, adds up).
  m.grind_chamfer(0.005, 0.001, 1e-9);
  EXPECT_NEAR(m.chamfer_area_m2()[9], 1e-6, 1e-21);
  EXPECT_NEAR(m.heights_m()[9], -std::sqrt(2e-6), 1e-15);
  EXPECT_NEAR(m.removed_volume_m3(0.005), 2e-9, 1e-23);
  double sum = 0.0;
  for (double a : m.chamfer_area_m2()) sum += a * m.resolution_m();
  EXPECT_NEAR(sum, m.removed_volume_m3(0.005), 1e-24);
}

TEST(ChamferProfile, NoCentreUnderTheFootprintGivesTheNearestCellAndOffTheProfileNothing) {
  MaterialProfile m = edge();
  // r = 0.1 mm at s = 5.1 mm: the nearest centre (5.25 mm, cell 10) is 0.15 mm away.
  m.grind_chamfer(0.0051, 0.0001, 2e-10);
  EXPECT_NEAR(m.chamfer_area_m2()[10], 2e-10 / 5e-4, 1e-22);
  EXPECT_NEAR(m.heights_m()[10], -std::sqrt(2.0 * 4e-7), 1e-15);
  EXPECT_DOUBLE_EQ(m.chamfer_area_m2()[9], 0.0);
  EXPECT_DOUBLE_EQ(m.chamfer_area_m2()[11], 0.0);
  // Near the end the footprint holds fewer cells: s = 0.2 mm, r = 1 mm: centres 0.25, 0.75 mm.
  m.grind_chamfer(0.0002, 0.001, 1e-10);
  EXPECT_NEAR(m.chamfer_area_m2()[0], 1e-10 / (2 * 5e-4), 1e-22);
  EXPECT_NEAR(m.chamfer_area_m2()[1], 1e-10 / (2 * 5e-4), 1e-22);
  EXPECT_DOUBLE_EQ(m.chamfer_area_m2()[2], 0.0);
  const double before = m.removed_volume_m3(0.0);
  EXPECT_DOUBLE_EQ(m.grind_chamfer(0.0105, 0.001, 1e-9), 0.0) << "beyond the cells' end (10 mm)";
  EXPECT_DOUBLE_EQ(m.grind_chamfer(-0.0001, 0.001, 1e-9), 0.0) << "before their start";
  EXPECT_DOUBLE_EQ(m.removed_volume_m3(0.0), before);
  EXPECT_FALSE(m.covers(0.0105));
  EXPECT_TRUE(m.covers(0.0));
  EXPECT_TRUE(m.covers(0.01));
}

TEST(ChamferProfile, TheCsvCarriesTheRemovedAreaOnlyForTheChamfer) {
  MaterialProfile c = edge();
  c.grind_chamfer(0.005, 0.001, 1e-9);
  std::ostringstream chamfer;
  c.write_csv(chamfer, -0.00036, 0.005);
  const std::string text = chamfer.str();
  EXPECT_EQ(text.substr(0, text.find('\n')),
            "x_m,initial_height_m,final_height_m,target_height_m,worked,width_m,removed_area_m2");
  EXPECT_NE(text.find("0.00475,0,-0.001,-0.00036,1,0.005,5e-07\n"), std::string::npos) << text;
  const MaterialProfile g(0.0, 0.0005, std::vector<double>(2, 0.001));
  std::ostringstream geometric;
  g.write_csv(geometric, 0.0, 0.005);
  EXPECT_EQ(geometric.str(),
            "x_m,initial_height_m,final_height_m,target_height_m,worked,width_m\n"
            "0.00025,0.001,0.001,0,0,0.005\n0.00075,0.001,0.001,0,0,0.005\n");
}

TEST(ChamferProfile, TheGeometricRemovalIsUnchanged) {
  MaterialProfile m(0.0, 0.0005, std::vector<double>(200, 0.001));
  EXPECT_EQ(m.removal(), RemovalModel::kGeometric);
  const double a = m.cut(m.cell_centre_m(100), -0.0006, 0.01, true);  // the disc takes 0.4 mm under its centre
  EXPECT_GT(a, 0.0);
  EXPECT_NEAR(m.heights_m()[100], 0.0006, 1e-6);
  EXPECT_DOUBLE_EQ(m.removed_volume_m3(0.005), m.removed_area_m2() * 0.005) << "Σ (h0 − h) ds × thickness";
  for (double x : m.chamfer_area_m2()) EXPECT_DOUBLE_EQ(x, 0.0);
}

// The Pagilla cell's tool (r = 2 mm; quiet_config placed the 5 mm tip, so it
// starts 3 mm above the surface and is pressed down), no stock
// (allowance 0), the edge's cells on s in [−0.1, 0.1] m, removal by the
// grinding energy.
PlantConfig chamfer_config() {
  PlantConfig c = testing::quiet_config(-0.05, 0.0);
  c.tool.radius_m = 0.002;
  c.workpiece.friction_mu = 0.0;
  c.process.params.kind = ProcessKind::kGrinding;
  c.process.params.xi = 0.5;
  c.process.removal = RemovalModel::kGrindingEnergy;
  c.process.allowance_m = 0.0;
  c.process.allowance_x_start_m = -0.1;
  c.process.allowance_x_end_m = 0.1;
  return c;
}

TEST(ChamferCell, EverySubStepRemovesQTimesH) {
  const PlantConfig c = chamfer_config();
  Cell cell(c);
  ASSERT_EQ(cell.profile().size(), 400u) << "0.2 m of 0.5 mm cells, though allowance_m = 0";
  for (int k = 0; k < 250; ++k) testing::feed_period(cell, 10.0, 0.02);  // 1 s: settled, moving
  ASSERT_GT(cell.normal_contact_force_n(), 5.0);
  const GrindingEnergyParams& g = c.process.grinding_energy;
  const double h = c.sim.step_s;  // settled contact: one sub-step per step
  for (int k = 0; k < 50; ++k) {
    const double v0 = cell.removed_volume_m3();
    const double f_n_prev = cell.normal_contact_force_n();
    cell.advance_steps(1);
    const double f_t = cell.process_force_W().dot(cell.feed_direction_W());
    EXPECT_NEAR(f_t, -0.5 * f_n_prev, 1e-12) << "Eq. 17 on the bare edge, from the last step's f_n";
    const double q = std::abs(f_t) * g.surface_speed_m_s() / g.specific_energy_j_per_m3;
    EXPECT_NEAR(cell.removed_volume_m3() - v0, q * h, 1e-9 * q * h) << "step " << k;
  }
  EXPECT_NEAR(cell.truth_now().removed_volume_m3, cell.removed_volume_m3(), 0.0);
  const MaterialProfile& p = cell.profile();
  double sum = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    sum += p.chamfer_area_m2()[i] * p.resolution_m();
    EXPECT_NEAR(p.heights_m()[i], p.initial_heights_m()[i] - std::sqrt(2.0 * p.chamfer_area_m2()[i]), 1e-15);
  }
  EXPECT_NEAR(sum, cell.removed_volume_m3(), 1e-9 * sum);
  // A steady pass leaves A = Q / v: the leg √(2 ξ f_n v_s / (u v)) with
  // this pass's f_n and speed (the stand-in controller's, not 10 N and 0.02 m/s).
  const double s_now = cell.robot().tool_state().p_WT_W.x();
  const double leg = p.chamfer_leg_at(s_now - 0.004);  // passed by the whole footprint (r = 2 mm) at steady speed
  const double f_n = cell.normal_contact_force_n(), v = cell.robot().tool_state().v_WT_W.x();
  const double predicted = std::sqrt(2.0 * 0.5 * f_n * g.surface_speed_m_s() / (g.specific_energy_j_per_m3 * v));
  EXPECT_NEAR(leg, predicted, 0.02 * predicted) << "f_n " << f_n << " N, v " << v << " m/s";
  EXPECT_NEAR(cell.truth_now().depth_of_cut_m, p.chamfer_leg_at(s_now), 1e-15) << "truth: the leg under the tool";
}

TEST(ChamferCell, NoContactNoRemoval) {
  PlantConfig c = chamfer_config();
  c = [&] {
    PlantConfig lifted = testing::quiet_config(-0.05, 0.002);  // 2 mm off the surface
    lifted.process = c.process;
    lifted.workpiece.friction_mu = 0.0;
    return lifted;
  }();
  Cell cell(c);
  for (int k = 0; k < 10; ++k) cell.advance_period();
  EXPECT_DOUBLE_EQ(cell.removed_volume_m3(), 0.0);
  EXPECT_DOUBLE_EQ(cell.process_force_W().norm(), 0.0);
}

}  // namespace
}  // namespace hil::plant
