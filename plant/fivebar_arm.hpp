// The direct-drive five-bar (parallelogram) arm of Uddin & Nasu in ODE, in
// the vertical plane with gravity on, suspended by a spring balancer.
//
// Frames: the paper's vertical Y–Z plane is W's x–y plane (paper y → W x,
// paper z → W y, both hinge axes along W z); gravity is −9.81 m/s² along W y
// and the constructor sets it in the shared ODE world (dWorldSetGravity).
// Both motors sit on the base axis O = 0. With e(θ) = (cos θ, sin θ):
//   link 1 (motor 1, q1): O → A = l1 e(q1)           CoM lc1 e(q1)
//   link 2 (motor 2, q2): O → B = l2 e(q2)           CoM lc2 e(q2)
//   link 3 (∥ link 1):    B → C = B + l1 e(q1)       CoM B + lc3 e(q1)
//   link 4 (∥ link 2):    C → A → E = A − l4 e(q2)   CoM A − lc4 e(q2)
// (hinges at O twice, A, B, C: a closed chain; l3 = l1 makes it a
// parallelogram). The end point E, at the tip of link 4 (l4 = 0.38 m from
// A), carries the grinder as a point mass m_e (Table 1 values, docs/fivebar.md).
// Uddin & Nasu, Eq. 1–2:  y = l1 cos q1 − l4 cos q2,  z = l1 sin q1 − l4 sin q2
//   Eq. 5:  J = [[−l1 sin q1, l4 sin q2], [l1 cos q1, −l4 cos q2]],  |J| = l1 l4 sin(q2 − q1) (Eq. 9)
//   Eq. 6:  M = [[I1 + m1 lc1² + I3 + m3 lc3² + m4 l1² + Ir1, a cos(q2 − q1)],
//                [a cos(q2 − q1), I2 + m2 lc2² + I4 + m4 lc4² + m3 l2² + Ir2]],
//           a = m3 l2 lc3 − m4 l1 lc4
//   Eq. 7:  H = [−a sin(q2 − q1) q̇2², a sin(q2 − q1) q̇1²]
//   Eq. 8:  G = [(m1 lc1 + m3 lc3 + m4 l1) g cos q1, (m2 lc2 + m3 l2 − m4 lc4) g cos q2]
// with link 4's (m4, lc4, I4) including the end mass (link4_with_end()) and
// the rotor inertias Ir added to M11, M22 (the rotors turn with links 1, 2).
//   M q̈ + H + G = τ − b q̇ − τ_c + Jᵀ (F_b + f_tool)
// Joint friction at the motor hinges: viscous b q̇ (explicit) and Coulomb up
// to c (ODE hinge motor with zero target velocity, FMax = c).
#pragma once

#include <array>

#include <Eigen/Core>

#include "plant/robot_kinematics.hpp"
#include "plant/robot_model.hpp"
#include "plant/spring_balancer.hpp"

namespace hil::plant {

/// Mass properties of one rigid link in its plane: mass [kg], CoM distance
/// from its proximal joint along the link [m], inertia about its CoM [kg·m²].
struct PlanarLinkMass {
  double m_kg = 0.0;
  double lc_m = 0.0;
  double I_kgm2 = 0.0;
};

struct FivebarArmParams {
  // Table 1 (link 4: 0.12 m from C to A, 0.38 m from A to the end point E)
  double l1_m = 0.26, l2_m = 0.12, l3_m = 0.26, l4_m = 0.38;
  double m1_kg = 0.43, m2_kg = 0.60, m3_kg = 0.72, m4_kg = 1.413;
  double lc1_m = 0.154, lc2_m = 0.038, lc3_m = 0.130, lc4_m = 0.074;
  double I1_kgm2 = 0.005, I2_kgm2 = 0.002, I3_kgm2 = 0.010, I4_kgm2 = 0.0231;
  std::array<double, 2> rotor_inertia_kgm2{2.0e-3, 2.0e-3};  ///< Table 2
  std::array<double, 2> viscous_friction_nm_s_per_rad{0.005, 0.005};
  std::array<double, 2> coulomb_friction_nm{0.04, 0.06};
  double end_mass_kg = 0.35;     ///< the grinder at E (0.35 kg experiment, 0.13 kg chamfering)
  double gravity_m_s2 = 9.81;    ///< g along −W y
  SpringBalancerParams balancer;  ///< balancer.lift_force_n = F_b (12 N; 0 disables it)
  /// Holding torque of an engaged motor brake [N·m] (set_joint_brakes; a
  /// typical spring-applied brake holds several times the motor's rating).
  double brake_torque_nm = 10.0;

