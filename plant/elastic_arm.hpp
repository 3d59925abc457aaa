// The elastic-joint planar two-link arm of Barasuol, De Pieri & Barreto
// (Eq. 1–3, Table 1) in ODE: two rigid links on hinges (z axis), each driven
// through a 100:1 reduction and a torsional spring K by a rotor.
//
// Readings (docs/elastic.md, "Plant"; the controller's, control/elastic_arm_model.hpp):
// - Vertical plane: gravity −g along W y (the constructor sets it in the
//   shared ODE world); gravity_m_s2 = 0 gives a horizontal arm.
// - Link 1 carries motor 2 (1.4 kg point mass at the elbow), link 2 the tool
//   (1 kg, 0.1 kg·m²) at its tip; each link with what it carries is one ODE
//   body (parallel axes). Angles: q11 from W x, q12 relative to link 1.
// - The rotors are an explicit state, not ODE bodies, referred to the link
//   side: q2 = θ_motor / N, inertia J = J_rotor N² (4.5 kg·m²), torque
//   u = N τ_motor. That is Spong's reduced model the paper writes (Eq. 1–3:
//   the rotor's kinetic energy ½ J q̇2², its coupling to the carrying link
//   of order J_rotor N neglected). An ODE body with J_rotor N² on link 1 would
//   instead add J_rotor N² to link 1's inertia (its carrier's rotation seen
//   N² times), and ODE has no gear joint for the true J_rotor.
// - The spring K z (+ an optional damping D ż, default 0: the paper has
//   none), z = q2 − q1, acts as equal and opposite torques: on link j (joint
//   torque between link j and its parent, as a motor would) and −K z on the
//   rotor. Per step h (ODE's dWorldStep is semi-implicit Euler: forces at the
//   step's start, v += h a, x += h v_new) the rotors are integrated the same
//   way with the same spring torque, so the coupled system is one
//   semi-implicit Euler step (bounded energy error; K/J and K/B modes
//   ~150–330 rad/s, ω h ≈ 0.03 at h = 0.1 ms).
//      J q̈2 = N τ_m − K z − D ż − N² b q̇2 − τ_c          (rotor, link side)
//      B(q1) q̈1 + C q̇1 + g1(q1) = K z + D ż + J_Aᵀ f      (links, ODE)
// - Motor friction (motor side, referred by N): viscous b θ̇_m and Coulomb up
//   to c, the Coulomb part (and an engaged holding brake, up to
//   brake_torque_nm) implicit: the torque that would stop the rotor within
//   the step, clamped to ±N c (no chatter at rest), as ODE's hinge motor.
// - Drives: joint_positions()/joint_velocities() are the MOTOR angles
//   θ_m = N q2 [rad] and rates, what a CiA 402 drive's motor encoder reports;
//   set_joint_torques takes the motor torques τ_m [N·m]. The load side (link
//   angles q1, a second encoder) is load_positions()/load_velocities().
#pragma once

#include <array>

#include <Eigen/Core>

#include "plant/fivebar_arm.hpp"  // PlanarLinkMass
#include "plant/robot_kinematics.hpp"
#include "plant/robot_model.hpp"

namespace hil::plant {

struct ElasticArmParams {
  // Table 1
  double l1_m = 0.25, l2_m = 0.25;        ///< link lengths
  double lc1_m = 0.118, lc2_m = 0.116;    ///< joint to link centre of mass
  double m1_kg = 11.4, m2_kg = 19.5;      ///< link masses
  double I1_kgm2 = 0.23, I2_kgm2 = 0.16;  ///< link inertias about their CoM
  double motor_mass_kg = 1.4;             ///< motor 2, on link 1 at the elbow
  double tool_mass_kg = 1.0;              ///< at the tip of link 2
  double tool_inertia_kgm2 = 0.1;
  double reduction = 100.0;               ///< N, motor turns per link turn
  double rotor_inertia_kgm2 = 0.00045;    ///< J_rotor, motor side
  /// K per joint: Table 1's "100.000 N/rad" read as 100 000 N·m/rad.
  std::array<double, 2> stiffness_nm_per_rad{1.0e5, 1.0e5};
  // Not in the paper (docs/elastic.md, "Plant")
  std::array<double, 2> spring_damping_nm_s_per_rad{0.0, 0.0};  ///< D, link side (0: the paper's)
  double gravity_m_s2 = 9.81;  ///< along −W y
  /// Motor friction, motor side: viscous [N·m·s/rad of θ_m] and Coulomb [N·m].
  std::array<double, 2> viscous_friction_nm_s_per_rad{1.0e-4, 1.0e-4};
  std::array<double, 2> coulomb_friction_nm{0.01, 0.01};
  /// Holding torque of an engaged motor brake [N·m], motor side (2.0: 200
  /// N·m at the link, twice the arm's largest gravity load).
  double brake_torque_nm = 2.0;

