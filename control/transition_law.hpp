#pragma once
// Discontinuous transition control, Pagilla & Yu (2001), Sec. 3.2–3.3:
//   τ = Y(q, q̇, q̇_r, q̈_r) β − F_v e_v − λ_in P_φ sgn(e_vn)             (Eq. 25)
//   q̇_r = Q_φ q̇_d − λ_p e,  q̈_r = q̈_d − λ_p ė,  e_v = q̇ − q̇_r,
//   e_vn = P_φ e_v,  sgn elementwise (sgn 0 = 0).
// The caller passes the desired trajectory already projected onto the
// relocated constraint (P_φ q̇_d = 0, q_d on the surface where the first
// impact happened); the law applies Q_φ(q) to q̇_d once more, as printed.
// β is the estimate frozen at the end of free motion (the paper assumes the
// parameters known in this phase). Between impacts the error dynamics are
//   M ė_v + C e_v + F_v e_v = −λ_in P_φ sgn(e_vn)                         (Eq. 26)
// and V = ½ e_vᵀ M e_v decreases (Eq. 27–28).

#include "control/arm2link_dynamics.hpp"
#include "control/straight_constraint.hpp"
#include "control/types.hpp"

namespace hil::control {

/// Gains of Eq. 25. Defaults: the paper's (Section 5.1), except the boundary
/// layer ε (the paper's pure sgn is ε = 0).
struct TransitionGains {
  Matrix2 F_v = Vector2(10.0, 10.0).asDiagonal();  ///< [N·m·s/rad]
  double lambda_in = 0.6;  ///< discontinuous gain λ_in [N·m]
  double lambda_p = 15.0;  ///< position gain λ_p [1/s]
  /// Boundary layer ε of the discontinuous term [rad/s]: sgn(e_vn) is
  /// replaced by sat(e_vn/ε) (0 = the paper's pure sgn). Default 0.1: with
  /// the 4 ms bus delay the pure relay of Eq. 25 chatters at ~25 Hz and makes
  /// the tool bounce (docs/control.md).
  double sgn_boundary_rad_s = 0.1;
  CoriolisForm coriolis = CoriolisForm::kPaperEq42;

  /// Throws ConfigError unless F_v is SPD, λ_in >= 0, λ_p > 0, finite.
  void validate() const;
};

class TransitionLaw {
 public:
  explicit TransitionLaw(const TransitionGains& gains = {});

  /// Eq. 25 with the frozen estimate beta and the (relocated) constraint.
  /// Cycle-safe, noexcept, no allocation.
  LawOutput compute(const Measurement& m, const JointReference& ref_projected,
                    const Vector3& beta, const StraightConstraint& constraint) const noexcept;

  const TransitionGains& gains() const noexcept { return gains_; }

 private:
  TransitionGains gains_;
};

}  // namespace hil::control
