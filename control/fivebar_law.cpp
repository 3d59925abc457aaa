#include "control/fivebar_law.hpp"

#include <Eigen/Geometry>
#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "control/control_error.hpp"

namespace hil::control {
namespace {

constexpr LawSignal kSignals[] = {
    {"xd_m", 9},       {"yd_m", 9},         {"x_m", 9},          {"y_m", 9},          {"e_t_m", 9},
    {"e_n_m", 9}, {"f_n_n", 6},        {"f_t_n", 6},        {"e_fn_n", 6},       {"int_e_fn_ns", 6},
    {"f_c_n", 6},      {"tau1_demand_nm", 6}, {"tau2_demand_nm", 6}, {"sat1", 1},     {"sat2", 1},
    {"sat_cycles", 6}, {"in_contact", 1},
};
static_assert(std::size(kSignals) <= kMaxLawSignals);

constexpr double kPi = 3.14159265358979323846;

void require(bool ok, const std::string& what) {
  if (!ok) throw ConfigError("FivebarLawConfig." + what);
}

std::string num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

bool finite_measurement(const CellMeasurement& m) noexcept {
  if (m.joints < FivebarLaw::kJoints || !(std::isfinite(m.t_s) && std::isfinite(m.period_s) && m.period_s > 0.0))
    return false;
  for (std::size_t i = 0; i < FivebarLaw::kJoints; ++i)
    if (!(std::isfinite(m.q_rad[i]) && std::isfinite(m.qdot_rad_s[i]))) return false;
  return m.force_S_n.allFinite();
}

}  // namespace

void FivebarLawConfig::validate() const {
  model.validate();
  require(path_start_m.allFinite() && path_end_m.allFinite(), "path_start_m/path_end_m must be finite");
  require(surface_point_m.allFinite(), "surface_point_m must be finite");
  require(surface_normal.allFinite() && surface_normal.norm() > 1e-9, "surface_normal must be finite and non-zero");
  const Vector2 n = surface_normal.normalized();
  for (const auto& [nm, p] : {std::pair{"path_start_m", path_start_m}, std::pair{"path_end_m", path_end_m}})
    require(std::abs(n.dot(p - surface_point_m)) <= 1e-3,
            std::string(nm) + " is " + num(1e3 * std::abs(n.dot(p - surface_point_m))) +
                " mm off the surface (at most 1 mm: the path runs on the surface)");
  require((path_end_m - path_start_m).norm() > 1e-4, "path_end_m must differ from path_start_m");
  require(std::isfinite(sensor_mount_angle_rad), "sensor_mount_angle_rad must be finite");
  require(std::isfinite(f_d_n) && f_d_n > 0.0, "f_d_n = " + num(f_d_n) + " N must be > 0");
  require(std::isfinite(lift_n) && lift_n >= 0.0, "lift_n = " + num(lift_n) + " N must be >= 0");
  const std::pair<const char*, double> gains[] = {{"k_p_1_s2", k_p_1_s2}, {"k_v_1_s", k_v_1_s},
                                                   {"k_vn_1_s", k_vn_1_s}, {"k_fp", k_fp},
                                                   {"k_f_1_s", k_f_1_s},   {"force_integral_limit_n", force_integral_limit_n},
                                                   {"approach_s", approach_s}, {"hold_s", hold_s},
                                                   {"approach_speed_m_s", approach_speed_m_s},
                                                   {"contact_force_n", contact_force_n},
                                                   {"hold_k_i_1_s3", hold_k_i_1_s3},
                                                   {"hold_integral_limit_m_s2", hold_integral_limit_m_s2},
                                                   {"start_tolerance_m", start_tolerance_m},
                                                   {"start_speed_limit_m_s", start_speed_limit_m_s}};
  for (const auto& [nm, v] : gains) require(std::isfinite(v) && v >= 0.0, std::string(nm) + " = " + num(v) + " must be >= 0");
  require(k_p_1_s2 > 0.0 && k_v_1_s > 0.0, "k_p_1_s2 and k_v_1_s must be > 0");
  require(hold_k_i_1_s3 < k_v_1_s * k_p_1_s2, "hold_k_i_1_s3 = " + num(hold_k_i_1_s3) +
                                                  " must be below k_v_1_s * k_p_1_s2 = " + num(k_v_1_s * k_p_1_s2) +
                                                  " (the hold's PID is unstable above)");
  for (int i = 0; i < 2; ++i)
    require(std::isfinite(torque_limit_nm[i]) && torque_limit_nm[i] > 0.0,
            "torque_limit_nm[" + std::to_string(i) + "] = " + num(torque_limit_nm[i]) + " N·m must be > 0");
  require(saturation_stop_cycles >= 1, "saturation_stop_cycles = " + std::to_string(saturation_stop_cycles) + " must be >= 1");
}

FivebarLaw::FivebarLaw(const FivebarLawConfig& config)
    : config_((config.validate(), config)),
      dyn_(config.model),
      traj_(config.path_start_m, config.path_end_m, config.t_f_s, config.t_b_s),
      n_(config.surface_normal.normalized()),
      t_(traj_.direction()) {
  require(std::abs(n_.dot(t_)) < 1e-2, "the path must run along the surface (|n·u| = " + num(std::abs(n_.dot(t_))) + ")");
  dyn_.kinematics().check_path(config.path_start_m, config.path_end_m, config.singularity_margin_rad,
                               "FivebarLawConfig.path");
}

const char* FivebarLaw::name(Phase p) noexcept {
  switch (p) {
    case Phase::kApproach: return "approach";
    case Phase::kHybrid: return "hybrid";
    case Phase::kDone: return "done";
    case Phase::kSaturationStop: return "saturation_stop";
  }
  return "?";
}

std::span<const LawSignal> FivebarLaw::signals() const noexcept { return kSignals; }

double FivebarLaw::task_duration_s() const noexcept { return config_.approach_s + config_.t_f_s + config_.hold_s; }

void FivebarLaw::reset() noexcept {
  integral_ns_ = 0.0;
  saturated_cycles_ = 0;
  stopped_ = false;
  last_phase_ = Phase::kApproach;
  holding_ = false;
  in_contact_ = false;
  approach_started_ = false;
}

FivebarLaw::Phase FivebarLaw::phase_at(double t_s) const noexcept {
  if (t_s < config_.approach_s) return Phase::kApproach;
  if (t_s < config_.approach_s + config_.t_f_s) return Phase::kHybrid;
  return Phase::kDone;
}

BlendSample FivebarLaw::reference(double t_s, Phase phase) const noexcept {
  if (phase == Phase::kApproach) return traj_.sample(0.0);
  return traj_.sample(t_s - config_.approach_s);
}

CellCommand FivebarLaw::stop_command(double t_s, Phase from, const Vector2& tau) noexcept {
  CellCommand c;
  c.status = LawStatus::kSaturationStop;
  c.phase = name(Phase::kSaturationStop);
  if (!stopped_) {
    stopped_ = true;
    LawEvent e;
    e.t_s = t_s;
    std::snprintf(e.text.data(), e.text.size(),
                  "%s -> saturation_stop (torque saturated %d consecutive cycles; demanded %.2f, %.2f N·m, "
                  "limits %.2f, %.2f N·m)",
                  name(from), saturated_cycles_, tau[0], tau[1], config_.torque_limit_nm[0], config_.torque_limit_nm[1]);
    c.event = e;
  }
  last_phase_ = Phase::kSaturationStop;
  c.signals[std::size(kSignals) - 2] = saturated_cycles_;
  return c;
}

CellCommand FivebarLaw::step(const CellMeasurement& m) noexcept {
  if (stopped_) return stop_command(m.t_s, Phase::kSaturationStop, Vector2::Zero());
  CellCommand c;
  c.phase = name(last_phase_);
  if (!finite_measurement(m)) {
    c.status = LawStatus::kInvalidMeasurement;
    return c;
  }
  const Vector2 q(m.q_rad[0], m.q_rad[1]), qd(m.qdot_rad_s[0], m.qdot_rad_s[1]);
  const FivebarKinematics& kin = dyn_.kinematics();
  const Matrix2 J = kin.jacobian(q);
  if (std::abs(kin.jacobian_determinant_eq9(q)) < 1e-6) {  // at the stationary singularity: J⁻¹ undefined
    c.status = LawStatus::kInvalidMeasurement;
    return c;
  }
  const Phase phase = phase_at(m.t_s);
  const BlendSample r = reference(m.t_s, phase);
  const Vector2 x = kin.forward(q), xd = J * qd;
  // S turns with link 4: its x axis at q2 + π + δ in W.
  const Eigen::Rotation2D<double> R_WS(q[1] + kPi + config_.sensor_mount_angle_rad);
  const Vector2 f_W = R_WS * Vector2(m.force_S_n.head<2>());
  const double f_n = n_.dot(f_W), f_t = t_.dot(f_W), e_f = config_.f_d_n - f_n;
  // Guarded approach (not in the paper): before contact, the normal
  // direction moves toward the surface at approach_speed_m_s, no force.
  // The normal reference starts where the tool is and ramps into the
  // surface (K_p, K_v as along t), so static friction cannot stall it.
  if (phase != Phase::kApproach || f_n >= config_.contact_force_n || config_.approach_speed_m_s <= 0.0) in_contact_ = true;
  if (!approach_started_) {
    approach_started_ = true;
    approach_n0_m_ = n_.dot(x);
    approach_t0_s_ = m.t_s;
  }
  // Eq. 13, position part (along t) and normal damping.
  const double a_t = t_.dot(r.a_m_s2 + config_.k_v_1_s * (r.v_m_s - xd) + config_.k_p_1_s2 * (r.p_m - x));
  const double a_n =
      in_contact_ ? -config_.k_vn_1_s * n_.dot(xd)
                  : config_.k_p_1_s2 * (approach_n0_m_ - config_.approach_speed_m_s * (m.t_s - approach_t0_s_) - n_.dot(x)) +
                        config_.k_v_1_s * (-config_.approach_speed_m_s - n_.dot(xd));
  const Vector2 a = t_ * a_t + n_ * a_n;
  // Eq. 13, force part: feed-forward f_d, proportional and integral error.
  const double f_c = in_contact_ ? config_.f_d_n + config_.k_fp * e_f + config_.k_f_1_s * integral_ns_ : 0.0;
  const Vector2 tau_d = dyn_.mass_matrix(q) * J.lu().solve(a - kin.jacobian_dot(q, qd) * qd) + dyn_.coriolis(q, qd) +
                        dyn_.gravity(q) + dyn_.friction(qd) - dyn_.balancer_torque(q, config_.lift_n) +
                        J.transpose() * (-n_ * f_c);
  bool sat[2];
  for (int i = 0; i < 2; ++i) {
    const double lim = config_.torque_limit_nm[i];
    sat[i] = std::abs(tau_d[i]) > lim;
    c.torque_nm[i] = std::clamp(tau_d[i], -lim, lim);
  }
  saturated_cycles_ = (sat[0] || sat[1]) ? saturated_cycles_ + 1 : 0;
  if (saturated_cycles_ >= config_.saturation_stop_cycles) return stop_command(m.t_s, phase, tau_d);
  if (in_contact_ && !(sat[0] || sat[1])) {  // anti-windup: integrate only while the torque is delivered
    const double lim = config_.k_f_1_s > 0.0 ? config_.force_integral_limit_n / config_.k_f_1_s : 0.0;
    integral_ns_ = std::clamp(integral_ns_ + e_f * m.period_s, -lim, lim);
  }
  c.phase = name(phase);
  c.segment = phase == Phase::kHybrid ? "path" : (phase == Phase::kApproach ? "start" : "end");
  if (phase != last_phase_) {
    LawEvent e;
    e.t_s = m.t_s;
    std::snprintf(e.text.data(), e.text.size(), "%s -> %s (f_n = %.2f N, f_d = %.2f N)", name(last_phase_), name(phase),
                  f_n, config_.f_d_n);
    c.event = e;
    last_phase_ = phase;
  }
  const double v[] = {r.p_m[0], r.p_m[1], x[0], x[1], t_.dot(r.p_m - x), n_.dot(x - r.p_m), f_n, f_t, e_f,
                      integral_ns_, f_c, tau_d[0], tau_d[1], sat[0] ? 1.0 : 0.0, sat[1] ? 1.0 : 0.0,
                      static_cast<double>(saturated_cycles_), in_contact_ ? 1.0 : 0.0};
  static_assert(std::size(v) == std::size(kSignals));
  for (std::size_t i = 0; i < std::size(v); ++i) c.signals[i] = v[i];
  return c;
}

std::string FivebarLaw::check_start(const CellMeasurement& m) const {
  if (m.joints < kJoints) return "the five-bar law needs 2 joints, the measurement has " + std::to_string(m.joints);
  const Vector2 q(m.q_rad[0], m.q_rad[1]), qd(m.qdot_rad_s[0], m.qdot_rad_s[1]);
  if (!(q.allFinite() && qd.allFinite())) return "the joint state is not finite";
  const FivebarKinematics& kin = dyn_.kinematics();
  const Vector2 x = kin.forward(q), p0 = traj_.start_m();
  char buf[240];
  if (std::sin(q[1] - q[0]) <= 0.0) {
    std::snprintf(buf, sizeof buf,
                  "the arm is on the other inverse-kinematics branch (q2 - q1 = %.3f rad; the law needs sin(q2 - q1) > 0)",
                  q[1] - q[0]);
    return buf;
  }
  if ((x - p0).norm() > config_.start_tolerance_m) {
    std::snprintf(buf, sizeof buf,
                  "the end point is at (%.4f, %.4f) m, %.1f mm from the path's first point (%.4f, %.4f) m (at most "
                  "%.1f mm); move the arm there or set path_start_m",
                  x[0], x[1], 1e3 * (x - p0).norm(), p0[0], p0[1], 1e3 * config_.start_tolerance_m);
    return buf;
  }
  const double speed = (kin.jacobian(q) * qd).norm();
  if (speed > config_.start_speed_limit_m_s) {
    std::snprintf(buf, sizeof buf, "the end point moves at %.4f m/s; the task starts at rest (at most %.4f m/s)", speed,
                  config_.start_speed_limit_m_s);
    return buf;
  }
  return {};
}

void FivebarLaw::hold(const CellMeasurement& m, std::span<double> torque_nm) noexcept {
  const Vector2 q(m.q_rad[0], m.q_rad[1]), qd(m.qdot_rad_s[0], m.qdot_rad_s[1]);
  const FivebarKinematics& kin = dyn_.kinematics();
  const Vector2 x = kin.forward(q), xd = kin.jacobian(q) * qd;
  if (!holding_) {
    hold_x_m_ = x;
    hold_integral_m_s_.setZero();
  }
  holding_ = true;
  // PID: the integral removes the static error of the model (a balancer
  // whose lift differs from lift_n over its stroke), bounded (anti-windup).
  const double lim = config_.hold_k_i_1_s3 > 0.0 ? config_.hold_integral_limit_m_s2 / config_.hold_k_i_1_s3 : 0.0;
  if (std::isfinite(m.period_s) && m.period_s > 0.0)
    hold_integral_m_s_ = (hold_integral_m_s_ + (hold_x_m_ - x) * m.period_s).cwiseMax(-lim).cwiseMin(lim);
  const Vector2 a = config_.k_p_1_s2 * (hold_x_m_ - x) + config_.hold_k_i_1_s3 * hold_integral_m_s_ -
                    config_.k_v_1_s * xd - kin.jacobian_dot(q, qd) * qd;
  const Vector2 tau = dyn_.mass_matrix(q) * kin.jacobian(q).lu().solve(a) + dyn_.coriolis(q, qd) + dyn_.gravity(q) +
                      dyn_.friction(qd) - dyn_.balancer_torque(q, config_.lift_n);
  for (std::size_t j = 0; j < torque_nm.size(); ++j) {
    const auto i = static_cast<Eigen::Index>(j);
    torque_nm[j] = j < kJoints && std::isfinite(tau[i])
                       ? std::clamp(tau[i], -config_.torque_limit_nm[i], config_.torque_limit_nm[i])
                       : 0.0;
  }
}

}  // namespace hil::control
