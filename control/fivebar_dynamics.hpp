#pragma once
// Rigid-body model of the five-bar arm, Uddin & Nasu Eq. 6–8, plus the
// rotor inertias (Table 2), a point mass m_e at the end point E (the tool)
// and the controller's own joint friction. W as in fivebar_kinematics.hpp
// (gravity −g along W y).
//   M(q) = [[I1 + m1 lc1² + I3 + m3 lc3² + m4 l1² + Ir1 + m_e l1²,  b cos(q2 − q1)],
//           [b cos(q2 − q1),  I2 + m2 lc2² + I4 + m4 lc4² + m3 l2² + Ir2 + m_e l4²]]   (Eq. 6)
//   b = m3 l2 lc3 − m4 l1 lc4 − m_e l1 l4
//   H(q, q̇) = [−b sin(q2 − q1) q̇2²,  b sin(q2 − q1) q̇1²]                              (Eq. 7)
//   G(q) = g [(m1 lc1 + m3 lc3 + m4 l1 + m_e l1) cos q1,
//             (m2 lc2 + m3 l2 − m4 lc4 − m_e l4) cos q2]                                  (Eq. 8)
//   V(q) = g [(m1 lc1 + m3 lc3 + m4 l1 + m_e l1) sin q1 + (m2 lc2 + m3 l2 − m4 lc4 − m_e l4) sin q2]
//   F_f(q̇) = F_c tanh(q̇ / q̇_ε) + B q̇        (Coulomb + viscous; the paper gives no model)
//   τ_b(q) = Jᵀ(q) F_b,  F_b = (0, F_b)_W      (Eq. 12: the balancer's lift at E, +y W)
// With m_e = 0 and no rotors M, H, G are exactly Eq. 6–8. lc4 is measured
// from link 4's joint with link 1 towards E (the sign in Eq. 6 and 8).

#include "control/fivebar_kinematics.hpp"
#include "control/types.hpp"

namespace hil::control {

/// Link and motor properties. Defaults: Table 1 (links), Table 2 (rotors);
/// end mass 0.35 kg (the experiment's grinder); friction: our choice.
struct FivebarMassParams {
  FivebarGeometry geometry;
  double m1_kg = 0.43, m2_kg = 0.60, m3_kg = 0.72, m4_kg = 1.413;          ///< link masses
  double lc1_m = 0.154, lc2_m = 0.038, lc3_m = 0.130, lc4_m = 0.074;       ///< CoM distances
  double I1_kgm2 = 0.005, I2_kgm2 = 0.002, I3_kgm2 = 0.010, I4_kgm2 = 0.0231;  ///< link inertias about the CoM
  double rotor1_kgm2 = 2.0e-3, rotor2_kgm2 = 2.0e-3;  ///< motor rotor inertias (Table 2)
  double end_mass_kg = 0.35;   ///< point mass at E (tool, tool holder, sensor)
  double g_m_s2 = 9.81;        ///< gravity along −y W
  Vector2 coulomb_nm = Vector2(0.02, 0.02);    ///< F_c per joint [N·m]
  Vector2 viscous_nms = Vector2(0.01, 0.01);   ///< B per joint [N·m·s/rad]
  double coulomb_smoothing_rad_s = 0.01;       ///< q̇_ε of tanh [rad/s]

  /// Throws ConfigError naming the bad value (negative or non-finite mass,
  /// inertia, friction; q̇_ε <= 0). Setup path.
  void validate() const;
};

/// M, H, G, friction and the balancer's joint torque. Cycle-safe, noexcept.
class FivebarDynamics {
 public:
  /// Throws ConfigError if the parameters are invalid.
  explicit FivebarDynamics(const FivebarMassParams& params = {});

  const FivebarMassParams& params() const noexcept { return p_; }
  const FivebarKinematics& kinematics() const noexcept { return kin_; }

  Matrix2 mass_matrix(const Vector2& q_rad) const noexcept;                          ///< M(q) [kg·m²]
  Vector2 coriolis(const Vector2& q_rad, const Vector2& qdot_rad_s) const noexcept;  ///< H(q, q̇) [N·m]
  Vector2 gravity(const Vector2& q_rad) const noexcept;                              ///< G(q) [N·m]
  double potential_energy(const Vector2& q_rad) const noexcept;                      ///< V(q) [J], V = 0 at q = 0
  Vector2 friction(const Vector2& qdot_rad_s) const noexcept;                        ///< F_f(q̇) [N·m]
  /// τ_b = Jᵀ (0, F_b) [N·m]: the joint torque of a lift F_b [N] at E along +y W.
  Vector2 balancer_torque(const Vector2& q_rad, double lift_n) const noexcept;

 private:
  double b() const noexcept;
  FivebarMassParams p_;
  FivebarKinematics kin_;
};

}  // namespace hil::control
