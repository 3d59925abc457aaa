#pragma once
// Model-based adaptive control for free motion, Pagilla & Yu (2001), Sec. 3.1:
//   τ = Y(q, q̇, q̇_r, q̈_r) β̂ − F_v e_v                                (Eq. 22)
//   β̂(t) = β_0 − ∫₀ᵗ Γ⁻ᵀ Yᵀ(q, q̇, q̇_r, q̈_r) e_v dω                    (Eq. 23)
//   q̇_r = q̇_d − Λ_p e,  q̈_r = q̈_d − Λ_p ė,  e = q − q_d,  ė = q̇ − q̇_d,
//   e_v = q̇ − q̇_r.
// Eq. 23 is integrated by explicit Euler with the period of the measurement:
//   β̂_{k+1} = β̂_k − T R Yᵀ e_v   (the torque of cycle k uses β̂_k),
// with the rate R = Γ⁻ᵀ (default, as printed: with the paper's
// Γ = diag(2.0, 0.2, 0.2), R = diag(0.5, 5, 5)) or, as an option
// (Gamma_is_rate), R = Γ (docs/control.md, "Deviations").

#include "control/arm2link_dynamics.hpp"
#include "control/types.hpp"

namespace hil::control {

/// Gains of Eq. 22–23. Defaults: the paper's (Section 5.1).
struct FreeMotionGains {
  Matrix2 F_v = Vector2(10.0, 10.0).asDiagonal();        ///< [N·m·s/rad]
  Matrix2 Lambda_p = Vector2(20.0, 15.0).asDiagonal();   ///< [1/s]
  Matrix3 Gamma = Vector3(2.0, 0.2, 0.2).asDiagonal();   ///< adaptation gain Γ (paper 5.1)
  /// false (default): Eq. 23 as printed, β̂̇ = −Γ⁻ᵀ Yᵀ e_v;
  /// true: Γ is the adaptation rate, β̂̇ = −Γ Yᵀ e_v (not the paper's).
  bool Gamma_is_rate = false;
  Vector3 beta_0 = Vector3(1.0, 0.1, 0.1);               ///< p̂(0) [kg·m²]
  bool adapt = true;   ///< false: β̂ stays at beta_0 (pure computed-torque-like law)
  CoriolisForm coriolis = CoriolisForm::kPaperEq42;

  /// Throws ConfigError unless F_v, Λ_p, Γ are symmetric positive definite
  /// and beta_0 is finite. Setup path.
  void validate() const;
};

class AdaptiveFreeMotionLaw {
 public:
  /// Throws ConfigError on invalid gains.
  explicit AdaptiveFreeMotionLaw(const FreeMotionGains& gains = {});

  /// One cycle of Eq. 22 and one Euler step of Eq. 23 with m.period_s.
  /// Uses m.q_rad, m.qdot_rad_s (forces are ignored). Cycle-safe, noexcept,
  /// no allocation. A non-finite input gives a zero torque and no update.
  LawOutput compute(const Measurement& m, const JointReference& ref) noexcept;

  const Vector3& beta_hat() const noexcept { return beta_hat_; }
  void set_beta_hat(const Vector3& beta_hat) noexcept { beta_hat_ = beta_hat; }
  const FreeMotionGains& gains() const noexcept { return gains_; }
  /// β̂ back to beta_0.
  void reset() noexcept { beta_hat_ = gains_.beta_0; }

 private:
  FreeMotionGains gains_;
  Matrix3 rate_;  // R of the Euler step
  Vector3 beta_hat_;
};

}  // namespace hil::control
