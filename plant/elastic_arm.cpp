#include "plant/elastic_arm.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include <Eigen/LU>

#include "drivers/config/toml_section.hpp"
#include "plant/planar_body.hpp"
#include "plant/plant_error.hpp"

namespace hil::plant {
namespace {

void require(bool ok, const std::string& what) { require_robot(ok, what); }
bool finite_pos(double v) { return std::isfinite(v) && v > 0.0; }
bool finite_nonneg(double v) { return std::isfinite(v) && v >= 0.0; }

// Gravity coefficients: g1 = a c1 + b c12, g2 = b c12.
struct GravityCoefficients {
  double a, b;
};

GravityCoefficients gravity_coefficients(const ElasticArmParams& p) noexcept {
  const PlanarLinkMass l1 = p.link1_lumped(), l2 = p.link2_lumped();
  return {p.gravity_m_s2 * (l1.m_kg * l1.lc_m + l2.m_kg * p.l1_m), p.gravity_m_s2 * l2.m_kg * l2.lc_m};
}

// ∂g1/∂q1.
Eigen::Matrix2d gravity_jacobian(const ElasticArmParams& p, const Eigen::Vector2d& q1) noexcept {
  const auto [a, b] = gravity_coefficients(p);
  const double s1 = std::sin(q1(0)), s12 = std::sin(q1(0) + q1(1));
  Eigen::Matrix2d G;
  G << -a * s1 - b * s12, -b * s12, -b * s12, -b * s12;
  return G;
}

Eigen::Vector2d perp(const Eigen::Vector2d& v) { return {-v.y(), v.x()}; }

}  // namespace

PlanarLinkMass ElasticArmParams::link1_lumped() const noexcept {
  const double m = m1_kg + motor_mass_kg;
  const double lc = (m1_kg * lc1_m + motor_mass_kg * l1_m) / m;
  const double I = I1_kgm2 + m1_kg * (lc1_m - lc) * (lc1_m - lc) + motor_mass_kg * (l1_m - lc) * (l1_m - lc);
  return {m, lc, I};
}

PlanarLinkMass ElasticArmParams::link2_lumped() const noexcept {
  const double m = m2_kg + tool_mass_kg;
  const double lc = (m2_kg * lc2_m + tool_mass_kg * l2_m) / m;
  const double I = I2_kgm2 + m2_kg * (lc2_m - lc) * (lc2_m - lc) + tool_inertia_kgm2 +
                   tool_mass_kg * (l2_m - lc) * (l2_m - lc);
  return {m, lc, I};
}

void ElasticArmParams::validate() const {
  require(finite_pos(l1_m) && finite_pos(l2_m), "elastic2link link lengths must be > 0 (l1 = " +
                                                    std::to_string(l1_m) + ", l2 = " + std::to_string(l2_m) + ")");
  require(finite_pos(m1_kg) && finite_pos(m2_kg), "elastic2link link masses must be > 0");
  require(finite_pos(I1_kgm2) && finite_pos(I2_kgm2), "elastic2link link inertias must be > 0");
  require(finite_nonneg(lc1_m) && lc1_m <= l1_m && finite_nonneg(lc2_m) && lc2_m <= l2_m,
          "elastic2link centres of mass must lie on their links");
  require(finite_nonneg(motor_mass_kg) && finite_nonneg(tool_mass_kg) && finite_nonneg(tool_inertia_kgm2),
          "elastic2link motor and tool mass / inertia must be >= 0");
  require(finite_pos(reduction), "elastic2link reduction must be > 0 (got " + std::to_string(reduction) + ")");
  require(finite_pos(rotor_inertia_kgm2), "elastic2link rotor inertia must be > 0");
  require(finite_nonneg(gravity_m_s2), "elastic2link gravity must be >= 0 (got " + std::to_string(gravity_m_s2) + ")");
  require(finite_nonneg(brake_torque_nm), "elastic2link brake torque must be >= 0");
  for (int j = 0; j < 2; ++j) {
    const std::string joint = " (joint " + std::to_string(j + 1) + ")";
    require(finite_pos(stiffness_nm_per_rad[j]), "elastic2link stiffness must be > 0" + joint);
    require(finite_nonneg(spring_damping_nm_s_per_rad[j]), "elastic2link spring damping must be >= 0" + joint);
    require(finite_nonneg(viscous_friction_nm_s_per_rad[j]), "elastic2link viscous friction must be >= 0" + joint);
    require(finite_nonneg(coulomb_friction_nm[j]), "elastic2link Coulomb friction must be >= 0" + joint);
  }
}

Eigen::Matrix2d elastic_link_inertia(const ElasticArmParams& p, const Eigen::Vector2d& q1) noexcept {
  const PlanarLinkMass a = p.link1_lumped(), b = p.link2_lumped();
  const double p1 = a.m_kg * a.lc_m * a.lc_m + a.I_kgm2 + b.m_kg * (p.l1_m * p.l1_m + b.lc_m * b.lc_m) + b.I_kgm2;
  const double p2 = b.m_kg * b.lc_m * b.lc_m + b.I_kgm2;
  const double p3 = b.m_kg * p.l1_m * b.lc_m;
  const double c2 = std::cos(q1(1));
  Eigen::Matrix2d B;
  B << p1 + 2.0 * p3 * c2, p2 + p3 * c2, p2 + p3 * c2, p2;
  return B;
}

Eigen::Vector2d elastic_coriolis_torque(const ElasticArmParams& p, const Eigen::Vector2d& q1,
                                        const Eigen::Vector2d& q1d) noexcept {
  const PlanarLinkMass b = p.link2_lumped();
  const double h = b.m_kg * p.l1_m * b.lc_m * std::sin(q1(1));
  return {-h * (2.0 * q1d(0) * q1d(1) + q1d(1) * q1d(1)), h * q1d(0) * q1d(0)};
}

Eigen::Vector2d elastic_gravity_torque(const ElasticArmParams& p, const Eigen::Vector2d& q1) noexcept {
  const auto [a, b] = gravity_coefficients(p);
  const double c12 = std::cos(q1(0) + q1(1));
  return {a * std::cos(q1(0)) + b * c12, b * c12};
}

Eigen::Matrix2d elastic_jacobian(const ElasticArmParams& p, const Eigen::Vector2d& q1) noexcept {
  const double s1 = std::sin(q1(0)), c1 = std::cos(q1(0));
  const double s12 = std::sin(q1(0) + q1(1)), c12 = std::cos(q1(0) + q1(1));
  Eigen::Matrix2d J;
  J << -p.l1_m * s1 - p.l2_m * s12, -p.l2_m * s12, p.l1_m * c1 + p.l2_m * c12, p.l2_m * c12;
  return J;
}

Eigen::Vector2d elastic_tool_position(const ElasticArmParams& p, const Eigen::Vector2d& q1) noexcept {
  const double a = q1(0), b = q1(0) + q1(1);
  return {p.l1_m * std::cos(a) + p.l2_m * std::cos(b), p.l1_m * std::sin(a) + p.l2_m * std::sin(b)};
}

Eigen::Vector2d elastic_static_links(const ElasticArmParams& p, const Eigen::Vector2d& q2) noexcept {
  const Eigen::Vector2d K(p.stiffness_nm_per_rad[0], p.stiffness_nm_per_rad[1]);
  Eigen::Vector2d q1 = q2;
  // F(q1) = K (q2 − q1) − g1(q1) = 0; Newton, ∂F/∂q1 = −(K + ∂g1/∂q1).
  // K⁻¹ ∂g1/∂q1 ~ 1e-3: converges to rounding in 3–4 steps.
  for (int i = 0; i < 8; ++i) {
    const Eigen::Vector2d F = K.cwiseProduct(q2 - q1) - elastic_gravity_torque(p, q1);
    const Eigen::Matrix2d dF = Eigen::Matrix2d(K.asDiagonal()) + gravity_jacobian(p, q1);
    const Eigen::Vector2d step = dF.lu().solve(F);
    q1 += step;
    if (step.cwiseAbs().maxCoeff() < 1e-15) break;
  }
  return q1;
}

std::array<double, 2> elastic_inverse_kinematics(double x, double y, bool elbow_positive, const ElasticArmParams& p) {
  const double l1 = p.l1_m, l2 = p.l2_m;
  const double c2 = (x * x + y * y - l1 * l1 - l2 * l2) / (2.0 * l1 * l2);
  if (!(c2 >= -1.0 && c2 <= 1.0)) {
    using config::toml_detail::fmt;
    throw PlantConfigError("robot.start_tool_m: (" + fmt(x) + ", " + fmt(y) + ") m is outside the reach " +
                           fmt(std::abs(l1 - l2)) + ".." + fmt(l1 + l2) + " m of the elastic2link arm");
  }
  const double q12 = (elbow_positive ? 1.0 : -1.0) * std::acos(c2);
  const double q11 = std::atan2(y, x) - std::atan2(l2 * std::sin(q12), l1 + l2 * std::cos(q12));
  return {q11, q12};
}

// --- kinematics in motor angles ----------------------------------------------

Eigen::Vector2d ElasticKinematics::motor_angles_for_links(const Eigen::Vector2d& q1) const noexcept {
  const Eigen::Vector2d K(params_.stiffness_nm_per_rad[0], params_.stiffness_nm_per_rad[1]);
  return params_.reduction * (q1 + elastic_gravity_torque(params_, q1).cwiseQuotient(K));
}

Eigen::Vector3d ElasticKinematics::tool_position_W(std::span<const double> theta) const {
  const Eigen::Vector2d q1 = elastic_static_links(params_, Eigen::Vector2d(theta[0], theta[1]) / params_.reduction);
  const Eigen::Vector2d p = elastic_tool_position(params_, q1);
  return {p.x(), p.y(), 0.0};
}

std::vector<double> ElasticKinematics::joints_for_tool(const Eigen::Vector3d& p_W,
                                                       std::span<const double> near_theta) const {
  const bool positive = near_theta.size() < 2 || near_theta[1] >= 0.0;
  const auto q = elastic_inverse_kinematics(p_W.x(), p_W.y(), positive, params_);
  Eigen::Vector2d q1(q[0], q[1]);
  if (near_theta.size() >= 2) {
    const Eigen::Vector2d near =
        elastic_static_links(params_, Eigen::Vector2d(near_theta[0], near_theta[1]) / params_.reduction);
    for (int j = 0; j < 2; ++j) q1(j) = near(j) + wrap_pi(q1(j) - near(j));
  }
  const Eigen::Vector2d theta = motor_angles_for_links(q1);
  return {theta(0), theta(1)};
}

Eigen::MatrixXd ElasticKinematics::tool_jacobian_W(std::span<const double> theta) const {
  const Eigen::Vector2d q1 = elastic_static_links(params_, Eigen::Vector2d(theta[0], theta[1]) / params_.reduction);
  Eigen::MatrixXd J = Eigen::MatrixXd::Zero(3, 2);
  J.topRows<2>() = elastic_jacobian(params_, q1) / params_.reduction;
  return J;
}

// --- the ODE model -----------------------------------------------------------

ElasticArm::ElasticArm(dWorldID world, const ElasticArmParams& params) : world_(world), params_(params) {
  params_.validate();
  dWorldSetGravity(world_, 0.0, -params_.gravity_m_s2, 0.0);
  const PlanarLinkMass a = params_.link1_lumped(), b = params_.link2_lumped();
  link1_ = dBodyCreate(world_);
  set_planar_mass(link1_, a.m_kg, a.I_kgm2);
  link2_ = dBodyCreate(world_);
  set_planar_mass(link2_, b.m_kg, b.I_kgm2);
  for (dBodyID body : {link1_, link2_}) {
    dBodySetAutoDisableFlag(body, 0);
    dBodySetGyroscopicMode(body, 0);
  }
  // Built at q1 = 0 (both links along +x); hinge angles are measured from here.
  dBodySetPosition(link1_, a.lc_m, 0.0, 0.0);
  dBodySetPosition(link2_, params_.l1_m + b.lc_m, 0.0, 0.0);
  hinge1_ = dJointCreateHinge(world_, nullptr);
  dJointAttach(hinge1_, link1_, nullptr);
  dJointSetHingeAnchor(hinge1_, 0.0, 0.0, 0.0);
  dJointSetHingeAxis(hinge1_, 0.0, 0.0, 1.0);
  hinge2_ = dJointCreateHinge(world_, nullptr);
  dJointAttach(hinge2_, link2_, link1_);
  dJointSetHingeAnchor(hinge2_, params_.l1_m, 0.0, 0.0);
  dJointSetHingeAxis(hinge2_, 0.0, 0.0, 1.0);
  q1_raw_ = {0.0, 0.0};
  const std::array<double, 2> zero{0.0, 0.0};
  set_joint_state(zero, zero);
}

ElasticArm::~ElasticArm() {
  dJointDestroy(hinge2_);
  dJointDestroy(hinge1_);
  dBodyDestroy(link2_);
  dBodyDestroy(link1_);
}

void ElasticArm::set_joint_torques(std::span<const double> tau_nm) noexcept {
  for (std::size_t j = 0; j < kJoints; ++j) tau_m_[j] = j < tau_nm.size() ? tau_nm[j] : 0.0;
}

void ElasticArm::add_tool_force(const Eigen::Vector3d& f_W, const Eigen::Vector3d& p_W) noexcept {
  dBodyAddForceAtPos(link2_, f_W.x(), f_W.y(), f_W.z(), p_W.x(), p_W.y(), p_W.z());
}

void ElasticArm::step(double h) noexcept {
  const auto& p = params_;
  const Eigen::Vector2d z = deflection(), zd = q2d_ - link_rates();
  for (std::size_t j = 0; j < kJoints; ++j)
    tau_spring_(j) = p.stiffness_nm_per_rad[j] * z(j) + p.spring_damping_nm_s_per_rad[j] * zd(j);
  // The springs act between the links as joint torques: K z1 on link 1
  // against the base, K z2 on link 2 with the reaction on link 1 ...
  dBodyAddTorque(link1_, 0.0, 0.0, tau_spring_(0) - tau_spring_(1));
  dBodyAddTorque(link2_, 0.0, 0.0, tau_spring_(1));
  // ... and −K z on the rotors (link side), with the same semi-implicit step
  // ODE takes for the links: velocity from the forces at the step's start,
  // then the position from the new velocity.
  const double N = p.reduction, J = p.rotor_inertia_link_side();
  for (std::size_t j = 0; j < kJoints; ++j) {
    const double u = N * tau_m_[j];
    const double viscous = N * N * p.viscous_friction_nm_s_per_rad[j] * q2d_(j);
    const double v_free = q2d_(j) + h * (u - tau_spring_(j) - viscous) / J;
    const double c = N * (brake_[j] ? std::max(p.brake_torque_nm, p.coulomb_friction_nm[j]) : p.coulomb_friction_nm[j]);
    const double tau_c = std::clamp(J * v_free / h, -c, c);  // implicit: stops the rotor if it can
    q2d_(j) = v_free - h * tau_c / J;
    q2_(j) += h * q2d_(j);
  }
  dWorldStep(world_, h);
  read_links();
  publish();
}

void ElasticArm::read_links() noexcept {
  const double a1 = body_angle(link1_);
  const double a12 = body_angle(link2_);
  const std::array<double, 2> raw{a1, wrap_pi(a12 - a1)};
  for (std::size_t j = 0; j < kJoints; ++j) {
    q1_[j] += wrap_pi(raw[j] - q1_raw_[j]);
    q1_raw_[j] = raw[j];
  }
  const double w1 = dBodyGetAngularVel(link1_)[2];
  const double w2 = dBodyGetAngularVel(link2_)[2];
  q1d_ = {w1, w2 - w1};
}

void ElasticArm::publish() noexcept {
  for (std::size_t j = 0; j < kJoints; ++j) {
    theta_[j] = params_.reduction * q2_(j);
    thetad_[j] = params_.reduction * q2d_(j);
  }
}

void ElasticArm::set_elastic_state(const Eigen::Vector2d& q1, const Eigen::Vector2d& q1d, const Eigen::Vector2d& q2,
                                   const Eigen::Vector2d& q2d) {
  if (!(q1.allFinite() && q1d.allFinite() && q2.allFinite() && q2d.allFinite()))
    throw PlantError("robot: the elastic2link state is not finite");
  const PlanarLinkMass a = params_.link1_lumped(), b = params_.link2_lumped();
  const double q11 = q1(0), q112 = q1(0) + q1(1);
  const double w1 = q1d(0), w12 = q1d(0) + q1d(1);
  const Eigen::Vector2d e1(std::cos(q11), std::sin(q11)), e12(std::cos(q112), std::sin(q112));
  const Eigen::Vector2d c1 = a.lc_m * e1, elbow = params_.l1_m * e1, c2 = elbow + b.lc_m * e12;
  const Eigen::Vector2d v1 = w1 * perp(c1), v2 = w1 * perp(elbow) + w12 * perp(c2 - elbow);
  dMatrix3 R;
  dRFromAxisAndAngle(R, 0, 0, 1, q11);
  dBodySetRotation(link1_, R);
  dBodySetPosition(link1_, c1.x(), c1.y(), 0.0);
  dBodySetLinearVel(link1_, v1.x(), v1.y(), 0.0);
  dBodySetAngularVel(link1_, 0, 0, w1);
  dRFromAxisAndAngle(R, 0, 0, 1, q112);
  dBodySetRotation(link2_, R);
  dBodySetPosition(link2_, c2.x(), c2.y(), 0.0);
  dBodySetLinearVel(link2_, v2.x(), v2.y(), 0.0);
  dBodySetAngularVel(link2_, 0, 0, w12);
  q1_ = {q1(0), q1(1)};
  q1_raw_ = {body_angle(link1_), wrap_pi(body_angle(link2_) - body_angle(link1_))};
  q1d_ = {q1d(0), q1d(1)};
  q2_ = q2;
  q2d_ = q2d;
  tau_spring_.setZero();
  publish();
}

void ElasticArm::set_joint_state(std::span<const double> theta, std::span<const double> thetad) {
  if (theta.size() != kJoints || thetad.size() != kJoints)
    throw PlantError("robot: set_joint_state needs 2 positions and 2 velocities (got " +
                     std::to_string(theta.size()) + " and " + std::to_string(thetad.size()) + ")");
  for (std::size_t j = 0; j < kJoints; ++j)
    if (!std::isfinite(theta[j]) || !std::isfinite(thetad[j]))
      throw PlantError("robot: joint " + std::to_string(j + 1) + " state is not finite");
  const double N = params_.reduction;
  const Eigen::Vector2d q2(theta[0] / N, theta[1] / N), q2d(thetad[0] / N, thetad[1] / N);
  set_elastic_state(elastic_static_links(params_, q2), q2d, q2, q2d);
}

void ElasticArm::set_joint_brakes(std::span<const bool> engaged) noexcept {
  for (std::size_t j = 0; j < kJoints; ++j) brake_[j] = j < engaged.size() && engaged[j];
}

ToolState ElasticArm::tool_state() const noexcept {
  ToolState s;
  const double off = params_.l2_m - params_.link2_lumped().lc_m;
  dVector3 p, v;
  dBodyGetRelPointPos(link2_, off, 0.0, 0.0, p);
  dBodyGetRelPointVel(link2_, off, 0.0, 0.0, v);
  s.p_WT_W = Eigen::Vector3d(p[0], p[1], p[2]);
  s.v_WT_W = Eigen::Vector3d(v[0], v[1], v[2]);
  const dReal* R = dBodyGetRotation(link2_);
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) s.R_WS(r, c) = R[r * 4 + c];
  const dReal* w = dBodyGetAngularVel(link2_);
  s.w_WS_W = Eigen::Vector3d(w[0], w[1], w[2]);
  return s;
}

