#pragma once
// Plain data shared by the laws, the supervisor and the controller.
// Everything is SI: rad, rad/s, m, m/s, N, N·m, s.

#include <Eigen/Core>

namespace hil::control {

using Vector2 = Eigen::Vector2d;
using Vector3 = Eigen::Vector3d;
using Matrix2 = Eigen::Matrix2d;
using Matrix3 = Eigen::Matrix3d;
using Matrix23 = Eigen::Matrix<double, 2, 3>;

/// One cycle's measurement, as handed to the laws and the controller.
/// q/q̇ come from the encoders; f_n/f_t are the normal/tangential contact
/// force magnitudes computed by the caller from the wrench:
/// f_n = nᵀ f, f_t = tᵀ f with f the force the surface exerts on the tool
/// (world frame) and n, t those of StraightConstraint (f_n > 0 when the
/// tool presses on the surface).
struct Measurement {
  double t_s = 0.0;        ///< time of the sample since the task start [s]
  double period_s = 0.004; ///< control period [s] (> 0)
  Vector2 q_rad = Vector2::Zero();       ///< joint positions q [rad]
  Vector2 qdot_rad_s = Vector2::Zero();  ///< joint velocities q̇ [rad/s]
  double f_n_n = 0.0;  ///< normal contact force magnitude f_n [N]
  double f_t_n = 0.0;  ///< tangential contact force magnitude f_t [N]
};

/// Joint-space desired motion q_d, q̇_d, q̈_d.
struct JointReference {
  Vector2 q_d_rad = Vector2::Zero();
  Vector2 qdot_d_rad_s = Vector2::Zero();
  Vector2 qddot_d_rad_s2 = Vector2::Zero();
};

/// What one law computed in one cycle (torque plus the internal signals,
/// for logging and tests).
struct LawOutput {
  Vector2 tau_nm = Vector2::Zero();        ///< joint torque τ [N·m]
  Vector2 e_rad = Vector2::Zero();         ///< e = q − q_d [rad]
  Vector2 e_v_rad_s = Vector2::Zero();     ///< e_v = q̇ − q̇_r [rad/s]
  Vector2 qdot_r_rad_s = Vector2::Zero();  ///< reference velocity q̇_r
  Vector2 qddot_r_rad_s2 = Vector2::Zero();///< reference acceleration q̈_r
  double e_fn_n = 0.0;     ///< e_fn = f_n − f_nd [N] (constrained law only)
  double e_vfn_n_s = 0.0;  ///< e_vfn = ∫ e_fn dt [N·s] (constrained law only)
};

}  // namespace hil::control
