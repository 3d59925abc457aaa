#pragma once
// The elastic-joint planar two-link arm of Barasuol, De Pieri & Barreto,
// Eq. 1–3 (Spong's reduced model: motor i on link i−1, the reduction before
// the elastic element), Table 1 values:
//   B(q1) q̈1 + C(q1, q̇1) q̇1 + g1(q1) = K z + J_Aᵀ f                 (Eq. 1)
//   J z̈ + B_z(q1, q̇1, ż) + G_z(q1, z) = u                            (Eq. 2)
//   z = q2 − q1,  B_z = −J B⁻¹ C q̇1,  G_z = J B⁻¹ (K z − g1) + K z     (Eq. 3)
// (f: the force the environment exerts on the tool, world frame; Eq. 1 as
// printed is the free-motion case f = 0.) Equivalently the rotors obey
// J q̈2 + K z = u.
// Readings (docs/elastic.md):
// - Every rotor quantity is referred to the link side: q2 = θ_motor / N (so
//   z = q2 − q1 is the spring's deflection, as Hypothesis 2.2 uses it),
//   J = J_rotor N², u = N τ_motor (the torque at the reduction's output).
// - K: Table 1's "100.000 N/rad" read as 100 000 N·m/rad per joint
//   (decimal-point thousands separator; a harmonic drive's order).
// - Gravity: the arm moves in a vertical plane, g along −y of W (the paper
//   carries g1 in Eq. 1, 3, 9 and its static error grows with the reach);
//   gravity_m_s2 = 0 gives a horizontal arm.
// - Mass layout: motor 2 (1.4 kg) sits on link 1 at the elbow (motor i on
//   link i−1, Fig. 1b); the tool (1 kg, 0.1 kg·m²) at the tip of link 2.
// Joint angles as Arm2LinkKinematics: q11 from the world x axis, q12 the
// elbow angle relative to link 1.

#include "control/arm2link_kinematics.hpp"
#include "control/types.hpp"

namespace hil::control {

/// Table 1 of the paper (SI).
struct ElasticArmParams {
  double l1_m = 0.25, l2_m = 0.25;      ///< link lengths
  double lc1_m = 0.118, lc2_m = 0.116;  ///< joint to link centre of mass
  double m1_kg = 11.4, m2_kg = 19.5;    ///< link masses
  double I1_kgm2 = 0.23, I2_kgm2 = 0.16;  ///< link inertias about their CoM
  double motor_mass_kg = 1.4;  ///< motor 2's mass, on link 1 at the elbow
  double tool_mass_kg = 1.0;   ///< at the tip of link 2
  double tool_inertia_kgm2 = 0.1;
  double reduction = 100.0;               ///< N (motor turns per link turn)
  double rotor_inertia_kgm2 = 0.00045;    ///< J_rotor, motor side
  Vector2 stiffness_nm_rad = Vector2(1.0e5, 1.0e5);  ///< K per joint (read as N·m/rad)
  double gravity_m_s2 = 9.81;             ///< along −y of W (0: horizontal plane)

  /// Throws ConfigError naming the bad value. Setup path.
  void validate() const;
};

class ElasticArmModel {
 public:
  /// Validates; throws ConfigError naming the bad value.
  explicit ElasticArmModel(const ElasticArmParams& params = {});

  const ElasticArmParams& params() const noexcept { return p_; }
  const Arm2LinkKinematics& kinematics() const noexcept { return kin_; }
  /// β = (p1, p2, p3) of the links with motor 2 and the tool lumped in [kg·m²].
  const Vector3& beta() const noexcept { return beta_; }

  /// B(q1): the links' inertia (without the rotors) [kg·m²]. Cycle-safe.
  Matrix2 link_inertia(const Vector2& q1_rad) const noexcept;
  /// C(q1, q̇1) (Christoffel form) [kg·m²/s]. Cycle-safe.
  Matrix2 coriolis(const Vector2& q1_rad, const Vector2& q1dot_rad_s) const noexcept;
  /// g1(q1) [N·m]. Cycle-safe.
  Vector2 gravity(const Vector2& q1_rad) const noexcept;
  /// J = diag(J_rotor N²), link side [kg·m²]. Cycle-safe.
  Matrix2 rotor_inertia() const noexcept { return rotor_.asDiagonal(); }
  /// K = diag(stiffness) [N·m/rad].
  Matrix2 stiffness() const noexcept { return p_.stiffness_nm_rad.asDiagonal(); }
  /// K z, the spring torque on the links [N·m]. Cycle-safe.
  Vector2 spring_torque(const Vector2& z_rad) const noexcept { return p_.stiffness_nm_rad.cwiseProduct(z_rad); }

  /// q̈1 of Eq. 1 with the environment's force f_W on the tool. Cycle-safe.
  Vector2 link_acceleration(const Vector2& q1_rad, const Vector2& q1dot_rad_s, const Vector2& z_rad,
                            const Vector2& f_W_n = Vector2::Zero()) const noexcept;
  /// B_z of Eq. 3 [N·m]. Cycle-safe.
  Vector2 rotor_bz(const Vector2& q1_rad, const Vector2& q1dot_rad_s) const noexcept;
  /// G_z of Eq. 3 [N·m]. Cycle-safe.
  Vector2 rotor_gz(const Vector2& q1_rad, const Vector2& z_rad) const noexcept;
  /// z̈ of Eq. 2 for the link-side torque u, with f_W on the tool. Cycle-safe.
  Vector2 deflection_acceleration(const Vector2& q1_rad, const Vector2& q1dot_rad_s, const Vector2& z_rad,
                                  const Vector2& u_nm, const Vector2& f_W_n = Vector2::Zero()) const noexcept;

 private:
  ElasticArmParams p_;
  Arm2LinkKinematics kin_;
  Vector3 beta_;
  Vector2 rotor_;    ///< J_rotor N² per joint
  double g1_, g2_;   ///< gravity coefficients: g1 = g1_ c1 + g2_ c12, g2 = g2_ c12
};

}  // namespace hil::control
