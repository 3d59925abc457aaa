// The spring balancer of Uddin & Nasu's suspension system: a balancer on a
// trolley that rolls along an overhead rail; its cable lifts the five-bar
// arm's end point with the lifting force F_b (Eq. 12: G(q) + F_f(q) = Jᵀ F_b
// is the balance the paper asks of it).
//
// A real balancer, not an ideal vertical force (docs/fivebar.md, "Plant"):
//   stroke law      |F| = max(0, F_b + k_s (s − s_nom)),  s = clamp(L, 0, s_max)
//                   L = |p_WR_W − p_WE_W| the cable length (trolley R to end E)
//   direction       F_W = |F| (p_WR_W − p_WE_W) / L  (from the end point to the trolley)
//   trolley         m_t ẍ_t = F_x − b_t ẋ_t − F_r sgn(ẋ_t),
//                   F_x = |F| (x_E − x_t)/L (the cable's pull on the trolley),
//                   F_r = μ_r N, N = m_t g + |F| (y_rail − y_E)/L (rolling resistance;
//                   sticks while |F_x| <= F_r): the trolley lags a moving end
//                   point, so the cable leans while moving, and catches up.
// Frames: W (x along the rail, y up, gravity −y); the rail is the line
// y = rail_height_m in the arm's plane z = 0.
#pragma once

#include <Eigen/Core>

namespace hil::plant {

struct SpringBalancerParams {
  double lift_force_n = 12.0;                  ///< F_b at the nominal stroke [N]; 0 disables the balancer
  double spring_rate_n_per_m = 3.0;            ///< k_s: force rise per metre of cable paid out [N/m]
  double nominal_stroke_m = 0.50;              ///< s_nom: cable length at which |F| = F_b [m]
  double max_stroke_m = 1.30;                  ///< s_max: the balancer's cable travel [m]
  double rail_height_m = 0.75;                 ///< y of the overhead rail in W [m]
  double trolley_mass_kg = 0.80;               ///< m_t: trolley + balancer body moving on the rail [kg]
  double trolley_rolling_friction = 0.01;      ///< μ_r: rolling resistance per newton of rail load [-]
  double trolley_damping_n_s_per_m = 2.0;      ///< b_t: viscous drag of the rollers [N·s/m]
  double gravity_m_s2 = 9.81;                  ///< g for the trolley's rail load [m/s²]

  bool enabled() const noexcept { return lift_force_n > 0.0; }
  /// Throws PlantError naming the bad value (negative force or rate,
  /// non-positive mass/stroke, s_nom outside [0, s_max], negative friction).
  void validate() const;
};

class SpringBalancer {
 public:
  /// Throws PlantError for invalid parameters. The trolley starts at x = 0, at rest.
  explicit SpringBalancer(const SpringBalancerParams& params);

  /// Puts the trolley at rest straight above p_WE_W (setup path, cycle-safe).
  void place_above(const Eigen::Vector3d& p_WE_W) noexcept;
  /// Puts the trolley at x_m [m] with velocity v_m_s [m/s] (setup path, tests).
  void set_trolley(double x_m, double v_m_s) noexcept;

  /// |F| [N] of the stroke law at cable length L_m [m]. Cycle-safe.
  double force_magnitude_n(double cable_length_m) const noexcept;
  /// The force F_W [N] the cable exerts on the end point at p_WE_W [m] with
  /// the trolley where it is now (zero when disabled). Cycle-safe.
  Eigen::Vector3d force_on_end_W(const Eigen::Vector3d& p_WE_W) const noexcept;
  /// Advances the trolley by h_s [s] under the cable's pull towards
  /// p_WE_W (explicit in the cable force, implicit in friction). Cycle-safe.
  void step(double h_s, const Eigen::Vector3d& p_WE_W) noexcept;

  /// Trolley point p_WR_W [m] (on the rail, z = 0), position x [m] and velocity [m/s].
  Eigen::Vector3d trolley_point_W() const noexcept { return {x_m_, params_.rail_height_m, 0.0}; }
  double trolley_x_m() const noexcept { return x_m_; }
  double trolley_velocity_m_s() const noexcept { return v_m_s_; }
  const SpringBalancerParams& params() const noexcept { return params_; }

 private:
  SpringBalancerParams params_;
  double x_m_ = 0.0;
  double v_m_s_ = 0.0;
};

}  // namespace hil::plant