  /// Link 4 with the end mass lumped in (CoM from A towards E). Cycle-safe.
  PlanarLinkMass link4_with_end() const noexcept;
  /// Throws PlantError naming the bad value (non-positive length/mass/
  /// inertia, CoM off its link, l3 ≠ l1, negative friction or end mass).
  void validate() const;
};

/// Eq. 6 (+ rotor inertias) [kg·m²] at q [rad]. Cycle-safe.
Eigen::Matrix2d fivebar_mass_matrix(const FivebarArmParams& p, const Eigen::Vector2d& q) noexcept;
/// Eq. 7 [N·m] at q [rad], q̇ [rad/s]. Cycle-safe.
Eigen::Vector2d fivebar_coriolis_torque(const FivebarArmParams& p, const Eigen::Vector2d& q,
                                        const Eigen::Vector2d& qd) noexcept;
/// Eq. 8 [N·m] at q [rad]. Cycle-safe.
Eigen::Vector2d fivebar_gravity_torque(const FivebarArmParams& p, const Eigen::Vector2d& q) noexcept;
/// Eq. 5 (W x, y rows) at q [rad]. Cycle-safe.
Eigen::Matrix2d fivebar_jacobian(const FivebarArmParams& p, const Eigen::Vector2d& q) noexcept;

/// Joint angles [rad] that put E at (x, y) [m] (W; paper (y, z)) in the
/// assembly mode sin(q2 − q1) > 0 (sin_positive) or < 0, with q1 ∈ (−π, π]
/// and q2 − q1 ∈ (−π, π) (formulas below). Throws PlantConfigError
/// ("robot.start_tool_m: ... outside the reach ...") if r is outside the open
/// interval (|l1 − l4|, l1 + l4). Setup path.
std::array<double, 2> fivebar_inverse_kinematics(double x_m, double y_m, bool sin_positive,
                                                 const FivebarArmParams& params);

/// Eq. 1–2 forward; inverse on the assembly mode of near_q (sign of
/// sin(q2 − q1)), each angle within π of near_q. Eq. 3–4 as printed solve
/// for (−y, −z); applied to (−y, −z) they give
///   q1 = φ ∓ α,  q2 = φ + π ± β,  φ = atan2(z, y), r = |(y, z)|,
///   α = acos((l1² + r² − l4²)/(2 l1 r)),  β = acos((l4² + r² − l1²)/(2 l4 r)).
class FivebarKinematics final : public RobotKinematics {
 public:
  explicit FivebarKinematics(const FivebarArmParams& params) : params_(params) {}
  std::size_t joint_count() const noexcept override { return 2; }
  Eigen::Vector3d tool_position_W(std::span<const double> q_rad) const override;
  /// Throws PlantConfigError ("robot.start_tool_m: ...") out of reach
  /// (r outside [|l1 − l4|, l1 + l4]) or on the singular boundary.
  std::vector<double> joints_for_tool(const Eigen::Vector3d& p_W, std::span<const double> near_q_rad) const override;
  Eigen::MatrixXd tool_jacobian_W(std::span<const double> q_rad) const override;

 private:
  FivebarArmParams params_;
};

class FivebarArm final : public RobotModel {
 public:
  static constexpr std::size_t kJoints = 2;

