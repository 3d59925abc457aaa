#pragma once
// Uddin & Nasu's hybrid position/force law (Eq. 13) as a CellLaw for the
// five-bar arm with a spring balancer. Raibert–Craig selection: position
// along the surface tangent t (the path direction), force along the surface
// normal n (unit, pointing from the surface to the arm's free side).
//   a    = t tᵀ [ẍ_d + K_v (ẋ_d − ẋ) + K_p (x_d − x)] − n k_vn (nᵀ ẋ)
//   e_f  = f_d − f_n,   f_n = nᵀ f_W (f_W: force of the surface on the tool)
//   f_c  = −n [f_d + k_fp e_f + k_f ∫ e_f dt]      (force the tool applies)
//   τ    = M J⁻¹ (a − J̇ q̇) + H + G + F_f − Jᵀ F_b + Jᵀ f_c          (Eq. 13)
//   τ_i  <- clamp(τ_i, ±τ_max,i); N consecutive saturated cycles -> stop.
// M, H, G, F_f: FivebarDynamics with the controller's own parameters; F_b =
// (0, lift) W is the configured balancer lift (never the plant's). The
// paper prints no gains: K_p, K_v, k_f are ours; k_vn (normal damping) and
// k_fp (proportional force gain) are additions (an integral-only force loop
// on a stiff wall is undamped), see docs/fivebar_control.md.
// Force sensor: a 3-axis sensor on link 4 at E; its x axis runs along link 4
// from its pivot A (the joint with link 1) to E, at angle q2 + π in W (Eq.
// 1–2: E − A = −l4 (cos q2, sin q2)), turned by the mount angle δ:
//   f_W = R(q2 + π + δ) (f_S,x, f_S,y);  f_S,z (out of the plane) is ignored.
// Phases: "approach" (t < approach_s: the path's first point held along t;
// along n a guarded move toward the surface at approach_speed_m_s until
// f_n reaches contact_force_n, then the force loop; the experiment starts
// in contact at rest), "hybrid" (the blend
// trajectory, t_f), "done" (the end point held), "saturation_stop"
// (latched, zero torque, LawStatus::kSaturationStop).
// Signals: x_d, y_d, x, y, e_path (tᵀ(x_d − x)), e_normal (nᵀ(x − x_d)),
// f_n, f_t (tᵀ f_W), e_f, ∫e_f dt, f_c, the demanded (unclamped) τ1, τ2,
// saturated flags per motor, the consecutive saturated cycle count, the
// contact flag of the guarded approach.

#include <array>

#include "control/blend_trajectory.hpp"
#include "control/cell_law.hpp"
#include "control/fivebar_dynamics.hpp"

namespace hil::control {

struct FivebarLawConfig {
  FivebarMassParams model;  ///< the controller's own model of the arm
  // Task (defaults: the paper's simulation, paper (y, z) -> W (x, y)).
  Vector2 path_start_m = Vector2(0.30, 0.00);
  Vector2 path_end_m = Vector2(0.30, 0.10);
  double t_f_s = 10.0;  ///< motion time
  double t_b_s = 0.5;   ///< blend time
  Vector2 surface_point_m = Vector2(0.30, 0.0);  ///< a point of the surface line
  Vector2 surface_normal = Vector2(-1.0, 0.0);   ///< n, towards the free side (normalised)
  /// δ: the sensor frame's x axis is at q2 + π + δ in W (0: along link 4, A -> E) [rad]
  double sensor_mount_angle_rad = 0.0;
  double f_d_n = 5.0;     ///< desired normal force f_d [N]
  double lift_n = 12.0;   ///< balancer lift F_b along +y W [N]
  // Gains (ours; the paper prints none).
  double k_p_1_s2 = 900.0;  ///< K_p along t [1/s²]
  double k_v_1_s = 60.0;    ///< K_v along t [1/s]
  double k_vn_1_s = 40.0;   ///< normal damping k_vn [1/s]
  double k_fp = 0.5;        ///< proportional force gain [-]
  double k_f_1_s = 10.0;    ///< integral force gain k_f [1/s]
  double force_integral_limit_n = 5.0;  ///< |k_f ∫e_f| bound [N] (anti-windup)
  // Phases and safety.
  double approach_s = 1.0;  ///< hold at the first point before the motion [s]
  /// Guarded approach: speed toward the surface before contact [m/s] (0:
  /// force loop from the first cycle, as printed) ...
  double approach_speed_m_s = 0.002;
  double contact_force_n = 0.5;  ///< ... until f_n reaches this [N] (latched; always in hybrid)
  /// hold(): integral gain of the position hold (with K_p, K_v; stable for
  /// K_i < K_v K_p) [1/s³] and the bound on its K_i ∫e dt [m/s²].
  double hold_k_i_1_s3 = 9000.0;
  double hold_integral_limit_m_s2 = 2.0;
  double hold_s = 0.5;      ///< hold at the end point after the motion [s]
  Vector2 torque_limit_nm = Vector2(2.0, 3.9);  ///< motor limits (Table 2)
  int saturation_stop_cycles = 250;             ///< consecutive saturated cycles that stop the task
  double singularity_margin_rad = 0.2;          ///< path refused if |q2 − q1| within this of 0 or π
  double start_tolerance_m = 0.005;             ///< check_start: |x − path_start| bound
  double start_speed_limit_m_s = 0.01;          ///< check_start: |ẋ| bound ("at rest")

