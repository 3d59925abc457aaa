#pragma once
// Kinematics of the five-bar parallel arm of Uddin & Nasu (both motors on
// one axis at the origin Wo, links in the vertical plane). Frames: the
// paper's plane (y horizontal, z up) is this project's W with paper y -> W x,
// paper z -> W y (gravity along −y). p_WoE_W = (x, y) is the end point E.
//   Eq. 1–2:  x = l1 cos q1 − l4 cos q2,   y = l1 sin q1 − l4 sin q2
//   Eq. 5:    J = ∂p/∂q = [[−l1 s1, l4 s2], [l1 c1, −l4 c2]]
//             J̇ = [[−l1 c1 q̇1, l4 c2 q̇2], [−l1 s1 q̇1, l4 s2 q̇2]]
//   Eq. 9:    |J| = l1 l4 sin(q2 − q1)   (det of Eq. 5 is −l1 l4 sin(q2 − q1):
//             the paper's |J| is read as the determinant up to its sign)
//   Eq. 10:   stationary singularity where sin(q2 − q1) = 0.
// Inverse (Eq. 3–4 re-derived from Eq. 1–2; as printed, Eq. 3–4 return the
// joint angles of the point −p, i.e. their atan2 is off by π):
//   r = |p|, φ = atan2(y, x),
//   q1 = φ + acos((r² + l1² − l4²) / (2 l1 r))
//   q2 = atan2(l1 s1 − y, l1 c1 − x) + π     (so that l1 e(q1) − l4 e(q2) = p)
// Branch: the "+acos" branch, the one with sin(q2 − q1) > 0. The singular
// configurations separate the two branches (paper, "Work Space and
// Singularity Problem"); the paper's points (0.3, 0.0)…(0.3, 0.1) and
// (0.28, 0.22)…(0.28, 0.26) lie on it with q1 in (0, π).
// q1, q2: motor angles from the W x axis (paper: "from the Y-axis"), rad, CCW.

#include <string>

#include "control/types.hpp"

namespace hil::control {

/// Link lengths [m]; defaults Uddin & Nasu Table 1 (l4 = 0.12 + 0.26).
struct FivebarGeometry {
  double l1_m = 0.26;  ///< link 1: motor 1 to the joint with link 4 [m]
  double l2_m = 0.12;  ///< link 2: motor 2 to the joint with link 3 [m]
  double l3_m = 0.26;  ///< link 3 (parallel to link 1; equal to l1 in a parallelogram) [m]
  double l4_m = 0.38;  ///< link 4 from its joint with link 1 to the end point E (Eq. 1–2's l4) [m]

  /// Throws ConfigError naming the bad length unless finite and in (0, 10] m.
  /// Setup path.
  void validate() const;
};

class FivebarKinematics {
 public:
  /// Throws ConfigError if the geometry is invalid.
  explicit FivebarKinematics(const FivebarGeometry& geometry = {});

  const FivebarGeometry& geometry() const noexcept { return g_; }

  /// Eq. 1–2: p_WoE_W(q) [m]. Cycle-safe.
  Vector2 forward(const Vector2& q_rad) const noexcept;
  /// Eq. 3–4 (branch sin(q2 − q1) > 0). False (q untouched) when p is not
  /// finite or outside the annulus |l1 − l4| <= |p| <= l1 + l4. Cycle-safe.
  bool inverse(const Vector2& p_WoE_W_m, Vector2& q_rad) const noexcept;
  /// Eq. 5 [m/rad]. Cycle-safe.
  Matrix2 jacobian(const Vector2& q_rad) const noexcept;
  /// dJ/dt [m/(rad·s)]. Cycle-safe.
  Matrix2 jacobian_dot(const Vector2& q_rad, const Vector2& qdot_rad_s) const noexcept;
  /// Eq. 9: l1 l4 sin(q2 − q1) [m²]. Cycle-safe.
  double jacobian_determinant_eq9(const Vector2& q_rad) const noexcept;

  /// Refuses a straight path a -> b (sampled every 0.5 mm, ends included)
  /// with a point that is unreachable or whose |sin(q2 − q1)| < sin(margin)
  /// (i.e. |q2 − q1| closer than margin_rad to 0 or π). Throws ConfigError
  /// naming the point, its q2 − q1 and the margin. `what` prefixes the
  /// message (e.g. "fivebar.path"). Setup path.
  void check_path(const Vector2& a_m, const Vector2& b_m, double margin_rad, const std::string& what) const;

 private:
  FivebarGeometry g_;
};

}  // namespace hil::control
