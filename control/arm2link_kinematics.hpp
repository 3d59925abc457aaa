#pragma once
// Kinematics of the planar two-link arm of Pagilla & Yu (2001), with the
// link lengths of docs/cells/pagilla.md (l1 = 0.50 m, l2 = 0.40 m):
//   x = l1 c1 + l2 c12,  y = l1 s1 + l2 s12            (tool tip, world frame W)
//   J = [[−l1 s1 − l2 s12, −l2 s12], [l1 c1 + l2 c12, l2 c12]]
//   J̇ = [[−l1 c1 q̇1 − l2 c12 (q̇1+q̇2), −l2 c12 (q̇1+q̇2)],
//        [−l1 s1 q̇1 − l2 s12 (q̇1+q̇2), −l2 s12 (q̇1+q̇2)]]
// q1 is the base joint angle from the world x axis, q2 the elbow angle
// relative to link 1 (both rad, counter-clockwise positive).

#include "control/types.hpp"

namespace hil::control {

/// Link lengths [m]. Defaults: docs/cells/pagilla.md.
struct Arm2LinkGeometry {
  double l1_m = 0.50;  ///< base joint to elbow joint [m]
  double l2_m = 0.40;  ///< elbow joint to tool tip [m]

  /// Throws ConfigError naming the bad length unless 0 < l <= 10 m and finite.
  /// Setup path; not for the cycle.
  void validate() const;
};

/// Which of the two inverse-kinematics solutions to take.
enum class Elbow {
  kPositive,  ///< q2 in [0, π]   (sin q2 >= 0)
  kNegative,  ///< q2 in [−π, 0]  (sin q2 <= 0)
};

/// Forward kinematics, analytic inverse, Jacobian and its time derivative.
/// All member functions are pure, noexcept and cycle-safe.
class Arm2LinkKinematics {
 public:
  /// Throws ConfigError if the geometry is invalid (see validate()).
  explicit Arm2LinkKinematics(const Arm2LinkGeometry& geometry = {});

  const Arm2LinkGeometry& geometry() const noexcept { return geometry_; }

  /// Tool-tip position x(q) [m].
  Vector2 forward(const Vector2& q_rad) const noexcept;

  /// Analytic inverse kinematics of x_m with the given elbow branch.
  /// Returns false (q_rad untouched) when x_m is outside the annulus
  /// |l1 − l2| <= |x| <= l1 + l2 or not finite.
  bool inverse(const Vector2& x_m, Elbow elbow, Vector2& q_rad) const noexcept;

  /// Jacobian J(q) = ∂x/∂q [m/rad].
  Matrix2 jacobian(const Vector2& q_rad) const noexcept;

  /// Time derivative J̇(q, q̇) [m/(rad·s)].
  Matrix2 jacobian_dot(const Vector2& q_rad,
                       const Vector2& qdot_rad_s) const noexcept;

  /// Joint reference from a task-space one: q = IK(x), q̇ = J⁻¹ ẋ,
  /// q̈ = J⁻¹ (ẍ − J̇ q̇). Returns false (out untouched) when x is not
  /// reachable or |sin q2| < min_abs_sin_q2 (too close to the singularity).
  bool joint_reference(const Vector2& x_m, const Vector2& xdot_m_s,
                       const Vector2& xddot_m_s2, Elbow elbow,
                       JointReference& out,
                       double min_abs_sin_q2 = 1e-3) const noexcept;

 private:
  Arm2LinkGeometry geometry_;
};

}  // namespace hil::control
