#pragma once
// A straight workpiece surface as the unilateral constraint of Pagilla & Yu
// (2001), Section 2, with the docs/cells/pagilla.md conventions.
//
// Cartesian (world frame W):
//   n   unit outward normal of the workpiece, pointing from the surface into
//       free space (toward the robot). docs/cells/pagilla.md: n = (0, −1).
//   t   unit tangent, t = s·(−n_y, n_x) (n rotated by +90°, times the
//       tangent_sign s = ±1). docs/cells/pagilla.md: s = +1, t = (1, 0), the feed direction.
//       The grinding relation f_t = ξ f_n (Eq. 17) is measured along this t,
//       so s fixes the sign meaning of ξ (docs/control.md §Grinding sign).
//   x_s a point of the surface. docs/cells/pagilla.md nominal: (0, y_s) with y_s = 0.55 m.
//   φ(x) = −nᵀ (x − x_s)      (= y − y_s for docs/cells/pagilla.md; φ < 0 free, φ = 0 on
//                              the surface, φ > 0 inside the workpiece)  (Eq. 2)
//   ∇φ = −n.
// The contact force on the tool is f = n f_n + t f_t (Eq. 3): the surface
// pushes the tool out along n, so f_n > 0 while pressing.
//
// Joint space:
//   ∂φ/∂q = Jᵀ ∇φ = −Jᵀ n
//   P_φ = (∂φ/∂q)(∂φ/∂q)ᵀ / ‖∂φ/∂q‖²  (normal projection), Q_φ = I − P_φ
//   v(q)  = Jᵀ n,   v̄(q) = v / (vᵀ v),   v'(q) = Jᵀ t                (Eq. 18)
// Time derivatives for the constrained law (Eq. 32 q̈_r): with a = ∂φ/∂q,
//   ȧ = J̇ᵀ ∇φ,  Ṗ_φ = (ȧ aᵀ + a ȧᵀ)/‖a‖² − 2 (aᵀȧ) a aᵀ/‖a‖⁴,  Q̇_φ = −Ṗ_φ,
//   v̇ = J̇ᵀ n,  v̄̇ = v̇/‖v‖² − 2 (vᵀ v̇) v/‖v‖⁴.
// Every member function except the constructor and set_surface_point is
// pure, noexcept and cycle-safe; set_surface_point is also cycle-safe
// (it is how the controller relocates the constraint after the first impact).

#include "control/arm2link_kinematics.hpp"
#include "control/types.hpp"

namespace hil::control {

/// Nominal surface: a point on it and its outward normal. Defaults: docs/cells/pagilla.md.
struct StraightConstraintParams {
  Vector2 surface_point_m = Vector2(0.0, 0.55);  ///< x_s, a point on the line
  Vector2 normal = Vector2(0.0, -1.0);           ///< n (normalised on construction)
  double tangent_sign = 1.0;  ///< s in t = s·(−n_y, n_x); +1 (docs/cells/pagilla.md) or −1

  /// Throws ConfigError unless all finite, ‖n‖ > 0 and s = ±1. Setup path.
  void validate() const;
};

class StraightConstraint {
 public:
  /// Throws ConfigError if params are invalid.
  StraightConstraint(const Arm2LinkKinematics& kinematics,
                     const StraightConstraintParams& params = {});

  // --- Cartesian ---------------------------------------------------------
  /// φ(x) = −nᵀ(x − x_s) [m]; < 0 in free space.
  double phi(const Vector2& x_m) const noexcept;
  /// φ(x(q)) [m].
  double phi_q(const Vector2& q_rad) const noexcept;
  const Vector2& n() const noexcept { return n_; }
  const Vector2& t() const noexcept { return t_; }
  Vector2 grad_phi() const noexcept { return -n_; }
  const Vector2& surface_point_m() const noexcept { return x_s_; }
  /// Moves the line (keeping n) so that it passes through x_m; returns false
  /// and changes nothing if x_m is not finite. Cycle-safe.
  bool set_surface_point(const Vector2& x_m) noexcept;
  /// Signed displacement of the current line from the nominal one along n
  /// [m]: nᵀ(x_s − x_s,nominal). Positive when the real surface is closer to
  /// the robot than nominal (docs/cells/pagilla.md ζ > 0).
  double offset_from_nominal_m() const noexcept;
  /// Projection of a point onto the line: x + φ(x) n.
  Vector2 project_point(const Vector2& x_m) const noexcept;
  /// Removes the normal component of a vector: w − (nᵀw) n.
  Vector2 tangential_part(const Vector2& w) const noexcept;

  // --- joint space ----------------------------------------------------------
  Vector2 dphi_dq(const Vector2& q_rad) const noexcept;      ///< Jᵀ∇φ [m/rad]
  Matrix2 P_phi(const Vector2& q_rad) const noexcept;        ///< normal projection
  Matrix2 Q_phi(const Vector2& q_rad) const noexcept;        ///< I − P_φ
  Matrix2 P_phi_dot(const Vector2& q_rad, const Vector2& qdot_rad_s) const noexcept;
  Matrix2 Q_phi_dot(const Vector2& q_rad, const Vector2& qdot_rad_s) const noexcept;
  Vector2 v(const Vector2& q_rad) const noexcept;            ///< Jᵀ n [m]
  Vector2 v_prime(const Vector2& q_rad) const noexcept;      ///< Jᵀ t [m]
  Vector2 v_bar(const Vector2& q_rad) const noexcept;        ///< v/‖v‖² [1/m]
  Vector2 v_bar_dot(const Vector2& q_rad, const Vector2& qdot_rad_s) const noexcept;
  /// Normal velocity of the tool nᵀ J q̇ [m/s]: > 0 moving away from the
  /// surface into free space, < 0 moving toward (into) it.
  double normal_velocity(const Vector2& q_rad, const Vector2& qdot_rad_s) const noexcept;
  /// Tangential velocity tᵀ J q̇ [m/s].
  double tangential_velocity(const Vector2& q_rad, const Vector2& qdot_rad_s) const noexcept;

  const Arm2LinkKinematics& kinematics() const noexcept { return kin_; }

 private:
  Arm2LinkKinematics kin_;
  Vector2 n_;
  Vector2 t_;
  Vector2 x_s_;
  Vector2 x_s_nominal_;
};

}  // namespace hil::control
