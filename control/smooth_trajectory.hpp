#pragma once
// A straight line p_a -> p_b whose reference is continuous up to the fourth
// derivative (Hypothesis 2.1 of Barasuol et al.): the speed rises from rest
// to the cruise speed v_c over t_a with the 9th-order smooth step
//   σ(τ) = 126τ⁵ − 420τ⁶ + 540τ⁷ − 315τ⁸ + 70τ⁹      (σ(0) = 0, σ(1) = 1,
//                                                   σ', σ'', σ''', σ'''' = 0 at both ends)
// cruises, and falls back to rest over the last t_a (mirror image). With
// Σ(τ) = ∫₀^τ σ = 21τ⁶ − 60τ⁷ + 67.5τ⁸ − 35τ⁹ + 7τ¹⁰ (Σ(1) = ½), L = |p_b − p_a|:
//   s(t) = v_c t_a Σ(t/t_a)                0 <= t < t_a
//        = v_c (t − t_a/2)                 t_a <= t <= T − t_a
//        = L − v_c t_a Σ((T − t)/t_a)      T − t_a < t <= T,   T = L/v_c + t_a
// p = p_a + s u: position, velocity, acceleration, jerk and snap are
// continuous everywhere (the speed's first four derivatives vanish at the
// joints), so z_d's second derivative exists (Eq. 9, 15). p_a before 0,
// p_b after T. The rest-to-rest form has no cruise (v_c = L / t_a, T = 2 t_a).

#include "control/types.hpp"

namespace hil::control {

struct SmoothSample {
  Vector2 p_m = Vector2::Zero();         ///< position [m]
  Vector2 v_m_s = Vector2::Zero();       ///< velocity [m/s]
  Vector2 a_m_s2 = Vector2::Zero();      ///< acceleration [m/s²]
  Vector2 jerk_m_s3 = Vector2::Zero();   ///< third derivative [m/s³]
  Vector2 snap_m_s4 = Vector2::Zero();   ///< fourth derivative [m/s⁴]
};

class SmoothTrajectory {
 public:
  /// Throws ConfigError (naming the value) unless the points are finite and
  /// distinct, v_c > 0, t_a > 0 and the ramps fit (L >= v_c t_a). Setup path.
  SmoothTrajectory(const Vector2& p_a_m, const Vector2& p_b_m, double cruise_speed_m_s, double ramp_s);
  /// Rest to rest in duration_s (two ramps, no cruise). Setup path.
  static SmoothTrajectory rest_to_rest(const Vector2& p_a_m, const Vector2& p_b_m, double duration_s);

  /// The reference at t [s]. Cycle-safe.
  SmoothSample sample(double t_s) const noexcept;

  double duration_s() const noexcept { return T_; }
  double ramp_s() const noexcept { return t_a_; }
  double cruise_speed_m_s() const noexcept { return v_; }
  const Vector2& start_m() const noexcept { return a_; }
  const Vector2& end_m() const noexcept { return b_; }
  const Vector2& direction() const noexcept { return u_; }

 private:
  Vector2 a_, b_, u_;
  double L_, v_, t_a_, T_;
};

/// σ(τ) and its first four derivatives at τ (clamped to [0, 1]). Cycle-safe.
void smooth_step_9(double tau, double out[5]) noexcept;

}  // namespace hil::control
