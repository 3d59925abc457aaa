#pragma once
// Straight line p_a -> p_b with parabolic blends (linear segment with
// parabolic blends, LSPB), the reference of Uddin & Nasu's simulation
// (t_f = 10 s, t_b = 0.5 s). With L = |p_b − p_a|, u = (p_b − p_a)/L:
//   v = L / (t_f − t_b)   (cruise speed),   a = v / t_b
//   s(t) = ½ a t²                     0 <= t < t_b
//        = v (t − t_b/2)              t_b <= t <= t_f − t_b
//        = L − ½ a (t_f − t)²         t_f − t_b < t <= t_f
//   p(t) = p_a + s(t) u, ṗ = ṡ u, p̈ = s̈ u; p_a before 0, p_b after t_f.
// Requires 0 < t_b <= t_f / 2.

#include "control/types.hpp"

namespace hil::control {

struct BlendSample {
  Vector2 p_m = Vector2::Zero();        ///< position [m]
  Vector2 v_m_s = Vector2::Zero();      ///< velocity [m/s]
  Vector2 a_m_s2 = Vector2::Zero();     ///< acceleration [m/s²]
};

class BlendTrajectory {
 public:
  /// Throws ConfigError unless the points are finite, t_f > 0 and
  /// 0 < t_b <= t_f/2 (naming the value). Setup path.
  BlendTrajectory(const Vector2& p_a_m, const Vector2& p_b_m, double t_f_s, double t_b_s);

  /// The reference at t [s] (clamped to [0, t_f]). Cycle-safe.
  BlendSample sample(double t_s) const noexcept;

  double duration_s() const noexcept { return t_f_; }
  double blend_s() const noexcept { return t_b_; }
  double cruise_speed_m_s() const noexcept { return v_; }   ///< v = L / (t_f − t_b)
  const Vector2& start_m() const noexcept { return a_; }
  const Vector2& end_m() const noexcept { return b_; }
  /// Unit direction u (x axis if the points coincide).
  const Vector2& direction() const noexcept { return u_; }

 private:
  Vector2 a_, b_, u_;
  double L_, t_f_, t_b_, v_, acc_;
};

}  // namespace hil::control