  /// Creates the four links, five hinges and the balancer in `world` (which
  /// must outlive the arm), sets the world's gravity to (0, −g, 0), and
  /// places the arm at rest at q = (π/2, π) (end point (0.38, 0.26) m).
  /// Throws PlantError for invalid parameters.
  FivebarArm(dWorldID world, const FivebarArmParams& params);
  ~FivebarArm() override;
  FivebarArm(const FivebarArm&) = delete;
  FivebarArm& operator=(const FivebarArm&) = delete;

  std::size_t joint_count() const noexcept override { return kJoints; }
  void set_joint_torques(std::span<const double> tau_nm) noexcept override;
  void add_tool_force(const Eigen::Vector3d& f_W, const Eigen::Vector3d& p_W) noexcept override;
  /// Adds the balancer's force at E, the motor torques and viscous
  /// friction, steps the world, then the trolley. Cycle-safe.
  void step(double h_s) noexcept override;
  std::span<const double> joint_positions() const noexcept override { return q_; }
  std::span<const double> joint_velocities() const noexcept override { return qd_; }
  /// E and link 4's frame S: x from the pivot A towards E, i.e. at the
  /// angle q2 + π in W (E = A − l4 e(q2) = A + l4 e(q2 + π)), z = W z
  /// (docs/fivebar.md, "Sensor frame"). Cycle-safe.
  ToolState tool_state() const noexcept override;
  double tool_effective_mass_kg(const Eigen::Vector3d& n_W) const noexcept override;
  dBodyID tool_body() const noexcept override { return link_[3]; }
  /// The spring balancer (always there; lift_force_n = 0 makes it exert none).
  bool has_external_lift() const noexcept override { return true; }
  /// balancer_force_W(): the balancer's force on E in the last step [N] (W).
  Eigen::Vector3d external_lift_W() const noexcept override { return f_balancer_W_; }
  /// Places all four links on the closed chain of (q1, q2) with their
  /// velocities, and the trolley at rest above E. Throws PlantError.
  void set_joint_state(std::span<const double> q_rad, std::span<const double> qd_rad_s) override;
  /// An engaged brake holds its motor joint with up to brake_torque_nm
  /// (the hinge's zero-velocity motor, as the Coulomb friction is modelled).
  void set_joint_brakes(std::span<const bool> engaged) noexcept override;

  const FivebarArmParams& params() const noexcept { return params_; }
  Eigen::Matrix2d mass_matrix() const noexcept;                 ///< Eq. 6 at the current q
  Eigen::Vector2d coriolis_torque(const Eigen::Vector2d& q, const Eigen::Vector2d& qd) const noexcept;  ///< Eq. 7
  Eigen::Vector2d gravity_torque(const Eigen::Vector2d& q) const noexcept;  ///< Eq. 8
  /// The balancer's force on E [N] (W) applied in the last step (truth log).
  const Eigen::Vector3d& balancer_force_W() const noexcept { return f_balancer_W_; }
  const SpringBalancer& balancer() const noexcept { return balancer_; }
  /// Largest gap [m] between the two bodies' anchors over the five hinges
  /// (the closed chain's constraint error). Cycle-safe.
  double closure_error_m() const noexcept;

 private:
  void create_bodies();
  void create_joints();
  void read_state() noexcept;

  dWorldID world_;
  FivebarArmParams params_;
  SpringBalancer balancer_;
  std::array<dBodyID, 4> link_{};
  std::array<dJointID, 5> hinge_{};  // O–1, O–2, 2–3 at B, 1–4 at A, 3–4 at C
  std::array<double, kJoints> tau_{};
  std::array<double, kJoints> q_{};
  std::array<double, kJoints> qd_{};
  std::array<double, kJoints> q_raw_{};
  Eigen::Vector3d f_balancer_W_ = Eigen::Vector3d::Zero();
};

}  // namespace hil::plant
