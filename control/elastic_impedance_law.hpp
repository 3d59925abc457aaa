#pragma once
// Barasuol, De Pieri & Barreto's cascade impedance control of the
// elastic-joint arm (I.C.) as a CellLaw, with the rigid-model comparison
// (I.C.R.M.) as a second mode. Everything link-side referred (docs/elastic.md):
// q_rad = θ_motor / N (= q2), torque_nm = u = N τ_motor.
//
// I.C. (mode kElastic), needs the load-side encoders (q1, q̇1; Hyp. 2.2):
//   h    = −f_W (the force the tool exerts on the environment)
//   a_d  = J_A⁻¹ (ẍ_d + B_m⁻¹ (D_m x̃̇ + K_m x̃ − h) − J̇_A q̇1),  x̃ = x_d − x
//   z_d  = K⁻¹ [B(q1) a_d + C q̇1 + g1 + J_Aᵀ h]                          (Eq. 9, 11)
//        (= K̄⁻¹[B̄ u0 + C̄ ẋ + ḡ + (I − B̄ B_m⁻¹) h], which gives the closed
//         loop of Eq. 12, B_m x̃̈ + D_m x̃̇ + K_m x̃ = h + B_m B̄⁻¹K̄ z̃)
//   ż_d, z̈_d: z_d's derivatives along the motion (Hyp. 2.1), by a second-
//        order jet: the state is carried ±ε along (q̇1, q̈1, q⃛1) with q̈1
//        from Eq. 1 at the measured z and q⃛1 its derivative at ż; the
//        reference is sampled at t ± ε; ḣ = 0 (the force's rate is not measured)
//   γ    = z̈_d + K_D z̃̇ + K_P z̃,  z̃ = z_d − z                               (Eq. 15)
//   u    = J γ + B_z + G_z + J B⁻¹ J_Aᵀ f_W                                 (Eq. 13)
//        (the last term: the contact force's share of q̈1, which Eq. 3 as
//         printed, for free motion, leaves out)
//   -> z̃̈ + K_D z̃̇ + K_P z̃ = 0                                              (Eq. 16)
// I.C.R.M. (mode kRigidModel): the same impedance on the rigid model, the
// motors' positions taken for the links' (elasticity ignored):
//   u = (B(q2) + J) a_d(q2, q̇2) + C(q2, q̇2) q̇2 + g1(q2) + J_Aᵀ(q2) h
// The force sensor turns with link 2: f_W = R(q11 + q12 + mount) f_S (the
// law's own link angles: q1 for I.C., q2 for I.C.R.M.).
// The command's delay (predict_delay): a CiA 402 drive applies the torque
// received after SYNC k at SYNC k+1, so the measured state is one period
// T old when the command takes effect. With predict_delay the law first
// carries the measured state T ahead under the command in force meanwhile
// (the previous cycle's u) and the measured force held, on its own model
// (I.C.: Eq. 1-2; I.C.R.M.: the rigid model (B + J) q̈ = u − C q̇ − g1 − J_Aᵀ h),
// 4 midpoint steps, and samples the reference at t + T. A discrete
// predictor of the loop delay (docs/elastic.md, "The command's delay").
// Phases: "start" (hold the first point, settle_s), "move" (the smooth
// line, Hyp. 2.1), "done" (hold the end, hold_s).
// Signals: x_d, y_d, x, y (the tip from the load side when measured, else
// from the motors), x̃ (x, y), z_d, z, z̃ per joint, ż_d, z̈_d per joint,
// u per joint, f_W (x, y).

#include <array>

#include "control/cell_law.hpp"
#include "control/elastic_arm_model.hpp"
#include "control/elastic_gain_preconditions.hpp"
#include "control/smooth_trajectory.hpp"

