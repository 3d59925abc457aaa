#include "hil/runner/fivebar_model_tools.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include <Eigen/LU>
#include <spdlog/fmt/fmt.h>

#include "control/control_error.hpp"

namespace hil::runner {

using hil::control::BlendTrajectory;
using hil::control::ConfigError;
using hil::control::FivebarDynamics;
using hil::control::FivebarLawConfig;
using hil::control::Matrix2;
using hil::control::Vector2;

namespace {
constexpr double kDeg = std::numbers::pi / 180.0;

bool within(const Vector2& tau_abs, const Vector2& limit) {
  return tau_abs(0) <= limit(0) && tau_abs(1) <= limit(1);
}

Vector2 unit_normal(const FivebarLawConfig& cfg) {
  const double n = cfg.surface_normal.norm();
  if (!(n > 0.0) || !std::isfinite(n)) throw ConfigError("workpiece surface normal must be a finite non-zero vector");
  return cfg.surface_normal / n;
}

// The grid count from min to max in steps (ends included, tolerant of rounding).
int steps(double min, double max, double step, const char* what) {
  if (!std::isfinite(min) || !std::isfinite(max) || !(step > 0.0) || !(max >= min))
    throw ConfigError(fmt::format("{}: need finite min <= max and step > 0 (got {}..{} step {})", what, min, max, step));
  return static_cast<int>(std::floor((max - min) / step + 1e-9));
}
}  // namespace

BlendTrajectory task_trajectory(const FivebarLawConfig& cfg, double speed_m_s) {
  if (!(speed_m_s > 0.0)) return BlendTrajectory(cfg.path_start_m, cfg.path_end_m, cfg.t_f_s, cfg.t_b_s);
  if (!std::isfinite(speed_m_s)) throw ConfigError("--speed-m-s must be finite");
  const double L = (cfg.path_end_m - cfg.path_start_m).norm();
  // v = L / (t_f − t_b) -> t_f = L / v + t_b
  const double t_f = L / speed_m_s + cfg.t_b_s;
  return BlendTrajectory(cfg.path_start_m, cfg.path_end_m, t_f, std::min(cfg.t_b_s, t_f / 2.0));
}

std::vector<PathTorqueSample> path_torques(const FivebarLawConfig& cfg, const LiftBandOptions& options) {
  if (!(options.sample_dt_s > 0.0)) throw ConfigError("sample_dt_s must be > 0");
  const FivebarDynamics dyn(cfg.model);
  const auto& kin = dyn.kinematics();
  const BlendTrajectory traj = task_trajectory(cfg, options.speed_m_s);
  const Vector2 f_c = -unit_normal(cfg) * cfg.f_d_n;  // force the tool applies
  const int n = static_cast<int>(std::ceil(traj.duration_s() / options.sample_dt_s - 1e-9));
  std::vector<PathTorqueSample> out;
  out.reserve(static_cast<std::size_t>(n) + 1);
  for (int k = 0; k <= n; ++k) {
    const double t = std::min(k * options.sample_dt_s, traj.duration_s());
    const auto ref = traj.sample(t);
    PathTorqueSample s;
    s.t_s = t;
    if (!kin.inverse(ref.p_m, s.q_rad))
      throw ConfigError(fmt::format("path point ({:.4f}, {:.4f}) m at t = {:.3f} s is out of reach", ref.p_m(0),
                                    ref.p_m(1), t));
    const Matrix2 J = kin.jacobian(s.q_rad);
    const auto lu = J.fullPivLu();
    if (!lu.isInvertible())
      throw ConfigError(fmt::format("path point ({:.4f}, {:.4f}) m is singular", ref.p_m(0), ref.p_m(1)));
    const Vector2 qdot = lu.solve(ref.v_m_s);
    const Vector2 a_joint = lu.solve(ref.a_m_s2 - kin.jacobian_dot(s.q_rad, qdot) * qdot);
    s.tau0_nm = dyn.mass_matrix(s.q_rad) * a_joint + dyn.coriolis(s.q_rad, qdot) + dyn.gravity(s.q_rad) +
                dyn.friction(qdot) + J.transpose() * f_c;
    s.lift_nm_per_n = J.transpose() * Vector2(0.0, 1.0);
    out.push_back(s);
  }
  return out;
}

Vector2 peak_torques(const std::vector<PathTorqueSample>& samples, double lift_n) {
  Vector2 peak = Vector2::Zero();
  for (const auto& s : samples) peak = peak.cwiseMax((s.tau0_nm - lift_n * s.lift_nm_per_n).cwiseAbs());
  return peak;
}

LiftBand compute_lift_band(const FivebarLawConfig& cfg, const LiftBandOptions& options) {
  const int n = steps(options.lift_min_n, options.lift_max_n, options.lift_step_n, "lift range");
  const auto samples = path_torques(cfg, options);
  const BlendTrajectory traj = task_trajectory(cfg, options.speed_m_s);
  LiftBand band;
  band.t_f_s = traj.duration_s();
  band.cruise_speed_m_s = traj.cruise_speed_m_s();
  band.torque_limit_nm = cfg.torque_limit_nm;
  for (int k = 0; k <= n; ++k) {
    const double lift = options.lift_min_n + k * options.lift_step_n;
    const Vector2 peak = peak_torques(samples, lift);
    LiftBandRow row{lift, peak(0), peak(1), within(peak, cfg.torque_limit_nm)};
    if (row.within) {
      if (!band.found) band.min_n = lift;
      band.found = true;
      band.max_n = lift;
    }
    band.rows.push_back(row);
  }
  return band;
}

Workspace compute_workspace(const FivebarLawConfig& cfg, const WorkspaceOptions& options) {
  const int n1 = steps(options.q1_min_deg, options.q1_max_deg, options.step_deg, "q1 range");
  const int n2 = steps(options.q2_min_deg, options.q2_max_deg, options.step_deg, "q2 range");
  const FivebarDynamics dyn(cfg.model);
  const auto& kin = dyn.kinematics();
  Workspace ws;
  ws.options = options;
  ws.normal = unit_normal(cfg);
  ws.points.reserve(static_cast<std::size_t>((n1 + 1) * (n2 + 1)));
  for (int i = 0; i <= n1; ++i) {
    for (int j = 0; j <= n2; ++j) {
      WorkspacePoint pt;
      pt.q1_rad = (options.q1_min_deg + i * options.step_deg) * kDeg;
      pt.q2_rad = (options.q2_min_deg + j * options.step_deg) * kDeg;
      const Vector2 q(pt.q1_rad, pt.q2_rad);
      pt.p_m = kin.forward(q);
      const Matrix2 Jt = kin.jacobian(q).transpose();
      pt.hold_tau_nm = dyn.gravity(q) - dyn.balancer_torque(q, options.lift_n);
      pt.holds = within(pt.hold_tau_nm.cwiseAbs(), cfg.torque_limit_nm);
      for (double f : options.forces_n)
        pt.holds_force.push_back(within((pt.hold_tau_nm + Jt * (-ws.normal * f)).cwiseAbs(), cfg.torque_limit_nm));
      ws.points.push_back(std::move(pt));
    }
  }
  return ws;
}

std::string lift_band_csv(const LiftBand& band) {
  std::string out = "lift_n,peak_tau1_nm,peak_tau2_nm,within\n";
  for (const auto& r : band.rows)
    out += fmt::format("{:.4f},{:.6f},{:.6f},{}\n", r.lift_n, r.peak_tau1_nm, r.peak_tau2_nm, r.within ? 1 : 0);
  return out;
}

std::string workspace_csv(const Workspace& ws) {
  std::string out = "q1_deg,q2_deg,x_m,y_m,tau1_hold_nm,tau2_hold_nm,holds";
  for (double f : ws.options.forces_n) out += fmt::format(",holds_{:g}n", f);
  out += "\n";
  for (const auto& p : ws.points) {
    out += fmt::format("{:.3f},{:.3f},{:.6f},{:.6f},{:.6f},{:.6f},{}", p.q1_rad / kDeg, p.q2_rad / kDeg, p.p_m(0),
                       p.p_m(1), p.hold_tau_nm(0), p.hold_tau_nm(1), p.holds ? 1 : 0);
    for (bool b : p.holds_force) out += b ? ",1" : ",0";
    out += "\n";
  }
  return out;
}

std::string lift_band_line(const LiftBand& band, const LiftBandOptions& options) {
  if (!band.found) return fmt::format("lift band: none in {:.1f}..{:.1f} N", options.lift_min_n, options.lift_max_n);
  return fmt::format("lift band: {:.1f}..{:.1f} N", band.min_n, band.max_n);
}

}  // namespace hil::runner