  /// Link 1 with motor 2 at the elbow, link 2 with the tool at its tip.
  PlanarLinkMass link1_lumped() const noexcept;
  PlanarLinkMass link2_lumped() const noexcept;
  /// J = J_rotor N² [kg·m²], the rotor inertia referred to the link side.
  double rotor_inertia_link_side() const noexcept { return rotor_inertia_kgm2 * reduction * reduction; }
  /// Throws PlantError naming the bad value.
  void validate() const;
};

/// B(q1) of Eq. 1 (links with motor 2 and the tool, no rotors) [kg·m²]. Cycle-safe.
Eigen::Matrix2d elastic_link_inertia(const ElasticArmParams& p, const Eigen::Vector2d& q1) noexcept;
/// C(q1, q̇1) q̇1 of Eq. 1 [N·m]. Cycle-safe.
Eigen::Vector2d elastic_coriolis_torque(const ElasticArmParams& p, const Eigen::Vector2d& q1,
                                        const Eigen::Vector2d& q1d) noexcept;
/// g1(q1) of Eq. 1 [N·m] (gravity along −W y). Cycle-safe.
Eigen::Vector2d elastic_gravity_torque(const ElasticArmParams& p, const Eigen::Vector2d& q1) noexcept;
/// J_A(q1): tool-tip Jacobian, W x and y rows. Cycle-safe.
Eigen::Matrix2d elastic_jacobian(const ElasticArmParams& p, const Eigen::Vector2d& q1) noexcept;
/// The tool tip at link angles q1 [m] (W x, y). Cycle-safe.
Eigen::Vector2d elastic_tool_position(const ElasticArmParams& p, const Eigen::Vector2d& q1) noexcept;
/// The link angles at rest in the springs under gravity for rotor angles q2
/// (link side): K (q2 − q1) = g1(q1), by Newton from q1 = q2. Cycle-safe.
Eigen::Vector2d elastic_static_links(const ElasticArmParams& p, const Eigen::Vector2d& q2) noexcept;
/// Link angles [rad] that put the tool tip at (x, y) [m] with q12 >= 0
/// (elbow_positive) or <= 0. Throws PlantConfigError ("robot.start_tool_m:
/// ... outside the reach ...") if unreachable. Setup path.
std::array<double, 2> elastic_inverse_kinematics(double x_m, double y_m, bool elbow_positive,
                                                 const ElasticArmParams& p);

/// The arm's kinematics in the drives' coordinates, the motor angles
/// θ = N q2 (what RobotModel::joint_positions() and the start pose use),
/// at rest: the links hang in the springs' static equilibrium
/// (elastic_static_links). tool_jacobian_W is the statics map J_A(q1)/N, so
/// the motor torques τ_m = Jᵀ f hold the force f at the tool (N τ_m = J_Aᵀ
/// f); it equals ∂p/∂θ up to the springs' sag term K⁻¹ ∂g1/∂q1 (~1e-3).
class ElasticKinematics final : public RobotKinematics {
 public:
  explicit ElasticKinematics(const ElasticArmParams& params) : params_(params) {}
  std::size_t joint_count() const noexcept override { return 2; }
  Eigen::Vector3d tool_position_W(std::span<const double> theta_rad) const override;
  /// The motor angles whose static links put the tool at p_W, elbow as
  /// near's (sign of θ2), each link angle within π of near's.
  std::vector<double> joints_for_tool(const Eigen::Vector3d& p_W, std::span<const double> near_theta_rad) const override;
  Eigen::MatrixXd tool_jacobian_W(std::span<const double> theta_rad) const override;
  /// θ = N (q1 + K⁻¹ g1(q1)): the motor angles that hold the links at q1. Cycle-safe.
  Eigen::Vector2d motor_angles_for_links(const Eigen::Vector2d& q1) const noexcept;

 private:
  ElasticArmParams params_;
};

class ElasticArm final : public RobotModel {
 public:
  static constexpr std::size_t kJoints = 2;

