#include "control/elastic_arm_model.hpp"

#include <Eigen/LU>
#include <cmath>
#include <string>

#include "control/arm2link_dynamics.hpp"
#include "control/control_error.hpp"

namespace hil::control {
namespace {

void check(const char* name, double value, bool allow_zero) {
  const bool ok = std::isfinite(value) && (allow_zero ? value >= 0.0 : value > 0.0);
  if (!ok)
    throw ConfigError(std::string("ElasticArmParams.") + name + " = " + std::to_string(value) +
                      " is invalid: it must be finite and " + (allow_zero ? ">= 0" : "> 0"));
}

// Link 1 with motor 2 at the elbow, link 2 with the tool at the tip, each as
// one body: mass, CoM distance and inertia about the lumped CoM (parallel axes).
Arm2LinkInertia lumped(const ElasticArmParams& p) {
  Arm2LinkInertia in;
  in.m1_kg = p.m1_kg + p.motor_mass_kg;
  in.lc1_m = (p.m1_kg * p.lc1_m + p.motor_mass_kg * p.l1_m) / in.m1_kg;
  in.I1_kgm2 = p.I1_kgm2 + p.m1_kg * std::pow(p.lc1_m - in.lc1_m, 2) + p.motor_mass_kg * std::pow(p.l1_m - in.lc1_m, 2);
  in.m2_kg = p.m2_kg + p.tool_mass_kg;
  in.lc2_m = (p.m2_kg * p.lc2_m + p.tool_mass_kg * p.l2_m) / in.m2_kg;
  in.I2_kgm2 = p.I2_kgm2 + p.m2_kg * std::pow(p.lc2_m - in.lc2_m, 2) + p.tool_inertia_kgm2 +
               p.tool_mass_kg * std::pow(p.l2_m - in.lc2_m, 2);
  return in;
}

}  // namespace

void ElasticArmParams::validate() const {
  check("l1_m", l1_m, false);
  check("l2_m", l2_m, false);
  check("lc1_m", lc1_m, true);
  check("lc2_m", lc2_m, true);
  check("m1_kg", m1_kg, false);
  check("m2_kg", m2_kg, false);
  check("I1_kgm2", I1_kgm2, false);
  check("I2_kgm2", I2_kgm2, false);
  check("motor_mass_kg", motor_mass_kg, true);
  check("tool_mass_kg", tool_mass_kg, true);
  check("tool_inertia_kgm2", tool_inertia_kgm2, true);
  check("reduction", reduction, false);
  check("rotor_inertia_kgm2", rotor_inertia_kgm2, false);
  check("stiffness_nm_rad[0]", stiffness_nm_rad[0], false);
  check("stiffness_nm_rad[1]", stiffness_nm_rad[1], false);
  check("gravity_m_s2", gravity_m_s2, true);
}

ElasticArmModel::ElasticArmModel(const ElasticArmParams& params)
    : p_((params.validate(), params)), kin_(Arm2LinkGeometry{params.l1_m, params.l2_m}) {
  const Arm2LinkInertia in = lumped(p_);
  beta_ = inertial_parameters(kin_.geometry(), in);
  rotor_ = Vector2::Constant(p_.rotor_inertia_kgm2 * p_.reduction * p_.reduction);
  g1_ = p_.gravity_m_s2 * (in.m1_kg * in.lc1_m + in.m2_kg * p_.l1_m);
  g2_ = p_.gravity_m_s2 * in.m2_kg * in.lc2_m;
}

Matrix2 ElasticArmModel::link_inertia(const Vector2& q1) const noexcept { return mass_matrix(q1, beta_); }

Matrix2 ElasticArmModel::coriolis(const Vector2& q1, const Vector2& q1d) const noexcept {
  return coriolis_matrix(q1, q1d, beta_, CoriolisForm::kChristoffel);
}

Vector2 ElasticArmModel::gravity(const Vector2& q1) const noexcept {
  const double c1 = std::cos(q1[0]), c12 = std::cos(q1[0] + q1[1]);
  return {g1_ * c1 + g2_ * c12, g2_ * c12};
}

Vector2 ElasticArmModel::link_acceleration(const Vector2& q1, const Vector2& q1d, const Vector2& z,
                                           const Vector2& f_W) const noexcept {
  const Vector2 rhs = spring_torque(z) + kin_.jacobian(q1).transpose() * f_W - coriolis(q1, q1d) * q1d - gravity(q1);
  return link_inertia(q1).lu().solve(rhs);  // Eq. 1
}

Vector2 ElasticArmModel::rotor_bz(const Vector2& q1, const Vector2& q1d) const noexcept {
  return -rotor_.cwiseProduct(link_inertia(q1).lu().solve(coriolis(q1, q1d) * q1d));  // Eq. 3
}

Vector2 ElasticArmModel::rotor_gz(const Vector2& q1, const Vector2& z) const noexcept {
  const Vector2 kz = spring_torque(z);
  return rotor_.cwiseProduct(link_inertia(q1).lu().solve(kz - gravity(q1))) + kz;  // Eq. 3
}

Vector2 ElasticArmModel::deflection_acceleration(const Vector2& q1, const Vector2& q1d, const Vector2& z,
                                                 const Vector2& u, const Vector2& f_W) const noexcept {
  // Eq. 2 with the contact force's share of q̈1: J z̈ = u − B_z − G_z − J B⁻¹ J_Aᵀ f.
  const Vector2 jf = rotor_.cwiseProduct(link_inertia(q1).lu().solve(kin_.jacobian(q1).transpose() * f_W));
  return (u - rotor_bz(q1, q1d) - rotor_gz(q1, z) - jf).cwiseQuotient(rotor_);
}

}  // namespace hil::control
