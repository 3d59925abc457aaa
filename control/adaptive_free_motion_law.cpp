#include "control/adaptive_free_motion_law.hpp"

#include <Eigen/LU>

#include "control/control_error.hpp"
#include "control/gain_checks.hpp"

namespace hil::control {

void FreeMotionGains::validate() const {
  detail::require_spd("FreeMotionGains.F_v", F_v);
  detail::require_spd("FreeMotionGains.Lambda_p", Lambda_p);
  detail::require_spd("FreeMotionGains.Gamma", Gamma);
  if (!beta_0.allFinite()) {
    throw ConfigError("FreeMotionGains.beta_0 is not finite");
  }
}

AdaptiveFreeMotionLaw::AdaptiveFreeMotionLaw(const FreeMotionGains& gains) : gains_(gains) {
  gains_.validate();
  rate_ = gains_.Gamma_is_rate ? gains_.Gamma : Matrix3(gains_.Gamma.inverse().transpose());
  beta_hat_ = gains_.beta_0;
}

LawOutput AdaptiveFreeMotionLaw::compute(const Measurement& m,
                                         const JointReference& ref) noexcept {
  LawOutput out;
  if (!m.q_rad.allFinite() || !m.qdot_rad_s.allFinite() || !ref.q_d_rad.allFinite() ||
      !ref.qdot_d_rad_s.allFinite() || !ref.qddot_d_rad_s2.allFinite()) {
    return out;  // zero torque, no adaptation
  }
  const Vector2 e = m.q_rad - ref.q_d_rad;
  const Vector2 e_dot = m.qdot_rad_s - ref.qdot_d_rad_s;
  const Vector2 qdot_r = ref.qdot_d_rad_s - gains_.Lambda_p * e;
  const Vector2 qddot_r = ref.qddot_d_rad_s2 - gains_.Lambda_p * e_dot;
  const Vector2 e_v = m.qdot_rad_s - qdot_r;
  const Matrix23 Y = regressor(m.q_rad, m.qdot_rad_s, qdot_r, qddot_r, gains_.coriolis);

  out.tau_nm = Y * beta_hat_ - gains_.F_v * e_v;  // Eq. 22
  out.e_rad = e;
  out.e_v_rad_s = e_v;
  out.qdot_r_rad_s = qdot_r;
  out.qddot_r_rad_s2 = qddot_r;

  if (gains_.adapt && m.period_s > 0.0 && std::isfinite(m.period_s)) {
    beta_hat_ -= m.period_s * (rate_ * (Y.transpose() * e_v));  // Eq. 23 (Euler)
  }
  return out;
}

}  // namespace hil::control
