#include "control/straight_constraint.hpp"

#include <cmath>
#include <string>

#include "control/control_error.hpp"

namespace hil::control {

void StraightConstraintParams::validate() const {
  if (!surface_point_m.allFinite()) {
    throw ConfigError("StraightConstraintParams.surface_point_m = (" +
                      std::to_string(surface_point_m(0)) + ", " +
                      std::to_string(surface_point_m(1)) + ") m is not finite");
  }
  if (tangent_sign != 1.0 && tangent_sign != -1.0) {
    throw ConfigError("StraightConstraintParams.tangent_sign = " + std::to_string(tangent_sign) +
                      " is invalid: it must be +1 (t = (1, 0), docs/cells/pagilla.md) or -1");
  }
  if (!normal.allFinite() || normal.norm() < 1e-9) {
    throw ConfigError("StraightConstraintParams.normal = (" + std::to_string(normal(0)) +
                      ", " + std::to_string(normal(1)) +
                      ") is invalid: it must be a finite non-zero vector "
                      "(the outward normal of the workpiece, docs/cells/pagilla.md (0, -1))");
  }
}

StraightConstraint::StraightConstraint(const Arm2LinkKinematics& kinematics,
                                       const StraightConstraintParams& params)
    : kin_(kinematics) {
  params.validate();
  n_ = params.normal.normalized();
  t_ = params.tangent_sign * Vector2(-n_(1), n_(0));
  x_s_ = params.surface_point_m;
  x_s_nominal_ = params.surface_point_m;
}

double StraightConstraint::phi(const Vector2& x) const noexcept {
  return -n_.dot(x - x_s_);
}

double StraightConstraint::phi_q(const Vector2& q) const noexcept {
  return phi(kin_.forward(q));
}

bool StraightConstraint::set_surface_point(const Vector2& x) noexcept {
  if (!x.allFinite()) return false;
  x_s_ = x;
  return true;
}

double StraightConstraint::offset_from_nominal_m() const noexcept {
  return n_.dot(x_s_ - x_s_nominal_);
}

Vector2 StraightConstraint::project_point(const Vector2& x) const noexcept {
  return x + phi(x) * n_;
}

Vector2 StraightConstraint::tangential_part(const Vector2& w) const noexcept {
  return w - n_.dot(w) * n_;
}

Vector2 StraightConstraint::dphi_dq(const Vector2& q) const noexcept {
  return kin_.jacobian(q).transpose() * grad_phi();
}

Matrix2 StraightConstraint::P_phi(const Vector2& q) const noexcept {
  const Vector2 a = dphi_dq(q);
  const double a2 = a.squaredNorm();
  if (a2 < 1e-18) return Matrix2::Zero();
  return a * a.transpose() / a2;
}

Matrix2 StraightConstraint::Q_phi(const Vector2& q) const noexcept {
  return Matrix2::Identity() - P_phi(q);
}

Matrix2 StraightConstraint::P_phi_dot(const Vector2& q, const Vector2& qd) const noexcept {
  const Vector2 a = dphi_dq(q);
  const Vector2 ad = kin_.jacobian_dot(q, qd).transpose() * grad_phi();
  const double a2 = a.squaredNorm();
  if (a2 < 1e-18) return Matrix2::Zero();
  return (ad * a.transpose() + a * ad.transpose()) / a2 -
         2.0 * a.dot(ad) * (a * a.transpose()) / (a2 * a2);
}

Matrix2 StraightConstraint::Q_phi_dot(const Vector2& q, const Vector2& qd) const noexcept {
  return -P_phi_dot(q, qd);
}

Vector2 StraightConstraint::v(const Vector2& q) const noexcept {
  return kin_.jacobian(q).transpose() * n_;
}

Vector2 StraightConstraint::v_prime(const Vector2& q) const noexcept {
  return kin_.jacobian(q).transpose() * t_;
}

Vector2 StraightConstraint::v_bar(const Vector2& q) const noexcept {
  const Vector2 vv = v(q);
  const double v2 = vv.squaredNorm();
  if (v2 < 1e-18) return Vector2::Zero();
  return vv / v2;
}

Vector2 StraightConstraint::v_bar_dot(const Vector2& q, const Vector2& qd) const noexcept {
  const Vector2 vv = v(q);
  const Vector2 vd = kin_.jacobian_dot(q, qd).transpose() * n_;
  const double v2 = vv.squaredNorm();
  if (v2 < 1e-18) return Vector2::Zero();
  return vd / v2 - 2.0 * vv.dot(vd) * vv / (v2 * v2);
}

double StraightConstraint::normal_velocity(const Vector2& q, const Vector2& qd) const noexcept {
  return n_.dot(kin_.jacobian(q) * qd);
}

double StraightConstraint::tangential_velocity(const Vector2& q,
                                               const Vector2& qd) const noexcept {
  return t_.dot(kin_.jacobian(q) * qd);
}

}  // namespace hil::control
