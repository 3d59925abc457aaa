#include "control/fivebar_kinematics.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "control/control_error.hpp"

namespace hil::control {
namespace {

void check_length(const char* name, double v) {
  if (!(std::isfinite(v) && v > 0.0 && v <= 10.0))
    throw ConfigError(std::string("FivebarGeometry.") + name + " = " + std::to_string(v) +
                      " m is invalid: it must be finite and in (0, 10] m");
}

std::string point_text(const Vector2& p) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "(%.4f, %.4f) m", p[0], p[1]);
  return buf;
}

}  // namespace

void FivebarGeometry::validate() const {
  check_length("l1_m", l1_m);
  check_length("l2_m", l2_m);
  check_length("l3_m", l3_m);
  check_length("l4_m", l4_m);
}

FivebarKinematics::FivebarKinematics(const FivebarGeometry& geometry) : g_(geometry) { g_.validate(); }

Vector2 FivebarKinematics::forward(const Vector2& q) const noexcept {
  return {g_.l1_m * std::cos(q[0]) - g_.l4_m * std::cos(q[1]), g_.l1_m * std::sin(q[0]) - g_.l4_m * std::sin(q[1])};
}

bool FivebarKinematics::inverse(const Vector2& p, Vector2& q_rad) const noexcept {
  if (!p.allFinite()) return false;
  const double l1 = g_.l1_m, l4 = g_.l4_m, r = p.norm();
  if (r < std::abs(l1 - l4) || r > l1 + l4 || r == 0.0) return false;
  const double c = std::clamp((r * r + l1 * l1 - l4 * l4) / (2.0 * l1 * r), -1.0, 1.0);
  const double q1 = std::atan2(p[1], p[0]) + std::acos(c);
  // l4 e(q2) = l1 e(q1) − p
  const double q2 = std::atan2(l1 * std::sin(q1) - p[1], l1 * std::cos(q1) - p[0]);
  q_rad = Vector2(q1, q2);
  return true;
}

Matrix2 FivebarKinematics::jacobian(const Vector2& q) const noexcept {
  Matrix2 J;
  J << -g_.l1_m * std::sin(q[0]), g_.l4_m * std::sin(q[1]), g_.l1_m * std::cos(q[0]), -g_.l4_m * std::cos(q[1]);
  return J;
}

Matrix2 FivebarKinematics::jacobian_dot(const Vector2& q, const Vector2& qd) const noexcept {
  Matrix2 Jd;
  Jd << -g_.l1_m * std::cos(q[0]) * qd[0], g_.l4_m * std::cos(q[1]) * qd[1], -g_.l1_m * std::sin(q[0]) * qd[0],
      g_.l4_m * std::sin(q[1]) * qd[1];
  return Jd;
}

double FivebarKinematics::jacobian_determinant_eq9(const Vector2& q) const noexcept {
  return g_.l1_m * g_.l4_m * std::sin(q[1] - q[0]);
}

void FivebarKinematics::check_path(const Vector2& a, const Vector2& b, double margin_rad,
                                   const std::string& what) const {
  if (!(std::isfinite(margin_rad) && margin_rad >= 0.0 && margin_rad < M_PI / 2))
    throw ConfigError(what + ": singularity margin " + std::to_string(margin_rad) + " rad must be in [0, π/2)");
  const int n = std::max(1, static_cast<int>(std::ceil((b - a).norm() / 0.0005)));
  for (int i = 0; i <= n; ++i) {
    const Vector2 p = a + (b - a) * (static_cast<double>(i) / n);
    Vector2 q;
    if (!inverse(p, q)) throw ConfigError(what + ": the point " + point_text(p) + " is out of the arm's reach");
    const double s = std::sin(q[1] - q[0]);
    if (s < std::sin(margin_rad)) {
      char buf[200];
      std::snprintf(buf, sizeof buf,
                    ": the point %s comes within the singularity margin: q2 - q1 = %.3f rad, sin = %.4f < "
                    "sin(margin %.3f rad) = %.4f",
                    point_text(p).c_str(), q[1] - q[0], s, margin_rad, std::sin(margin_rad));
      throw ConfigError(what + buf);
    }
  }
}

}  // namespace hil::control
