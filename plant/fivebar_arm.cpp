#include "plant/fivebar_arm.hpp"

#include <algorithm>
#include <cmath>
#include <string>
#include <utility>

#include <Eigen/LU>

#include "drivers/config/toml_section.hpp"
#include "plant/planar_body.hpp"
#include "plant/plant_error.hpp"

namespace hil::plant {
namespace {

// Shared planar-body helpers: plant/planar_body.hpp.
void require(bool ok, const std::string& what) { require_robot(ok, what); }

Eigen::Vector2d e(double a) noexcept { return {std::cos(a), std::sin(a)}; }
Eigen::Vector2d perp(const Eigen::Vector2d& v) noexcept { return {-v.y(), v.x()}; }

// Pose of one link: CoM, angle of its x axis, CoM velocity, angular velocity.
struct LinkPose {
  Eigen::Vector2d c;
  double angle;
  Eigen::Vector2d v;
  double w;
};

// The four links on the closed chain of (q1, q2), (q̇1, q̇2): the parallelogram
// makes every position explicit (no iteration).
std::array<LinkPose, 4> chain_poses(const FivebarArmParams& p, const Eigen::Vector2d& q, const Eigen::Vector2d& qd) {
  const double lc4 = p.link4_with_end().lc_m;
  const Eigen::Vector2d e1 = e(q(0)), e2 = e(q(1));
  const Eigen::Vector2d de1 = qd(0) * perp(e1), de2 = qd(1) * perp(e2);
  return {{{p.lc1_m * e1, q(0), p.lc1_m * de1, qd(0)},
           {p.lc2_m * e2, q(1), p.lc2_m * de2, qd(1)},
           {p.l2_m * e2 + p.lc3_m * e1, q(0), p.l2_m * de2 + p.lc3_m * de1, qd(0)},
           {p.l1_m * e1 - lc4 * e2, q(1) + kPi, p.l1_m * de1 - lc4 * de2, qd(1)}}};
}

void place(dBodyID b, const LinkPose& s) {
  dMatrix3 R;
  dRFromAxisAndAngle(R, 0, 0, 1, s.angle);
  dBodySetRotation(b, R);
  dBodySetPosition(b, s.c.x(), s.c.y(), 0.0);
  dBodySetLinearVel(b, s.v.x(), s.v.y(), 0.0);
  dBodySetAngularVel(b, 0.0, 0.0, s.w);
}

}  // namespace

PlanarLinkMass FivebarArmParams::link4_with_end() const noexcept {
  const double m = m4_kg + end_mass_kg;
  const double lc = (m4_kg * lc4_m + end_mass_kg * l4_m) / m;
  const double I = I4_kgm2 + m4_kg * (lc4_m - lc) * (lc4_m - lc) + end_mass_kg * (l4_m - lc) * (l4_m - lc);
  return {m, lc, I};
}

void FivebarArmParams::validate() const {
  auto pos = [](double v) { return std::isfinite(v) && v > 0.0; };
  auto nonneg = [](double v) { return std::isfinite(v) && v >= 0.0; };
  require(pos(l1_m) && pos(l2_m) && pos(l3_m) && pos(l4_m), "five-bar link lengths must be > 0");
  require(std::abs(l3_m - l1_m) < 1e-9, "five-bar l3 must equal l1 (a parallelogram; l1 = " + std::to_string(l1_m) +
                                            ", l3 = " + std::to_string(l3_m) + ")");
  require(pos(m1_kg) && pos(m2_kg) && pos(m3_kg) && pos(m4_kg), "five-bar link masses must be > 0");
  require(pos(I1_kgm2) && pos(I2_kgm2) && pos(I3_kgm2) && pos(I4_kgm2), "five-bar link inertias must be > 0");
  require(nonneg(lc1_m) && lc1_m <= l1_m && nonneg(lc2_m) && lc2_m <= l2_m && nonneg(lc3_m) && lc3_m <= l3_m &&
              nonneg(lc4_m) && lc4_m <= l4_m,
          "five-bar centres of mass must lie on their links");
  require(nonneg(end_mass_kg), "end_mass_kg must be >= 0 (got " + std::to_string(end_mass_kg) + ")");
  require(pos(gravity_m_s2), "gravity must be > 0");
  for (int j = 0; j < 2; ++j) {
    const std::string joint = " (joint " + std::to_string(j + 1) + ")";
    require(nonneg(rotor_inertia_kgm2[j]), "rotor inertia must be >= 0" + joint);
    require(nonneg(viscous_friction_nm_s_per_rad[j]), "viscous friction must be >= 0" + joint);
    require(nonneg(coulomb_friction_nm[j]), "Coulomb friction must be >= 0" + joint);
  }
  balancer.validate();
}

Eigen::Matrix2d fivebar_mass_matrix(const FivebarArmParams& p, const Eigen::Vector2d& q) noexcept {
  const PlanarLinkMass l4 = p.link4_with_end();
  const double a = p.m3_kg * p.l2_m * p.lc3_m - l4.m_kg * p.l1_m * l4.lc_m;
  const double m11 = p.I1_kgm2 + p.m1_kg * p.lc1_m * p.lc1_m + p.I3_kgm2 + p.m3_kg * p.lc3_m * p.lc3_m +
                     l4.m_kg * p.l1_m * p.l1_m + p.rotor_inertia_kgm2[0];
  const double m22 = p.I2_kgm2 + p.m2_kg * p.lc2_m * p.lc2_m + l4.I_kgm2 + l4.m_kg * l4.lc_m * l4.lc_m +
                     p.m3_kg * p.l2_m * p.l2_m + p.rotor_inertia_kgm2[1];
  const double m12 = a * std::cos(q(1) - q(0));
  Eigen::Matrix2d M;
  M << m11, m12, m12, m22;
  return M;
}

Eigen::Vector2d fivebar_coriolis_torque(const FivebarArmParams& p, const Eigen::Vector2d& q,
                                        const Eigen::Vector2d& qd) noexcept {
  const PlanarLinkMass l4 = p.link4_with_end();
  const double a = p.m3_kg * p.l2_m * p.lc3_m - l4.m_kg * p.l1_m * l4.lc_m;
  const double s = std::sin(q(1) - q(0));
  return {-a * s * qd(1) * qd(1), a * s * qd(0) * qd(0)};
}

Eigen::Vector2d fivebar_gravity_torque(const FivebarArmParams& p, const Eigen::Vector2d& q) noexcept {
  const PlanarLinkMass l4 = p.link4_with_end();
  const double g = p.gravity_m_s2;
  return {(p.m1_kg * p.lc1_m + p.m3_kg * p.lc3_m + l4.m_kg * p.l1_m) * g * std::cos(q(0)),
          (p.m2_kg * p.lc2_m + p.m3_kg * p.l2_m - l4.m_kg * l4.lc_m) * g * std::cos(q(1))};
}

Eigen::Matrix2d fivebar_jacobian(const FivebarArmParams& p, const Eigen::Vector2d& q) noexcept {
  Eigen::Matrix2d J;
  J << -p.l1_m * std::sin(q(0)), p.l4_m * std::sin(q(1)), p.l1_m * std::cos(q(0)), -p.l4_m * std::cos(q(1));
  return J;
}

Eigen::Vector3d FivebarKinematics::tool_position_W(std::span<const double> q) const {
  return {params_.l1_m * std::cos(q[0]) - params_.l4_m * std::cos(q[1]),
          params_.l1_m * std::sin(q[0]) - params_.l4_m * std::sin(q[1]), 0.0};
}

std::array<double, 2> fivebar_inverse_kinematics(double y, double z, bool sin_positive, const FivebarArmParams& p) {
  const double l1 = p.l1_m, l4 = p.l4_m;
  const double r = std::hypot(y, z);
  const double ca = (l1 * l1 + r * r - l4 * l4) / (2.0 * l1 * r);
  const double cb = (l4 * l4 + r * r - l1 * l1) / (2.0 * l4 * r);
  // Strictly inside: on the boundary sin(q2 − q1) = 0 (Eq. 10, singular).
  if (!(r > 0.0 && std::abs(ca) < 1.0 && std::abs(cb) < 1.0)) {
    using config::toml_detail::fmt;
    throw PlantConfigError("robot.start_tool_m: (" + fmt(y) + ", " + fmt(z) + ") m is outside the five-bar's reach " +
                           fmt(std::abs(l1 - l4)) + ".." + fmt(l1 + l4) + " m (open interval: the ends are singular)");
  }
  const double phi = std::atan2(z, y), alpha = std::acos(ca), beta = std::acos(cb);
  const double sgn = sin_positive ? 1.0 : -1.0;  // sin(q2 − q1) > 0: q1 = φ + α, q2 = φ + π − β
  const double q1 = wrap_pi(phi + sgn * alpha);
  return {q1, q1 + wrap_pi(phi + kPi - sgn * beta - q1)};
}

std::vector<double> FivebarKinematics::joints_for_tool(const Eigen::Vector3d& p_W, std::span<const double> near_q) const {
  const bool positive = near_q.size() < 2 || std::sin(near_q[1] - near_q[0]) >= 0.0;
  const auto q = fivebar_inverse_kinematics(p_W.x(), p_W.y(), positive, params_);
  if (near_q.size() < 2) return {q[0], q[1]};
  return {near_q[0] + wrap_pi(q[0] - near_q[0]), near_q[1] + wrap_pi(q[1] - near_q[1])};
}

Eigen::MatrixXd FivebarKinematics::tool_jacobian_W(std::span<const double> q) const {
  Eigen::MatrixXd J = Eigen::MatrixXd::Zero(3, 2);
  J.topRows<2>() = fivebar_jacobian(params_, Eigen::Vector2d(q[0], q[1]));
  return J;
}

FivebarArm::FivebarArm(dWorldID world, const FivebarArmParams& params)
    : world_(world), params_(params), balancer_((params.validate(), params.balancer)) {
  dWorldSetGravity(world_, 0.0, -params_.gravity_m_s2, 0.0);
  create_bodies();
  create_joints();
  const std::array<double, 2> q0{kPi / 2.0, kPi}, qd0{0.0, 0.0};
  set_joint_state(q0, qd0);
}

void FivebarArm::create_bodies() {
  const auto& p = params_;
  const PlanarLinkMass l4 = p.link4_with_end();
  const std::array<PlanarLinkMass, 4> mass{{{p.m1_kg, p.lc1_m, p.I1_kgm2 + p.rotor_inertia_kgm2[0]},
                                            {p.m2_kg, p.lc2_m, p.I2_kgm2 + p.rotor_inertia_kgm2[1]},
                                            {p.m3_kg, p.lc3_m, p.I3_kgm2},
                                            l4}};
  // The rotors turn with links 1 and 2 about the fixed base axis: a pure
  // inertia added to those links (their mass is carried by the base).
  const auto poses = chain_poses(p, {kPi / 2.0, kPi}, {0.0, 0.0});
  for (std::size_t k = 0; k < 4; ++k) {
    link_[k] = dBodyCreate(world_);
    set_planar_mass(link_[k], mass[k].m_kg, mass[k].I_kgm2);
    dBodySetAutoDisableFlag(link_[k], 0);
    dBodySetGyroscopicMode(link_[k], 0);
    place(link_[k], poses[k]);
  }
}

void FivebarArm::create_joints() {
  const auto& p = params_;
  const Eigen::Vector2d e1 = e(kPi / 2.0), e2 = e(kPi);  // the build pose
  const Eigen::Vector2d A = p.l1_m * e1, B = p.l2_m * e2, C = A + p.l2_m * e2;
  const std::array<std::pair<dBodyID, dBodyID>, 5> bodies{
      {{link_[0], nullptr}, {link_[1], nullptr}, {link_[2], link_[1]}, {link_[3], link_[0]}, {link_[3], link_[2]}}};
  const std::array<Eigen::Vector2d, 5> anchor{Eigen::Vector2d::Zero(), Eigen::Vector2d::Zero(), B, A, C};
  for (std::size_t k = 0; k < 5; ++k) {
    hinge_[k] = dJointCreateHinge(world_, nullptr);
    dJointAttach(hinge_[k], bodies[k].first, bodies[k].second);
    dJointSetHingeAnchor(hinge_[k], anchor[k].x(), anchor[k].y(), 0.0);
    dJointSetHingeAxis(hinge_[k], 0.0, 0.0, 1.0);
  }
  // Coulomb friction of the motor joints: a velocity motor with target 0.
  for (std::size_t j = 0; j < kJoints; ++j) {
    dJointSetHingeParam(hinge_[j], dParamVel, 0.0);
    dJointSetHingeParam(hinge_[j], dParamFMax, p.coulomb_friction_nm[j]);
  }
}

FivebarArm::~FivebarArm() {
  for (dJointID j : hinge_) dJointDestroy(j);
  for (dBodyID b : link_) dBodyDestroy(b);
}

void FivebarArm::set_joint_torques(std::span<const double> tau_nm) noexcept {
  for (std::size_t j = 0; j < kJoints; ++j) tau_[j] = j < tau_nm.size() ? tau_nm[j] : 0.0;
}

void FivebarArm::add_tool_force(const Eigen::Vector3d& f_W, const Eigen::Vector3d& p_W) noexcept {
  dBodyAddForceAtPos(link_[3], f_W.x(), f_W.y(), f_W.z(), p_W.x(), p_W.y(), p_W.z());
}

void FivebarArm::step(double h_s) noexcept {
  const Eigen::Vector3d p_E = tool_state().p_WT_W;
  f_balancer_W_ = balancer_.force_on_end_W(p_E);
  add_tool_force(f_balancer_W_, p_E);
  // Both motors act between the base and their own link (no reaction on a body).
  for (std::size_t j = 0; j < kJoints; ++j)
    dBodyAddTorque(link_[j], 0.0, 0.0, tau_[j] - params_.viscous_friction_nm_s_per_rad[j] * qd_[j]);
  dWorldStep(world_, h_s);
  balancer_.step(h_s, p_E);
  read_state();
}

void FivebarArm::read_state() noexcept {
  for (std::size_t j = 0; j < kJoints; ++j) {
    const double raw = body_angle(link_[j]);
    q_[j] += wrap_pi(raw - q_raw_[j]);
    q_raw_[j] = raw;
    qd_[j] = dBodyGetAngularVel(link_[j])[2];
  }
}

void FivebarArm::set_joint_state(std::span<const double> q_rad, std::span<const double> qd_rad_s) {
  if (q_rad.size() != kJoints || qd_rad_s.size() != kJoints)
    throw PlantError("robot: set_joint_state needs 2 positions and 2 velocities (got " +
                     std::to_string(q_rad.size()) + " and " + std::to_string(qd_rad_s.size()) + ")");
  for (std::size_t j = 0; j < kJoints; ++j)
    if (!std::isfinite(q_rad[j]) || !std::isfinite(qd_rad_s[j]))
      throw PlantError("robot: joint " + std::to_string(j + 1) + " state is not finite");
  const auto poses = chain_poses(params_, {q_rad[0], q_rad[1]}, {qd_rad_s[0], qd_rad_s[1]});
  for (std::size_t k = 0; k < 4; ++k) place(link_[k], poses[k]);
  for (std::size_t j = 0; j < kJoints; ++j) {
    q_[j] = q_rad[j];
    q_raw_[j] = body_angle(link_[j]);
    qd_[j] = qd_rad_s[j];
  }
  balancer_.place_above(tool_state().p_WT_W);
  f_balancer_W_ = balancer_.force_on_end_W(tool_state().p_WT_W);
}

ToolState FivebarArm::tool_state() const noexcept {
  ToolState s;
  const double off = params_.l4_m - params_.link4_with_end().lc_m;  // E from link 4's CoM
  dVector3 p, v;
  dBodyGetRelPointPos(link_[3], off, 0.0, 0.0, p);
  dBodyGetRelPointVel(link_[3], off, 0.0, 0.0, v);
  s.p_WT_W = Eigen::Vector3d(p[0], p[1], p[2]);
  s.v_WT_W = Eigen::Vector3d(v[0], v[1], v[2]);
  const dReal* R = dBodyGetRotation(link_[3]);
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) s.R_WS(r, c) = R[r * 4 + c];
  const dReal* w = dBodyGetAngularVel(link_[3]);
  s.w_WS_W = Eigen::Vector3d(w[0], w[1], w[2]);
  return s;
}