namespace hil::control {

enum class ElasticLawMode {
  kElastic,     ///< I.C.: the paper's cascade (z_d, rotor loop)
  kRigidModel,  ///< I.C.R.M.: the impedance law on the rigid model
};

struct ElasticImpedanceLawConfig {
  ElasticArmParams model;  ///< the controller's own model of the arm
  ElasticLawMode mode = ElasticLawMode::kElastic;
  ImpedanceGains impedance;  ///< B_m, D_m, K_m (Table 5)
  RotorGains rotor;          ///< K_D, K_P (Table 4, critically damped pairing)
  Vector2 path_start_m = Vector2(0.30, 0.15);
  Vector2 path_end_m = Vector2(0.40, 0.15);
  double cruise_speed_m_s = 0.02;  ///< feed along the line
  double ramp_s = 0.5;             ///< smooth speed ramps at both ends
  double settle_s = 0.5;           ///< "start": hold the first point [s]
  double hold_s = 1.0;             ///< "done": hold the end point [s]
  double sensor_mount_angle_rad = 0.0;
  double jet_step_s = 1e-4;             ///< ε of the z_d derivatives [s]
  double singularity_margin = 0.1;      ///< the path needs |sin q12| above this
  double start_tolerance_m = 0.005;     ///< check_start: |x − path_start|
  double start_speed_limit_m_s = 0.01;  ///< check_start: |ẋ|
  bool predict_delay = false;           ///< carry the state one period ahead (see the class doc)

  void validate() const;  ///< throws ConfigError naming the value
};

class ElasticImpedanceLaw final : public CellLaw {
 public:
  static constexpr std::size_t kJoints = 2;

  /// Validates (gains, path inside the workspace); throws ConfigError.
  explicit ElasticImpedanceLaw(const ElasticImpedanceLawConfig& config);

  std::size_t joint_count() const noexcept override { return kJoints; }
  CellCommand step(const CellMeasurement& m) noexcept override;
  std::span<const LawSignal> signals() const noexcept override;
  double task_duration_s() const noexcept override;
  std::string check_start(const CellMeasurement& m) const override;
  void reset() noexcept override;
  /// The same law with the tip's position at the first call since reset()
  /// as a constant reference and no force (gravity and the springs held).
  void hold(const CellMeasurement& m, std::span<double> torque_nm) noexcept override;

  const ElasticImpedanceLawConfig& config() const noexcept { return config_; }
  const ElasticArmModel& model() const noexcept { return model_; }
  const SmoothTrajectory& trajectory() const noexcept { return traj_; }

  /// One cycle's state as the law reads it (link-side referred).
  struct State {
    Vector2 q1, q1d;  ///< links (load side; the motors' in rigid mode without it)
    Vector2 q2, q2d;  ///< rotors
    Vector2 f_W;      ///< environment's force on the tool, W
    bool load_side = false;
  };
  /// What the cascade computed (zero z terms in rigid mode).
  struct Terms {
    Vector2 u = Vector2::Zero(), z_d = Vector2::Zero(), zdot_d = Vector2::Zero(), zddot_d = Vector2::Zero();
    Vector2 z_tilde = Vector2::Zero();
  };

 private:
  enum class Phase { kStart, kMove, kDone };
  static const char* name(Phase p) noexcept;
  Phase phase_at(double t_s) const noexcept;
  SmoothSample reference(double t_s, const SmoothSample* fixed) const noexcept;
  bool read(const CellMeasurement& m, State& s) const noexcept;
  Vector2 desired_link_torque(const Vector2& q, const Vector2& qd, const SmoothSample& r, const Vector2& h,
                              bool with_rotors) const noexcept;
  Terms elastic_terms(const State& s, double t_s, const SmoothSample* fixed) const noexcept;
  Terms rigid_terms(const State& s, double t_s, const SmoothSample* fixed) const noexcept;
  Terms terms(const State& s, double t_s, const SmoothSample* fixed) const noexcept;
  /// The state `dt_s` after `s` under the link-side torque `u_nm` (the class doc).
  State predict(const State& s, const Vector2& u_nm, double dt_s) const noexcept;
  /// The cycle's state and reference time: predicted when predict_delay.
  double lead_s(const CellMeasurement& m) const noexcept;
  void fill_signals(CellCommand& c, const State& s, const SmoothSample& r, const Terms& t) const noexcept;

  ElasticImpedanceLawConfig config_;
  ElasticArmModel model_;
  SmoothTrajectory traj_;
  Phase last_phase_ = Phase::kStart;
  bool holding_ = false;
  SmoothSample hold_ref_;
  Vector2 last_u_nm_ = Vector2::Zero();  ///< the command in force until the next SYNC
  bool has_last_u_ = false;
};

}  // namespace hil::control
