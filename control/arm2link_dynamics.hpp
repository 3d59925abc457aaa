#pragma once
// Rigid-body dynamics of the horizontal two-link arm, Pagilla & Yu (2001),
// Eq. 40–42 (no gravity: the arm moves in the horizontal plane):
//   M(q) q̈ + C(q, q̇) q̇ = τ + Jᵀ f                                   (Eq. 40)
//   M(q) = [[p1 + 2 p3 c2, p2 + p3 c2], [p2 + p3 c2, p2]]            (Eq. 41)
//   C(q, q̇) = [[−2 q̇2 p3 s2, −q̇2 p3 s2], [q̇1 p3 s2, 0]]              (Eq. 42)
// β = (p1, p2, p3) [kg·m²]. C of Eq. 42 is not the Christoffel-symbol
// matrix, but C q̇ is the same Coriolis/centripetal vector:
//   C q̇ = p3 s2 (−2 q̇1 q̇2 − q̇2², q̇1²).
// The Christoffel form C_ch = [[−q̇2 p3 s2, −(q̇1+q̇2) p3 s2], [q̇1 p3 s2, 0]]
// (for which Ṁ − 2 C_ch is skew-symmetric) is offered as an option; the
// laws use Eq. 42 by default (docs/control.md).

#include "control/arm2link_kinematics.hpp"
#include "control/types.hpp"

namespace hil::control {

/// Which C(q, q̇) the model and the regressor use (both give the same C q̇).
enum class CoriolisForm {
  kPaperEq42,    ///< C exactly as printed in Eq. 42 (default)
  kChristoffel,  ///< Christoffel symbols of the first kind (Ṁ − 2C skew)
};

/// Link masses and inertias [kg, m, kg·m²]. Defaults: docs/cells/pagilla.md.
struct Arm2LinkInertia {
  double m1_kg = 15.0;       ///< link 1 mass
  double lc1_m = 0.35;       ///< base joint to link 1 centre of mass
  double I1_kgm2 = 0.7925;   ///< link 1 inertia about its CoM (z)
  double m2_kg = 2.0;        ///< link 2 mass including the tool
  double lc2_m = 0.20;       ///< elbow joint to link 2 centre of mass
  double I2_kgm2 = 0.04;     ///< link 2 (+tool) inertia about its CoM (z)

  /// Throws ConfigError naming the bad value unless masses and inertias are
  /// finite and > 0 and CoM distances finite and >= 0. Setup path.
  void validate() const;
};

/// β = (p1, p2, p3) from the link parameters:
///   p1 = m1 lc1² + I1 + m2 (l1² + lc2²) + I2,  p2 = m2 lc2² + I2,
///   p3 = m2 l1 lc2   [kg·m²].
/// With the docs/cells/pagilla.md defaults this is exactly (3.25, 0.12, 0.20).
/// Throws ConfigError if either argument is invalid. Setup path.
Vector3 inertial_parameters(const Arm2LinkGeometry& geometry,
                            const Arm2LinkInertia& inertia);

/// M(q) of Eq. 41 for β = (p1, p2, p3) [kg·m²]. Cycle-safe, noexcept.
Matrix2 mass_matrix(const Vector2& q_rad, const Vector3& beta) noexcept;

/// C(q, q̇) of Eq. 42 (or its Christoffel form) [kg·m²/s]. Cycle-safe.
Matrix2 coriolis_matrix(const Vector2& q_rad, const Vector2& qdot_rad_s,
                        const Vector3& beta,
                        CoriolisForm form = CoriolisForm::kPaperEq42) noexcept;

/// Regressor Y(q, q̇, q̇_r, q̈_r) ∈ R^{2×3}, linear in β, such that
///   Y β = M(q) q̈_r + C(q, q̇) q̇_r
/// for the chosen C. With q̇_r = q̇ and q̈_r = q̈ and Eq. 42 it is the matrix
/// printed after Eq. 42:
///   Y = [[q̈1, q̈2, c2(2q̈1 + q̈2) − q̇2(2q̇1 + q̇2)s2],
///        [0, q̈1 + q̈2, q̈1 c2 + q̇1² s2]].
/// Units: rad/s² (columns multiply kg·m²) → N·m. Cycle-safe, noexcept.
Matrix23 regressor(const Vector2& q_rad, const Vector2& qdot_rad_s,
                   const Vector2& qdot_r_rad_s, const Vector2& qddot_r_rad_s2,
                   CoriolisForm form = CoriolisForm::kPaperEq42) noexcept;

}  // namespace hil::control