  /// Creates the two link bodies and hinges in `world` (which must outlive
  /// the arm), sets the world's gravity to (0, −g, 0), and places the arm at
  /// rest with the rotors at θ = 0 and the links in static equilibrium.
  /// Throws PlantError for invalid parameters.
  ElasticArm(dWorldID world, const ElasticArmParams& params);
  ~ElasticArm() override;
  ElasticArm(const ElasticArm&) = delete;
  ElasticArm& operator=(const ElasticArm&) = delete;

  std::size_t joint_count() const noexcept override { return kJoints; }
  /// Motor torques τ_m [N·m] (the drive's); the rotor gets u = N τ_m.
  void set_joint_torques(std::span<const double> tau_nm) noexcept override;
  void add_tool_force(const Eigen::Vector3d& f_W, const Eigen::Vector3d& p_W) noexcept override;
  void step(double h_s) noexcept override;
  /// Motor angles θ_m = N q2 [rad] / rates [rad/s] (the motor encoders).
  std::span<const double> joint_positions() const noexcept override { return theta_; }
  std::span<const double> joint_velocities() const noexcept override { return thetad_; }
  /// Link angles q1 [rad] / rates (a load-side encoder on each joint).
  std::span<const double> load_positions() const noexcept override { return q1_; }
  std::span<const double> load_velocities() const noexcept override { return q1d_; }
  /// The tip of link 2; S = link 2's frame (x along link 2), z = W z.
  ToolState tool_state() const noexcept override;
  /// Of the links alone at the tool: 1 / (nᵀ J_A B⁻¹ J_Aᵀ n); the springs
  /// decouple the rotors on an impact's time scale.
  double tool_effective_mass_kg(const Eigen::Vector3d& n_W) const noexcept override;
  dBodyID tool_body() const noexcept override { return link2_; }
  /// Motor angles θ [rad], rates [rad/s]: the rotors at q2 = θ/N, the links
  /// in the springs' static equilibrium (elastic_static_links) moving with
  /// the rotors (ż = 0). Throws PlantError for a wrong size / non-finite value.
  void set_joint_state(std::span<const double> theta_rad, std::span<const double> thetad_rad_s) override;
  /// An engaged brake holds its rotor with up to brake_torque_nm (motor side).
  void set_joint_brakes(std::span<const bool> engaged) noexcept override;

  /// Any state: links q1, q̇1 and rotors q2, q̇2 (link side). Throws PlantError.
  void set_elastic_state(const Eigen::Vector2d& q1, const Eigen::Vector2d& q1d, const Eigen::Vector2d& q2,
                         const Eigen::Vector2d& q2d);

  const ElasticArmParams& params() const noexcept { return params_; }
  Eigen::Vector2d link_angles() const noexcept { return {q1_[0], q1_[1]}; }   ///< q1 [rad]
  Eigen::Vector2d link_rates() const noexcept { return {q1d_[0], q1d_[1]}; }  ///< q̇1 [rad/s]
  Eigen::Vector2d rotor_angles() const noexcept { return q2_; }   ///< q2 = θ/N [rad] (link side)
  Eigen::Vector2d rotor_rates() const noexcept { return q2d_; }   ///< q̇2 [rad/s]
  Eigen::Vector2d deflection() const noexcept { return q2_ - link_angles(); }  ///< z = q2 − q1 [rad]
  /// K z + D ż applied in the last step [N·m] (on the links, link side).
  const Eigen::Vector2d& spring_torque() const noexcept { return tau_spring_; }
  /// Kinetic + gravity + spring energy [J] (links, rotors, springs). Cycle-safe.
  double energy_j() const noexcept;

 private:
  void read_links() noexcept;
  void publish() noexcept;

  dWorldID world_;
  ElasticArmParams params_;
  dBodyID link1_ = nullptr;
  dBodyID link2_ = nullptr;
  dJointID hinge1_ = nullptr;
  dJointID hinge2_ = nullptr;
  std::array<double, kJoints> tau_m_{};      // motor torques
  std::array<bool, kJoints> brake_{};
  Eigen::Vector2d q2_ = Eigen::Vector2d::Zero();   // rotors, link side
  Eigen::Vector2d q2d_ = Eigen::Vector2d::Zero();
  Eigen::Vector2d tau_spring_ = Eigen::Vector2d::Zero();
  std::array<double, kJoints> q1_{};
  std::array<double, kJoints> q1d_{};
  std::array<double, kJoints> q1_raw_{};
  std::array<double, kJoints> theta_{};
  std::array<double, kJoints> thetad_{};
};

}  // namespace hil::plant
