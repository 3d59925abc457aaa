// The five-bar model figures (hil/runner/fivebar_model_tools.hpp): the lift
// band's edges against an independent evaluation of Eq. 13 on the path, the
// workspace against Eq. 1–2 and the static torques, and `hil lift-band`.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <regex>
#include <sstream>

#include <unistd.h>

#include <Eigen/LU>

#include "control/control_error.hpp"
#include "drivers/process/child_process.hpp"
#include "hil/runner/fivebar_model_tools.hpp"

namespace {
using hil::control::FivebarDynamics;
using hil::control::FivebarLawConfig;
using hil::control::Matrix2;
using hil::control::Vector2;
using namespace hil::runner;

// Peak |τ_i| along the path for `lift`, from the formula with the balancer
// torque of FivebarDynamics (not the tool's affine split), every 10 ms.
Vector2 reference_peak(const FivebarLawConfig& cfg, double lift) {
  const FivebarDynamics dyn(cfg.model);
  const auto& kin = dyn.kinematics();
  const hil::control::BlendTrajectory traj(cfg.path_start_m, cfg.path_end_m, cfg.t_f_s, cfg.t_b_s);
  const Vector2 n = cfg.surface_normal.normalized();
  Vector2 peak = Vector2::Zero();
  for (double t = 0.0; t <= cfg.t_f_s + 1e-9; t += 0.002) {
    const auto r = traj.sample(t);
    Vector2 q;
    EXPECT_TRUE(kin.inverse(r.p_m, q));
    const Matrix2 J = kin.jacobian(q);
    const Vector2 qd = J.inverse() * r.v_m_s;
    const Vector2 tau = dyn.mass_matrix(q) * J.inverse() * (r.a_m_s2 - kin.jacobian_dot(q, qd) * qd) +
                        dyn.coriolis(q, qd) + dyn.gravity(q) + dyn.friction(qd) - dyn.balancer_torque(q, lift) +
                        J.transpose() * (-n * cfg.f_d_n);
    peak = peak.cwiseMax(tau.cwiseAbs());
  }
  return peak;
}

bool fits(const Vector2& peak, const Vector2& limit) { return peak(0) <= limit(0) && peak(1) <= limit(1); }

TEST(FivebarLiftBand, EdgesAreWhereATorqueCrossesItsLimit) {
  const FivebarLawConfig cfg;  // the paper's simulation path, f_d = 5 N
  LiftBandOptions opt;
  opt.sample_dt_s = 0.002;
  const auto band = compute_lift_band(cfg, opt);
  ASSERT_TRUE(band.found);
  ASSERT_EQ(band.rows.size(), 201u);
  // The within rows are one run (the peaks are convex in F_b).
  int runs = 0;
  for (std::size_t k = 0; k < band.rows.size(); ++k)
    if (band.rows[k].within && (k == 0 || !band.rows[k - 1].within)) ++runs;
  EXPECT_EQ(runs, 1);
  const double step = opt.lift_step_n;
  // Inside at both edges, outside one step beyond, by the independent formula.
  EXPECT_TRUE(fits(reference_peak(cfg, band.min_n), cfg.torque_limit_nm));
  EXPECT_TRUE(fits(reference_peak(cfg, band.max_n), cfg.torque_limit_nm));
  EXPECT_FALSE(fits(reference_peak(cfg, band.min_n - step), cfg.torque_limit_nm));
  EXPECT_FALSE(fits(reference_peak(cfg, band.max_n + step), cfg.torque_limit_nm));
  // And the rows' peaks are the formula's, at the edges and in the middle.
  for (double lift : {band.min_n, 0.5 * (band.min_n + band.max_n), band.max_n}) {
    const auto row = band.rows[static_cast<std::size_t>(std::lround(lift / step))];
    const Vector2 ref = reference_peak(cfg, row.lift_n);
    EXPECT_NEAR(row.peak_tau1_nm, ref(0), 1e-9) << row.lift_n;
    EXPECT_NEAR(row.peak_tau2_nm, ref(1), 1e-9) << row.lift_n;
  }
  // Which motor bounds which edge: motor 1 from below, motor 2 from above.
  EXPECT_GT(reference_peak(cfg, band.min_n - step)(0), cfg.torque_limit_nm(0));
  EXPECT_GT(reference_peak(cfg, band.max_n + step)(1), cfg.torque_limit_nm(1));
}

TEST(FivebarLiftBand, SpeedRetimesThePath) {
  const FivebarLawConfig cfg;
  const auto traj = task_trajectory(cfg, 0.01);
  EXPECT_NEAR(traj.cruise_speed_m_s(), 0.01, 1e-12);
  EXPECT_NEAR(traj.duration_s(), 0.1 / 0.01 + cfg.t_b_s, 1e-12);
  EXPECT_NEAR(task_trajectory(cfg, 0.0).duration_s(), cfg.t_f_s, 1e-12);
}

TEST(FivebarLiftBand, LineAndCsv) {
  LiftBand band;
  band.found = true;
  band.min_n = 8.0;
  band.max_n = 16.7;
  band.rows.push_back({8.0, 1.9, 0.8, true});
  EXPECT_EQ(lift_band_line(band, {}), "lift band: 8.0..16.7 N");
  EXPECT_EQ(lift_band_csv(band), "lift_n,peak_tau1_nm,peak_tau2_nm,within\n8.0000,1.900000,0.800000,1\n");
  band.found = false;
  EXPECT_EQ(lift_band_line(band, {}), "lift band: none in 0.0..20.0 N");
}

TEST(FivebarLiftBand, RefusesABadRange) {
  LiftBandOptions opt;
  opt.lift_step_n = 0.0;
  EXPECT_THROW(compute_lift_band(FivebarLawConfig{}, opt), hil::control::ConfigError);
}

TEST(FivebarWorkspace, PointsSatisfyEq1And2AndTheStaticTorques) {
  const FivebarLawConfig cfg;
  WorkspaceOptions opt;
  opt.step_deg = 5.0;
  const auto ws = compute_workspace(cfg, opt);
  ASSERT_EQ(ws.points.size(), 37u * 37u);
  const FivebarDynamics dyn(cfg.model);
  const double l1 = cfg.model.geometry.l1_m, l4 = cfg.model.geometry.l4_m, g = cfg.model.g_m_s2;
  const auto& p = cfg.model;
  std::size_t holds = 0, holds5 = 0, holds10 = 0;
  for (const auto& pt : ws.points) {
    const double q1 = pt.q1_rad, q2 = pt.q2_rad;
    EXPECT_GE(q1, -1e-12);
    EXPECT_LE(q1, std::numbers::pi + 1e-12);
    EXPECT_GE(q2, std::numbers::pi - 1e-12);
    EXPECT_LE(q2, 2 * std::numbers::pi + 1e-12);
    EXPECT_NEAR(pt.p_m(0), l1 * std::cos(q1) - l4 * std::cos(q2), 1e-12);  // Eq. 1
    EXPECT_NEAR(pt.p_m(1), l1 * std::sin(q1) - l4 * std::sin(q2), 1e-12);  // Eq. 2
    // τ = G − Jᵀ (0, F_b), G of Eq. 8 and J of Eq. 5 written out.
    const double G1 = g * (p.m1_kg * p.lc1_m + p.m3_kg * p.lc3_m + p.m4_kg * l1 + p.end_mass_kg * l1) * std::cos(q1);
    const double G2 =
        g * (p.m2_kg * p.lc2_m + p.m3_kg * p.geometry.l2_m - p.m4_kg * p.lc4_m - p.end_mass_kg * l4) * std::cos(q2);
    const double tau1 = G1 - l1 * std::cos(q1) * opt.lift_n;
    const double tau2 = G2 + l4 * std::cos(q2) * opt.lift_n;
    EXPECT_NEAR(pt.hold_tau_nm(0), tau1, 1e-9);
    EXPECT_NEAR(pt.hold_tau_nm(1), tau2, 1e-9);
    EXPECT_EQ(pt.holds, std::abs(tau1) <= 2.0 && std::abs(tau2) <= 3.9);
    // Force f along −n = +x: Jᵀ (f, 0) = (−l1 s1 f, l4 s2 f).
    ASSERT_EQ(pt.holds_force.size(), 2u);
    for (int k = 0; k < 2; ++k) {
      const double f = opt.forces_n[static_cast<std::size_t>(k)];
      const double t1 = tau1 - l1 * std::sin(q1) * f, t2 = tau2 + l4 * std::sin(q2) * f;
      EXPECT_EQ(pt.holds_force[static_cast<std::size_t>(k)], std::abs(t1) <= 2.0 && std::abs(t2) <= 3.9);
    }
    holds += pt.holds;
    holds5 += pt.holds_force[0];
    holds10 += pt.holds_force[1];
  }
  // Each figure is a non-empty part of the reachable set; 10 N is the smaller.
  EXPECT_GT(holds, 0u);
  EXPECT_GT(holds10, 0u);
  EXPECT_LT(holds, ws.points.size());
  EXPECT_LT(holds10, holds5);
}

TEST(FivebarToolsCli, LiftBandWritesTheCsvAndTheBandLine) {
  const auto out = std::filesystem::temp_directory_path() / ("fivebar_lift_band_" + std::to_string(::getpid()));
  std::filesystem::remove_all(out);
  const auto r = hil::process::run({std::string(HIL_BIN_DIR) + "/hil", "lift-band",
                                    std::string(HIL_SOURCE_DIR) + "/hil/scenarios/fivebar_simulation.toml", "--out",
                                    out.string(), "--no-plot"},
                                   std::chrono::seconds(60));
  ASSERT_EQ(r.status, 0) << r.output;
  std::string last;
  std::istringstream lines(r.output);
  for (std::string line; std::getline(lines, line);)
    if (!line.empty()) last = line;
  EXPECT_TRUE(std::regex_match(last, std::regex(R"(lift band: [0-9]+\.[0-9]\.\.[0-9]+\.[0-9] N)"))) << last;
  std::ifstream csv(out / "lift_band.csv");
  std::string header;
  ASSERT_TRUE(std::getline(csv, header));
  EXPECT_EQ(header, "lift_n,peak_tau1_nm,peak_tau2_nm,within");
  int rows = 0;
  for (std::string line; std::getline(csv, line);) ++rows;
  EXPECT_EQ(rows, 201);
  std::filesystem::remove_all(out);
}

}  // namespace
