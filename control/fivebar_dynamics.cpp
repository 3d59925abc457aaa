#include "control/fivebar_dynamics.hpp"

#include <cmath>
#include <string>

#include "control/control_error.hpp"

namespace hil::control {
namespace {

void check_nonneg(const char* name, double v) {
  if (!(std::isfinite(v) && v >= 0.0))
    throw ConfigError(std::string("FivebarMassParams.") + name + " = " + std::to_string(v) +
                      " is invalid: it must be finite and >= 0");
}

}  // namespace

void FivebarMassParams::validate() const {
  geometry.validate();
  const std::pair<const char*, double> values[] = {
      {"m1_kg", m1_kg},         {"m2_kg", m2_kg},           {"m3_kg", m3_kg},           {"m4_kg", m4_kg},
      {"lc1_m", lc1_m},         {"lc2_m", lc2_m},           {"lc3_m", lc3_m},           {"lc4_m", lc4_m},
      {"I1_kgm2", I1_kgm2},     {"I2_kgm2", I2_kgm2},       {"I3_kgm2", I3_kgm2},       {"I4_kgm2", I4_kgm2},
      {"rotor1_kgm2", rotor1_kgm2}, {"rotor2_kgm2", rotor2_kgm2}, {"end_mass_kg", end_mass_kg},
      {"g_m_s2", g_m_s2},       {"coulomb_nm[0]", coulomb_nm[0]}, {"coulomb_nm[1]", coulomb_nm[1]},
      {"viscous_nms[0]", viscous_nms[0]}, {"viscous_nms[1]", viscous_nms[1]}};
  for (const auto& [name, v] : values) check_nonneg(name, v);
  if (!(std::isfinite(coulomb_smoothing_rad_s) && coulomb_smoothing_rad_s > 0.0))
    throw ConfigError("FivebarMassParams.coulomb_smoothing_rad_s = " + std::to_string(coulomb_smoothing_rad_s) +
                      " is invalid: it must be finite and > 0");
}

FivebarDynamics::FivebarDynamics(const FivebarMassParams& params) : p_(params), kin_(params.geometry) {
  p_.validate();
}

double FivebarDynamics::b() const noexcept {
  const auto& g = p_.geometry;
  return p_.m3_kg * g.l2_m * p_.lc3_m - p_.m4_kg * g.l1_m * p_.lc4_m - p_.end_mass_kg * g.l1_m * g.l4_m;
}

Matrix2 FivebarDynamics::mass_matrix(const Vector2& q) const noexcept {
  const auto& g = p_.geometry;
  const double m11 = p_.I1_kgm2 + p_.m1_kg * p_.lc1_m * p_.lc1_m + p_.I3_kgm2 + p_.m3_kg * p_.lc3_m * p_.lc3_m +
                     p_.m4_kg * g.l1_m * g.l1_m + p_.rotor1_kgm2 + p_.end_mass_kg * g.l1_m * g.l1_m;
  const double m22 = p_.I2_kgm2 + p_.m2_kg * p_.lc2_m * p_.lc2_m + p_.I4_kgm2 + p_.m4_kg * p_.lc4_m * p_.lc4_m +
                     p_.m3_kg * g.l2_m * g.l2_m + p_.rotor2_kgm2 + p_.end_mass_kg * g.l4_m * g.l4_m;
  const double m12 = b() * std::cos(q[1] - q[0]);
  Matrix2 M;
  M << m11, m12, m12, m22;
  return M;
}

Vector2 FivebarDynamics::coriolis(const Vector2& q, const Vector2& qd) const noexcept {
  const double bs = b() * std::sin(q[1] - q[0]);
  return {-bs * qd[1] * qd[1], bs * qd[0] * qd[0]};
}

Vector2 FivebarDynamics::gravity(const Vector2& q) const noexcept {
  const auto& g = p_.geometry;
  const double a1 = p_.m1_kg * p_.lc1_m + p_.m3_kg * p_.lc3_m + p_.m4_kg * g.l1_m + p_.end_mass_kg * g.l1_m;
  const double a2 = p_.m2_kg * p_.lc2_m + p_.m3_kg * g.l2_m - p_.m4_kg * p_.lc4_m - p_.end_mass_kg * g.l4_m;
  return {a1 * p_.g_m_s2 * std::cos(q[0]), a2 * p_.g_m_s2 * std::cos(q[1])};
}

double FivebarDynamics::potential_energy(const Vector2& q) const noexcept {
  // Sum of m_k g (height of CoM_k), written out per body (independent of gravity()).
  const auto& g = p_.geometry;
  const double s1 = std::sin(q[0]), s2 = std::sin(q[1]);
  const double h1 = p_.lc1_m * s1;                 // link 1: O -> A = l1 e1
  const double h2 = p_.lc2_m * s2;                 // link 2: O -> B = l2 e2
  const double h3 = g.l2_m * s2 + p_.lc3_m * s1;   // link 3: B -> along e1
  const double h4 = g.l1_m * s1 - p_.lc4_m * s2;   // link 4: A -> along −e2 towards E
  const double he = g.l1_m * s1 - g.l4_m * s2;     // end point E
  return p_.g_m_s2 * (p_.m1_kg * h1 + p_.m2_kg * h2 + p_.m3_kg * h3 + p_.m4_kg * h4 + p_.end_mass_kg * he);
}

Vector2 FivebarDynamics::friction(const Vector2& qd) const noexcept {
  Vector2 f;
  for (int i = 0; i < 2; ++i)
    f[i] = p_.coulomb_nm[i] * std::tanh(qd[i] / p_.coulomb_smoothing_rad_s) + p_.viscous_nms[i] * qd[i];
  return f;
}

Vector2 FivebarDynamics::balancer_torque(const Vector2& q, double lift_n) const noexcept {
  return kin_.jacobian(q).transpose() * Vector2(0.0, lift_n);
}

}  // namespace hil::control
