#include "control/constrained_motion_law.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "control/control_error.hpp"
#include "control/gain_checks.hpp"

namespace hil::control {

void ConstrainedGains::validate() const {
  detail::require_spd("ConstrainedGains.F_v", F_v);
  detail::require_spd("ConstrainedGains.Lambda_p", Lambda_p);
  detail::require_positive("ConstrainedGains.beta_f", beta_f, "m²/(N·s)", true);
  detail::require_positive("ConstrainedGains.f_nd_n", f_nd_n, "N", true);
  detail::require_positive("ConstrainedGains.Gamma_f", Gamma_f, "J");
  detail::require_positive("ConstrainedGains.e_vfn_limit_n_s", e_vfn_limit_n_s, "N·s");
  if (!std::isfinite(xi_hat_0)) {
    throw ConfigError("ConstrainedGains.xi_hat_0 = " + std::to_string(xi_hat_0) +
                      " is invalid: it must be finite (e.g. 0)");
  }
}

ConstrainedMotionLaw::ConstrainedMotionLaw(const ConstrainedGains& gains)
    : gains_(gains), xi_hat_(gains.xi_hat_0) {
  gains_.validate();
}

LawOutput ConstrainedMotionLaw::compute(const Measurement& m, const JointReference& ref,
                                        const Vector3& beta_hat,
                                        const StraightConstraint& constraint) noexcept {
  LawOutput out;
  if (!m.q_rad.allFinite() || !m.qdot_rad_s.allFinite() || !std::isfinite(m.f_n_n) ||
      !ref.q_d_rad.allFinite() || !ref.qdot_d_rad_s.allFinite() ||
      !ref.qddot_d_rad_s2.allFinite() || !beta_hat.allFinite() || !std::isfinite(m.period_s)) {
    return out;
  }
  const Vector2& q = m.q_rad;
  const Vector2& qdot = m.qdot_rad_s;
  const double f_nd = gains_.f_nd_n;
  const double beta_f = gains_.beta_f;

  // e_fn = f_n − f_nd, e_vfn = ∫ e_fn (explicit Euler, clamped).
  const double e_fn = m.f_n_n - f_nd;
  if (m.period_s > 0.0) {
    e_vfn_ = std::clamp(e_vfn_ + m.period_s * e_fn, -gains_.e_vfn_limit_n_s,
                        gains_.e_vfn_limit_n_s);
  }

  const Matrix2 Q_phi = constraint.Q_phi(q);
  const Matrix2 Q_phi_dot = constraint.Q_phi_dot(q, qdot);
  const Vector2 v = constraint.v(q);
  const Vector2 v_prime = constraint.v_prime(q);
  const Vector2 v_bar = constraint.v_bar(q);
  const Vector2 v_bar_dot = constraint.v_bar_dot(q, qdot);

  const Vector2 e = q - ref.q_d_rad;
  const Vector2 e_dot = qdot - ref.qdot_d_rad_s;
  const Vector2 w = ref.qdot_d_rad_s - gains_.Lambda_p * e;
  const Vector2 qdot_r = Q_phi * w + beta_f * v_bar * e_vfn_;
  const Vector2 qddot_r = Q_phi * (ref.qddot_d_rad_s2 - gains_.Lambda_p * e_dot) + Q_phi_dot * w +
                          beta_f * v_bar * e_fn + beta_f * v_bar_dot * e_vfn_;
  const Vector2 e_v = qdot - qdot_r;

  const Matrix2 M = mass_matrix(q, beta_hat);
  const Matrix2 C = coriolis_matrix(q, qdot, beta_hat, gains_.coriolis);
  // Eq. 32
  out.tau_nm = M * qddot_r + C * qdot_r - gains_.F_v * e_v - v * f_nd - v_prime * (xi_hat_ * m.f_n_n);
  out.e_rad = e;
  out.e_v_rad_s = e_v;
  out.qdot_r_rad_s = qdot_r;
  out.qddot_r_rad_s2 = qddot_r;
  out.e_fn_n = e_fn;
  out.e_vfn_n_s = e_vfn_;

  // Eq. 33 (re-derived sign and argument, see header): ξ̂̇ = Γ_f⁻¹ v'ᵀ e_v f_n.
  if (gains_.adapt_xi && m.period_s > 0.0) {
    xi_hat_ += m.period_s * (v_prime.dot(e_v) * m.f_n_n) / gains_.Gamma_f;
  }
  return out;
}

}  // namespace hil::control
