#include "control/transition_law.hpp"

#include <algorithm>

#include "control/gain_checks.hpp"

namespace hil::control {

void TransitionGains::validate() const {
  detail::require_spd("TransitionGains.F_v", F_v);
  detail::require_positive("TransitionGains.lambda_in", lambda_in, "N·m", true);
  detail::require_positive("TransitionGains.lambda_p", lambda_p, "1/s");
  detail::require_positive("TransitionGains.sgn_boundary_rad_s", sgn_boundary_rad_s, "rad/s", true);
}

TransitionLaw::TransitionLaw(const TransitionGains& gains) : gains_(gains) { gains_.validate(); }

namespace {
double sgn(double x) noexcept { return x > 0.0 ? 1.0 : (x < 0.0 ? -1.0 : 0.0); }
}  // namespace

LawOutput TransitionLaw::compute(const Measurement& m, const JointReference& ref,
                                 const Vector3& beta,
                                 const StraightConstraint& constraint) const noexcept {
  LawOutput out;
  if (!m.q_rad.allFinite() || !m.qdot_rad_s.allFinite() || !ref.q_d_rad.allFinite() ||
      !ref.qdot_d_rad_s.allFinite() || !ref.qddot_d_rad_s2.allFinite() || !beta.allFinite()) {
    return out;
  }
  const Matrix2 P_phi = constraint.P_phi(m.q_rad);
  const Matrix2 Q_phi = Matrix2::Identity() - P_phi;
  const Vector2 e = m.q_rad - ref.q_d_rad;
  const Vector2 e_dot = m.qdot_rad_s - ref.qdot_d_rad_s;
  const Vector2 qdot_r = Q_phi * ref.qdot_d_rad_s - gains_.lambda_p * e;
  const Vector2 qddot_r = ref.qddot_d_rad_s2 - gains_.lambda_p * e_dot;
  const Vector2 e_v = m.qdot_rad_s - qdot_r;
  const Vector2 e_vn = P_phi * e_v;
  const double eps = gains_.sgn_boundary_rad_s;
  auto relay = [eps](double x) { return eps > 0.0 ? std::clamp(x / eps, -1.0, 1.0) : sgn(x); };
  const Vector2 sgn_e_vn(relay(e_vn(0)), relay(e_vn(1)));
  const Matrix23 Y = regressor(m.q_rad, m.qdot_rad_s, qdot_r, qddot_r, gains_.coriolis);

  out.tau_nm = Y * beta - gains_.F_v * e_v - gains_.lambda_in * (P_phi * sgn_e_vn);  // Eq. 25
  out.e_rad = e;
  out.e_v_rad_s = e_v;
  out.qdot_r_rad_s = qdot_r;
  out.qddot_r_rad_s2 = qddot_r;
  return out;
}

}  // namespace hil::control