  /// Throws ConfigError naming the bad value. Setup path.
  void validate() const;
};

class FivebarLaw final : public CellLaw {
 public:
  static constexpr std::size_t kJoints = 2;

  /// Validates the configuration and the path against the singularity
  /// margin; throws ConfigError naming the value or the point.
  explicit FivebarLaw(const FivebarLawConfig& config);

  std::size_t joint_count() const noexcept override { return kJoints; }
  CellCommand step(const CellMeasurement& m) noexcept override;
  std::span<const LawSignal> signals() const noexcept override;
  double task_duration_s() const noexcept override;
  std::string check_start(const CellMeasurement& m) const override;
  void reset() noexcept override;
  /// Holds the end point where it was at the first call since reset():
  /// τ = M J⁻¹ (K_p (x_h − x) − K_v ẋ − J̇ q̇) + H + G + F_f − Jᵀ(0, F_b)
  /// (Eq. 12's balance plus a Cartesian PD with the path gains), within the
  /// torque limits, so the arm stays still without touching the part even
  /// where the balancer's true lift differs from the configured one.
  void hold(const CellMeasurement& m, std::span<double> torque_nm) noexcept override;

  const FivebarLawConfig& config() const noexcept { return config_; }
  const FivebarDynamics& dynamics() const noexcept { return dyn_; }
  const BlendTrajectory& trajectory() const noexcept { return traj_; }
  const Vector2& normal() const noexcept { return n_; }
  const Vector2& tangent() const noexcept { return t_; }
  bool stopped() const noexcept { return stopped_; }

 private:
  enum class Phase { kApproach, kHybrid, kDone, kSaturationStop };
  static const char* name(Phase p) noexcept;
  Phase phase_at(double t_s) const noexcept;
  BlendSample reference(double t_s, Phase phase) const noexcept;
  CellCommand stop_command(double t_s, Phase from, const Vector2& tau_demand) noexcept;

  FivebarLawConfig config_;
  FivebarDynamics dyn_;
  BlendTrajectory traj_;
  Vector2 n_, t_;
  double integral_ns_ = 0.0;  ///< ∫ e_f dt [N·s]
  int saturated_cycles_ = 0;
  bool stopped_ = false;
  Phase last_phase_ = Phase::kApproach;
  Vector2 hold_x_m_ = Vector2::Zero();  ///< the end point hold() keeps (latched at its first call)
  Vector2 hold_integral_m_s_ = Vector2::Zero();  ///< ∫(hold_x − x) dt [m·s]
  bool holding_ = false;
  bool in_contact_ = false;  ///< the guarded approach found the surface (latched)
  bool approach_started_ = false;
  double approach_n0_m_ = 0.0;  ///< nᵀx at the approach's first cycle [m]
  double approach_t0_s_ = 0.0;  ///< its task time [s]
};

}  // namespace hil::control