double ElasticArm::tool_effective_mass_kg(const Eigen::Vector3d& n_W) const noexcept {
  const Eigen::Vector2d n(n_W.x(), n_W.y());
  const Eigen::Vector2d q1 = link_angles();
  const Eigen::Matrix2d J = elastic_jacobian(params_, q1);
  const double inv = n.dot(J * elastic_link_inertia(params_, q1).inverse() * J.transpose() * n);
  return inv > 1e-12 ? 1.0 / inv : 1e12;
}

double ElasticArm::energy_j() const noexcept {
  double e = 0.0;
  const PlanarLinkMass mass[2] = {params_.link1_lumped(), params_.link2_lumped()};
  const dBodyID body[2] = {link1_, link2_};
  for (int k = 0; k < 2; ++k) {
    const dReal* v = dBodyGetLinearVel(body[k]);
    const dReal* w = dBodyGetAngularVel(body[k]);
    const dReal* x = dBodyGetPosition(body[k]);
    e += 0.5 * mass[k].m_kg * (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]) + 0.5 * mass[k].I_kgm2 * w[2] * w[2];
    e += mass[k].m_kg * params_.gravity_m_s2 * x[1];
  }
  const double J = params_.rotor_inertia_link_side();
  const Eigen::Vector2d z = deflection();
  for (std::size_t j = 0; j < kJoints; ++j)
    e += 0.5 * J * q2d_(j) * q2d_(j) + 0.5 * params_.stiffness_nm_per_rad[j] * z(j) * z(j);
  return e;
}

}  // namespace hil::plant
