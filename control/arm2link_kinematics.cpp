#include "control/arm2link_kinematics.hpp"

#include <cmath>
#include <string>

#include <Eigen/LU>

#include "control/control_error.hpp"

namespace hil::control {

namespace {
void check_length(const char* name, double value) {
  if (!std::isfinite(value) || value <= 0.0 || value > 10.0) {
    throw ConfigError(std::string("Arm2LinkGeometry.") + name + " = " +
                      std::to_string(value) +
                      " m is invalid: it must be a finite length in (0, 10] m");
  }
}
}  // namespace

void Arm2LinkGeometry::validate() const {
  check_length("l1_m", l1_m);
  check_length("l2_m", l2_m);
}

Arm2LinkKinematics::Arm2LinkKinematics(const Arm2LinkGeometry& geometry)
    : geometry_(geometry) {
  geometry_.validate();
}

Vector2 Arm2LinkKinematics::forward(const Vector2& q) const noexcept {
  const double l1 = geometry_.l1_m, l2 = geometry_.l2_m;
  const double q12 = q(0) + q(1);
  return {l1 * std::cos(q(0)) + l2 * std::cos(q12),
          l1 * std::sin(q(0)) + l2 * std::sin(q12)};
}

bool Arm2LinkKinematics::inverse(const Vector2& x, Elbow elbow,
                                 Vector2& q) const noexcept {
  const double l1 = geometry_.l1_m, l2 = geometry_.l2_m;
  if (!x.allFinite()) return false;
  const double r2 = x.squaredNorm();
  const double c2 = (r2 - l1 * l1 - l2 * l2) / (2.0 * l1 * l2);
  if (c2 > 1.0 + 1e-12 || c2 < -1.0 - 1e-12) return false;
  const double c2c = std::fmin(1.0, std::fmax(-1.0, c2));
  double s2 = std::sqrt(std::fmax(0.0, 1.0 - c2c * c2c));
  if (elbow == Elbow::kNegative) s2 = -s2;
  const double q2 = std::atan2(s2, c2c);
  const double q1 = std::atan2(x(1), x(0)) - std::atan2(l2 * s2, l1 + l2 * c2c);
  q = {std::remainder(q1, 2.0 * M_PI), q2};
  return true;
}

Matrix2 Arm2LinkKinematics::jacobian(const Vector2& q) const noexcept {
  const double l1 = geometry_.l1_m, l2 = geometry_.l2_m;
  const double s1 = std::sin(q(0)), c1 = std::cos(q(0));
  const double s12 = std::sin(q(0) + q(1)), c12 = std::cos(q(0) + q(1));
  Matrix2 J;
  J << -l1 * s1 - l2 * s12, -l2 * s12,  //
      l1 * c1 + l2 * c12, l2 * c12;
  return J;
}

Matrix2 Arm2LinkKinematics::jacobian_dot(const Vector2& q,
                                         const Vector2& qd) const noexcept {
  const double l1 = geometry_.l1_m, l2 = geometry_.l2_m;
  const double s1 = std::sin(q(0)), c1 = std::cos(q(0));
  const double s12 = std::sin(q(0) + q(1)), c12 = std::cos(q(0) + q(1));
  const double w12 = qd(0) + qd(1);
  Matrix2 Jd;
  Jd << -l1 * c1 * qd(0) - l2 * c12 * w12, -l2 * c12 * w12,  //
      -l1 * s1 * qd(0) - l2 * s12 * w12, -l2 * s12 * w12;
  return Jd;
}

bool Arm2LinkKinematics::joint_reference(const Vector2& x, const Vector2& xd,
                                         const Vector2& xdd, Elbow elbow,
                                         JointReference& out,
                                         double min_abs_sin_q2) const noexcept {
  Vector2 q;
  if (!inverse(x, elbow, q)) return false;
  if (!xd.allFinite() || !xdd.allFinite()) return false;
  if (std::fabs(std::sin(q(1))) < min_abs_sin_q2) return false;
  const Matrix2 J = jacobian(q);
  const Matrix2 Jinv = J.inverse();
  const Vector2 qd = Jinv * xd;
  const Vector2 qdd = Jinv * (xdd - jacobian_dot(q, qd) * qd);
  out.q_d_rad = q;
  out.qdot_d_rad_s = qd;
  out.qddot_d_rad_s2 = qdd;
  return true;
}

}  // namespace hil::control