Eigen::Matrix2d FivebarArm::mass_matrix() const noexcept {
  return fivebar_mass_matrix(params_, {q_[0], q_[1]});
}

Eigen::Vector2d FivebarArm::coriolis_torque(const Eigen::Vector2d& q, const Eigen::Vector2d& qd) const noexcept {
  return fivebar_coriolis_torque(params_, q, qd);
}

Eigen::Vector2d FivebarArm::gravity_torque(const Eigen::Vector2d& q) const noexcept {
  return fivebar_gravity_torque(params_, q);
}

double FivebarArm::tool_effective_mass_kg(const Eigen::Vector3d& n_W) const noexcept {
  const Eigen::Vector2d n(n_W.x(), n_W.y());
  const Eigen::Matrix2d J = fivebar_jacobian(params_, {q_[0], q_[1]});
  const double inv = n.dot(J * mass_matrix().inverse() * J.transpose() * n);
  return inv > 1e-12 ? 1.0 / inv : 1e12;
}

double FivebarArm::closure_error_m() const noexcept {
  double worst = 0.0;
  for (dJointID j : hinge_) {
    dVector3 a1, a2;
    dJointGetHingeAnchor(j, a1);
    dJointGetHingeAnchor2(j, a2);
    worst = std::max(worst, std::sqrt((a1[0] - a2[0]) * (a1[0] - a2[0]) + (a1[1] - a2[1]) * (a1[1] - a2[1]) +
                                      (a1[2] - a2[2]) * (a1[2] - a2[2])));
  }
  return worst;
}

void FivebarArm::set_joint_brakes(std::span<const bool> engaged) noexcept {
  for (std::size_t j = 0; j < kJoints; ++j) {
    const bool on = j < engaged.size() && engaged[j];
    dJointSetHingeParam(hinge_[j], dParamFMax, on ? params_.brake_torque_nm : params_.coulomb_friction_nm[j]);
  }
}

}  // namespace hil::plant
