#include "control/surface_finishing_controller.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "control/control_error.hpp"
#include "control/gain_checks.hpp"

namespace hil::control {

namespace {

StraightConstraintParams nominal_surface(const ControllerConfig& cfg) {
  StraightConstraintParams c;
  c.surface_point_m = Vector2(0.0, cfg.trajectory.surface_y_m);
  c.normal = Vector2(0.0, -1.0);  // docs/cells/pagilla.md
  c.tangent_sign = cfg.tangent_sign;
  return c;
}

bool finite_measurement(const Measurement& m) noexcept {
  return std::isfinite(m.t_s) && std::isfinite(m.period_s) && m.period_s > 0.0 &&
         m.q_rad.allFinite() && m.qdot_rad_s.allFinite() && std::isfinite(m.f_n_n) &&
         std::isfinite(m.f_t_n);
}

}  // namespace

const char* to_string(StepStatus status) noexcept {
  switch (status) {
    case StepStatus::kOk: return "ok";
    case StepStatus::kInvalidMeasurement: return "invalid_measurement";
    case StepStatus::kReferenceUnreachable: return "reference_unreachable";
  }
  return "unknown";
}

void ControllerConfig::validate() const {
  geometry.validate();
  trajectory.validate();
  free_motion.validate();
  transition.validate();
  constrained.validate();
  supervisor.validate();
  nominal_surface(*this).validate();
  if (f_nd_ramp_s) detail::require_positive("ControllerConfig.f_nd_ramp_s", *f_nd_ramp_s, "s", true);
  detail::require_positive("ControllerConfig.transition_approach_speed_m_s", transition_approach_speed_m_s, "m/s",
                           true);
  if (free_motion_laps < 0 || free_motion_laps > 100)
    throw ConfigError("ControllerConfig.free_motion_laps = " + std::to_string(free_motion_laps) +
                      " is invalid: it must be in [0, 100]");
  for (int i = 0; i < 2; ++i) {
    if (!std::isfinite(torque_limit_nm(i)) || torque_limit_nm(i) <= 0.0) {
      throw ConfigError("ControllerConfig.torque_limit_nm[" + std::to_string(i) +
                        "] = " + std::to_string(torque_limit_nm(i)) +
                        " N·m is invalid: it must be finite and > 0 (docs/cells/pagilla.md: 245, 40)");
    }
  }
}

SurfaceFinishingController::SurfaceFinishingController(const ControllerConfig& config)
    : config_((config.validate(), config)),
      kin_(config_.geometry),
      trajectory_(config_.trajectory, config_.geometry),
      constraint_(kin_, nominal_surface(config_)),
      free_law_(config_.free_motion),
      transition_law_(config_.transition),
      constrained_law_(config_.constrained),
      supervisor_(config_.supervisor),
      f_nd_target_n_(config_.constrained.f_nd_n) {}

void SurfaceFinishingController::reset() noexcept {
  free_law_.reset();
  constrained_law_.set_xi_hat(config_.constrained.xi_hat_0);
  constrained_law_.reset_force_integral();
  supervisor_.reset();
  constraint_.set_surface_point(nominal_surface(config_).surface_point_m);
  have_ref_ = false;
  approach_depth_m_ = 0.0;
  constrained_law_.set_f_nd_n(f_nd_target_n_);
}

Vector2 SurfaceFinishingController::home_joint_position_rad() const noexcept {
  Vector2 q = Vector2::Zero();
  kin_.inverse(trajectory_.point_C(), config_.trajectory.elbow, q);  // checked at construction
  return q;
}

TaskSample SurfaceFinishingController::adjusted_sample(const TaskSample& s) const noexcept {
  if (!supervisor_.impact_seen()) return s;
  TaskSample out = s;
  const Vector2& n = constraint_.n();
  switch (s.segment) {
    case Segment::kHomeToD:
    case Segment::kApproachDA:
    case Segment::kFeedAB:
      // Sec. 3.2: desired trajectory projected into the tangent of the
      // relocated constraint (P_φ q̇_d = 0), position held on the surface.
      out.x_d_m = constraint_.project_point(s.x_d_m);
      out.xdot_d_m_s = constraint_.tangential_part(s.xdot_d_m_s);
      out.xddot_d_m_s2 = constraint_.tangential_part(s.xddot_d_m_s2);
      break;
    case Segment::kRetreatBC: {
      const double T = config_.trajectory.t_BC_s;
      const double tau = std::clamp(s.segment_time_s / T, 0.0, 1.0);
      const double tau2 = tau * tau, tau3 = tau2 * tau;
      const double w = 1.0 - tau3 * (10.0 - 15.0 * tau + 6.0 * tau2);
      const double w_d = -(30.0 * tau2 - 60.0 * tau3 + 30.0 * tau2 * tau2) / T;
      const double w_dd = -(60.0 * tau - 180.0 * tau2 + 120.0 * tau3) / (T * T);
      const double delta = constraint_.offset_from_nominal_m();
      out.x_d_m += delta * w * n;
      out.xdot_d_m_s += delta * w_d * n;
      out.xddot_d_m_s2 += delta * w_dd * n;
      break;
    }
    case Segment::kDone:
      break;
  }
  return out;
}

TaskSample SurfaceFinishingController::nominal_sample(double t_s, int& lap) const noexcept {
  const double laps_s = config_.laps_duration_s();
  lap = 0;
  if (!(t_s < laps_s)) return trajectory_.sample(t_s - laps_s);
  // A lap: C→D of the task, then the same path back (time reversed: the
  // velocity changes sign, the acceleration does not), rest to rest at C.
  const double T = config_.trajectory.t_CD_s;
  const double u = std::max(0.0, t_s);
  lap = 1 + static_cast<int>(u / (2.0 * T));
  const double s = u - (lap - 1) * 2.0 * T;
  if (s < T) return trajectory_.sample(s);
  TaskSample back = trajectory_.sample(std::max(0.0, 2.0 * T - s));
  back.segment = Segment::kHomeToD;
  back.segment_time_s = s;
  back.xdot_d_m_s = -back.xdot_d_m_s;
  return back;
}

Output SurfaceFinishingController::step(const Measurement& m) noexcept {
  Output out;
  out.phase = supervisor_.phase();
  out.beta_hat = free_law_.beta_hat();
  out.xi_hat = constrained_law_.xi_hat();
  out.surface_offset_m = constraint_.offset_from_nominal_m();
  if (!finite_measurement(m)) {
    out.status = StepStatus::kInvalidMeasurement;
    return out;
  }

  const Vector2 x = kin_.forward(m.q_rad);
  const double v_n = constraint_.normal_velocity(m.q_rad, m.qdot_rad_s);
  int lap = 0;
  const TaskSample nominal = nominal_sample(m.t_s, lap);

  // Phase logic, with the entry actions of each switch.
  out.event = supervisor_.update({m.t_s, m.f_n_n, v_n, nominal.segment});
  if (out.event) {
    if (out.event->from == Phase::kFree && out.event->to != Phase::kFree) {
      // First impact (or landing at A): the actual location of the
      // constraint is where the tool is now (Sec. 3.2).
      constraint_.set_surface_point(x);
      approach_depth_m_ = 0.0;
    }
    if (out.event->to == Phase::kConstrained) {
      constrained_law_.reset_force_integral();
      constrained_since_s_ = m.t_s;
      f_nd_ramp_start_n_ = std::max(0.0, m.f_n_n);
    }
  }
  const Phase phase = supervisor_.phase();

  // Reference.
  TaskSample s = adjusted_sample(nominal);
  if (phase == Phase::kTransition && config_.transition_approach_speed_m_s > 0.0) {
    const SupervisorParams& sp = config_.supervisor;
    const bool quiet = std::fabs(supervisor_.filtered_normal_velocity_m_s()) < sp.normal_speed_threshold_m_s;
    if (quiet && m.f_n_n < sp.contact_force_n)
      approach_depth_m_ = std::min(approach_depth_m_ + config_.transition_approach_speed_m_s * m.period_s, 0.005);
    s.x_d_m -= approach_depth_m_ * constraint_.n();  // n points out of the part: −n is into it
  }
  JointReference ref;
  if (trajectory_.joint_reference(s, ref)) {
    last_ref_ = ref;
    have_ref_ = true;
  } else {
    out.status = StepStatus::kReferenceUnreachable;
    if (have_ref_) {
      ref = last_ref_;
      ref.qdot_d_rad_s.setZero();
      ref.qddot_d_rad_s2.setZero();
    } else {
      ref.q_d_rad = m.q_rad;  // hold where we are
    }
  }

  // Active law.
  LawOutput law;
  switch (phase) {
    case Phase::kFree:
      law = free_law_.compute(m, ref);
      break;
    case Phase::kTransition:
      law = transition_law_.compute(m, ref, free_law_.beta_hat(), constraint_);
      break;
    case Phase::kConstrained: {
      double w = 1.0;
      const double ramp_s = config_.f_nd_ramp_s_for_strategy();
      if (ramp_s > 0.0) {
        const double tau_r = std::clamp((m.t_s - constrained_since_s_) / ramp_s, 0.0, 1.0);
        w = tau_r * tau_r * (3.0 - 2.0 * tau_r);  // smoothstep
      }
      constrained_law_.set_f_nd_n(f_nd_ramp_start_n_ + w * (f_nd_target_n_ - f_nd_ramp_start_n_));
      law = constrained_law_.compute(m, ref, free_law_.beta_hat(), constraint_);
      break;
    }
  }

  // Clamp.
  Vector2 tau = law.tau_nm;
  for (int i = 0; i < 2; ++i) {
    const double lim = config_.torque_limit_nm(i);
    if (!(std::fabs(tau(i)) <= lim)) {
      out.tau_saturated = true;
      tau(i) = std::isfinite(tau(i)) ? std::copysign(lim, tau(i)) : 0.0;
    }
  }

  out.tau_nm = tau;
  out.phase = phase;
  out.segment = nominal.segment;
  out.lap = lap;
  out.q_d_rad = ref.q_d_rad;
  out.qdot_d_rad_s = ref.qdot_d_rad_s;
  out.x_d_m = s.x_d_m;
  out.xdot_d_m_s = s.xdot_d_m_s;
  out.x_m = x;
  out.e_rad = law.e_rad;
  out.e_v_rad_s = law.e_v_rad_s;
  out.e_normal_m = constraint_.n().dot(x - s.x_d_m);
  out.e_tangential_m = constraint_.t().dot(x - s.x_d_m);
  out.normal_velocity_m_s = v_n;
  out.e_fn_n = law.e_fn_n;
  out.e_vfn_n_s = law.e_vfn_n_s;
  out.beta_hat = free_law_.beta_hat();
  out.xi_hat = constrained_law_.xi_hat();
  out.surface_offset_m = constraint_.offset_from_nominal_m();
  return out;
}

}  // namespace hil::control
