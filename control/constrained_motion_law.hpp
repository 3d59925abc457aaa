#pragma once
// Motion and force control during surface finishing, Pagilla & Yu (2001),
// Sec. 3.4–3.5, with the model of Eq. 31 (v = Jᵀn, v' = Jᵀt, Eq. 18):
//   τ = M(q) q̈_r + C(q, q̇) q̇_r − F_v e_v − v(q) f_nd − v'(q) ξ̂ f_n     (Eq. 32)
//   q̇_r = Q_φ [q̇_d − Λ_p e] + β_f v̄(q) e_vfn
//   q̈_r = Q_φ [q̈_d − Λ_p ė] + Q̇_φ [q̇_d − Λ_p e] + β_f v̄(q) e_fn + β_f v̄̇(q) e_vfn
//   e_v = q̇ − q̇_r,  v̄ = v/‖v‖²,  e_fn = f_n − f_nd,  e_vfn = ∫₀ᵗ e_fn dω
// (the text after Eq. 32). M and C use the inertial parameters estimated in
// free motion (β̂ passed in). ξ̂ is the constant grinding coefficient of the
// paper's experiments by default (adapt_xi false, Sec. 6); optionally it is
// adapted on line (beyond the paper: Eq. 33 as re-derived from Eq. 34–39,
// see docs/control.md):
//   ξ̂̇ = Γ_f⁻¹ v'ᵀ(q) e_v f_n
// Deviations from the printed text (docs/control.md §Deviations):
//  * q̈_r: the printed term "β_f v̄'(q) e_vfn" is read as β_f v̄ e_fn, the time
//    derivative of β_f v̄ e_vfn (ė_vfn = e_fn) — v̄' is not defined anywhere.
//  * Eq. 33 prints ξ̂̇ = −Γ_f⁻ᵀ v'ᵀ e_vfn; v'ᵀ e_vfn is not a scalar, and the
//    Lyapunov cancellation in Eq. 38 needs e_v f_n. The sign follows from the
//    error dynamics with ξ̃ = ξ̂ − ξ: M ė_v + (C + F_v) e_v = v e_fn − v' ξ̃ f_n
//    (Eq. 34 prints +v' ξ̃ f_n), so V̇ = −e_vᵀF_v e_v needs ξ̂̇ = +Γ_f⁻¹ v'ᵀ e_v f_n.
// Integration: explicit Euler with m.period_s. e_vfn is advanced first (the
// torque of cycle k uses ∫ up to and including sample k); ξ̂ is advanced after
// the torque (cycle k uses ξ̂_k).

#include "control/arm2link_dynamics.hpp"
#include "control/straight_constraint.hpp"
#include "control/types.hpp"

namespace hil::control {

/// Gains of Eq. 32–33. Defaults: the paper's where it gives them.
struct ConstrainedGains {
  Matrix2 F_v = Vector2(10.0, 10.0).asDiagonal();       ///< [N·m·s/rad]
  Matrix2 Lambda_p = Vector2(20.0, 15.0).asDiagonal();  ///< [1/s]
  double beta_f = 0.01;    ///< force feedback gain β_f [m/(N·s)·m] (paper 0.01)
  double f_nd_n = 45.0;    ///< desired normal force f_nd [N] (45 following, 15 finishing)
  /// Γ_f of Eq. 33 [J] (ξ̂̇ = Γ_f⁻¹ v'ᵀ e_v f_n). Not given in the paper.
  /// The adaptation rate scales with f_n²: 5 J gives a time constant of
  /// about 1 s at 15 N and 0.1 s at 45 N; 0.5 J oscillates at 45 N with
  /// the free-motion estimates (docs/control.md).
  double Gamma_f = 5.0;
  double xi_hat_0 = 0.0;   ///< ξ̂ at the start of the first constrained phase
  /// false (default): ξ̂ stays at xi_hat_0, the paper's experiments ("a
  /// constant coefficient of grinding friction has been used in the
  /// experiments", Sec. 6); true: Eq. 33 adapts ξ̂ on line, which the paper
  /// leaves to future work (beyond the paper, docs/control.md).
  bool adapt_xi = false;
  /// |e_vfn| is clamped to this [N·s] (anti-windup while not in contact);
  /// large enough to be inactive in normal operation.
  double e_vfn_limit_n_s = 200.0;
  CoriolisForm coriolis = CoriolisForm::kPaperEq42;

  /// Throws ConfigError unless F_v, Λ_p SPD, β_f >= 0, Γ_f > 0, f_nd >= 0,
  /// e_vfn_limit > 0, all finite.
  void validate() const;
};

class ConstrainedMotionLaw {
 public:
  explicit ConstrainedMotionLaw(const ConstrainedGains& gains = {});

  /// One cycle of Eq. 32, one Euler step of e_vfn and of ξ̂ (Eq. 33).
  /// ref must lie on the (relocated) constraint with P_φ q̇_d = 0.
  /// Cycle-safe, noexcept, no allocation. A non-finite input gives a zero
  /// torque and no state update.
  LawOutput compute(const Measurement& m, const JointReference& ref,
                    const Vector3& beta_hat, const StraightConstraint& constraint) noexcept;

  double xi_hat() const noexcept { return xi_hat_; }
  void set_xi_hat(double xi_hat) noexcept { xi_hat_ = xi_hat; }
  double e_vfn_n_s() const noexcept { return e_vfn_; }
  /// e_vfn back to 0 (called when a constrained phase starts). ξ̂ is kept.
  void reset_force_integral() noexcept { e_vfn_ = 0.0; }
  /// Desired normal force [N]; may be changed between cycles (cycle-safe).
  void set_f_nd_n(double f_nd_n) noexcept { gains_.f_nd_n = f_nd_n; }
  const ConstrainedGains& gains() const noexcept { return gains_; }

 private:
  ConstrainedGains gains_;
  double xi_hat_;
  double e_vfn_ = 0.0;
};

}  // namespace hil::control
