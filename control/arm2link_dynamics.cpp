#include "control/arm2link_dynamics.hpp"

#include <cmath>
#include <string>

#include "control/control_error.hpp"

namespace hil::control {

namespace {
void check(const char* name, double value, bool allow_zero) {
  const bool ok = std::isfinite(value) && (allow_zero ? value >= 0.0 : value > 0.0);
  if (!ok) {
    throw ConfigError(std::string("Arm2LinkInertia.") + name + " = " +
                      std::to_string(value) + " is invalid: it must be finite and " +
                      (allow_zero ? ">= 0" : "> 0"));
  }
}
}  // namespace

void Arm2LinkInertia::validate() const {
  check("m1_kg", m1_kg, false);
  check("lc1_m", lc1_m, true);
  check("I1_kgm2", I1_kgm2, false);
  check("m2_kg", m2_kg, false);
  check("lc2_m", lc2_m, true);
  check("I2_kgm2", I2_kgm2, false);
}

Vector3 inertial_parameters(const Arm2LinkGeometry& g, const Arm2LinkInertia& in) {
  g.validate();
  in.validate();
  const double p1 = in.m1_kg * in.lc1_m * in.lc1_m + in.I1_kgm2 +
                    in.m2_kg * (g.l1_m * g.l1_m + in.lc2_m * in.lc2_m) + in.I2_kgm2;
  const double p2 = in.m2_kg * in.lc2_m * in.lc2_m + in.I2_kgm2;
  const double p3 = in.m2_kg * g.l1_m * in.lc2_m;
  return {p1, p2, p3};
}

Matrix2 mass_matrix(const Vector2& q, const Vector3& beta) noexcept {
  const double c2 = std::cos(q(1));
  const double p1 = beta(0), p2 = beta(1), p3 = beta(2);
  Matrix2 M;
  M << p1 + 2.0 * p3 * c2, p2 + p3 * c2,  //
      p2 + p3 * c2, p2;
  return M;
}

Matrix2 coriolis_matrix(const Vector2& q, const Vector2& qd, const Vector3& beta,
                        CoriolisForm form) noexcept {
  const double h = beta(2) * std::sin(q(1));  // p3 s2
  Matrix2 C;
  if (form == CoriolisForm::kPaperEq42) {
    C << -2.0 * qd(1) * h, -qd(1) * h,  //
        qd(0) * h, 0.0;
  } else {
    C << -qd(1) * h, -(qd(0) + qd(1)) * h,  //
        qd(0) * h, 0.0;
  }
  return C;
}

Matrix23 regressor(const Vector2& q, const Vector2& qd, const Vector2& qd_r,
                   const Vector2& qdd_r, CoriolisForm form) noexcept {
  const double c2 = std::cos(q(1)), s2 = std::sin(q(1));
  Matrix23 Y;
  // Column p1: M = p1 [[1,0],[0,0]].
  // Column p2: M = p2 [[0,1],[1,1]].
  // Column p3: M = p3 c2 [[2,1],[1,0]], C = p3 s2 · (form).
  double y13, y23;
  if (form == CoriolisForm::kPaperEq42) {
    y13 = c2 * (2.0 * qdd_r(0) + qdd_r(1)) - s2 * qd(1) * (2.0 * qd_r(0) + qd_r(1));
    y23 = c2 * qdd_r(0) + s2 * qd(0) * qd_r(0);
  } else {
    y13 = c2 * (2.0 * qdd_r(0) + qdd_r(1)) -
          s2 * (qd(1) * qd_r(0) + (qd(0) + qd(1)) * qd_r(1));
    y23 = c2 * qdd_r(0) + s2 * qd(0) * qd_r(0);
  }
  Y << qdd_r(0), qdd_r(1), y13,  //
      0.0, qdd_r(0) + qdd_r(1), y23;
  return Y;
}

}  // namespace hil::control
