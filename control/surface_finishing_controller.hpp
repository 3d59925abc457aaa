#pragma once
// The complete surface-finishing controller of Pagilla & Yu (2001): desired
// trajectory C–D–A–B–C + phase supervisor + the three laws. This is the one
// object the controller program calls every cycle:
//
//   SurfaceFinishingController ctl(config);        // setup: may throw ConfigError
//   Output out = ctl.step(measurement);            // cycle: noexcept, no allocation
//   write out.tau_nm to the drives
//
// Reference handling (Sec. 3.2 and 3.6): before the first impact the nominal
// trajectory is tracked. At the first impact the constraint is relocated to
// pass through the measured tool position, and from then on, until B, the
// desired trajectory is projected onto the relocated surface (normal
// position on the surface, normal velocity and acceleration zero, so
// P_φ q̇_d = 0). On B→C the desired path starts on the relocated surface and
// blends back to the nominal path with a quintic weight
// w = 1 − (10τ³ − 15τ⁴ + 6τ⁵), τ = (t − t_B)/T_BC, so it stays C².
// Parameter estimates: β̂ adapts in free motion only (frozen in transition
// and constrained motion, Sec. 3.2/3.4); ξ̂ adapts in constrained motion only.
// Torques are clamped to torque_limit_nm (docs/cells/pagilla.md: 245, 40 N·m).

#include <cstddef>
#include <optional>

#include "control/adaptive_free_motion_law.hpp"
#include "control/arm2link_kinematics.hpp"
#include "control/constrained_motion_law.hpp"
#include "control/phase_supervisor.hpp"
#include "control/straight_constraint.hpp"
#include "control/task_trajectory.hpp"
#include "control/transition_law.hpp"
#include "control/types.hpp"

namespace hil::control {

/// Everything the controller needs; all defaults documented in the member
/// structs (paper gains, docs/cells/pagilla.md geometry, 12 s task).
struct ControllerConfig {
  Arm2LinkGeometry geometry;
  TrajectoryParams trajectory;     ///< also defines the nominal surface y_s
  FreeMotionGains free_motion;
  TransitionGains transition;
  ConstrainedGains constrained;
  SupervisorParams supervisor;
  Vector2 torque_limit_nm = Vector2(245.0, 40.0);  ///< |τ_i| clamp [N·m]
  /// On entering constrained motion the desired force ramps from the
  /// measured f_n (>= 0) to f_nd over this time with a smooth (C¹) step, so
  /// the integral force term does not drive the tool into the part at speed
  /// (0 = a step to f_nd, the paper's form) [s]. Unset (default): the
  /// strategy's, f_nd_ramp_s_for_strategy().
  std::optional<double> f_nd_ramp_s;
  /// The ramp of transition control when f_nd_ramp_s is unset [s].
  static constexpr double kTransitionFndRamp_s = 0.3;
  /// The ramp of direct switching when f_nd_ramp_s is unset [s]: a step to
  /// f_nd, as the paper's baseline does.
  static constexpr double kDirectSwitchFndRamp_s = 0.0;
  /// Transition control only: once the impacts have died down (filtered
  /// |v_n| inside the supervisor's band) but the tool rests off the part
  /// (f_n below supervisor.contact_force_n), the transition reference moves
  /// into the surface at this speed until contact is made, so constrained
  /// control starts in stable contact instead of closing a gap under force
  /// control [m/s] (0 = the paper's fixed reference). Capped at 5 mm depth.
  double transition_approach_speed_m_s = 0.0015;
  /// Free-motion laps C→D→C (C→D as in the task, then back along the same
  /// path) run before the task, each 2·t_CD long, so that p̂ (Eq. 23) can
  /// converge before the first impact; the paper's Fig. 4 shows three task
  /// cycles. Task time t = 0 (home C) then comes after the laps. 0 = the
  /// task alone.
  int free_motion_laps = 0;
  /// Sign s of the surface tangent t = s·(1, 0) along which f_t and the
  /// grinding relation f_t = ξ f_n are taken. Default −1: Pagilla & Yu's t_P
  /// points against the feed (Sec. 5.2: with ξ = 1.5 the grinding force
  /// opposes the motion), as the plant applies it (plant/process_model.hpp);
  /// +1 is docs/cells/pagilla.md's t = (1, 0). See docs/control.md §Grinding sign.
  double tangent_sign = -1.0;

  /// Validates every member; throws ConfigError naming the first bad value.
  void validate() const;
  /// f_nd_ramp_s if set, else the strategy's default (0.3 s transition
  /// control, 0 direct switching) [s].
  double f_nd_ramp_s_for_strategy() const noexcept {
    if (f_nd_ramp_s) return *f_nd_ramp_s;
    return supervisor.strategy == SwitchingStrategy::kDirectSwitch ? kDirectSwitchFndRamp_s : kTransitionFndRamp_s;
  }
  /// free_motion_laps · 2 t_CD [s]: when the task's C–D–A–B–C starts.
  double laps_duration_s() const noexcept { return free_motion_laps * 2.0 * trajectory.t_CD_s; }
};

enum class StepStatus {
  kOk = 0,
  kInvalidMeasurement,    ///< non-finite q/q̇/f or period <= 0: τ = 0, state untouched
  kReferenceUnreachable,  ///< IK failed: previous reference reused
};

const char* to_string(StepStatus status) noexcept;

/// One cycle's result. Angles rad, positions m, forces N, torques N·m.
struct Output {
  StepStatus status = StepStatus::kOk;
  Vector2 tau_nm = Vector2::Zero();  ///< torque to command (clamped)
  bool tau_saturated = false;        ///< the law asked for more than the limit
  Phase phase = Phase::kFree;        ///< phase whose law produced tau_nm
  Segment segment = Segment::kDone;  ///< trajectory segment at t_s (kHomeToD during a lap)
  int lap = 0;                       ///< free-motion lap running (1, 2, ...), 0: the task
  Vector2 q_d_rad = Vector2::Zero();
  Vector2 qdot_d_rad_s = Vector2::Zero();
  Vector2 x_d_m = Vector2::Zero();       ///< desired tool position (possibly projected)
  Vector2 xdot_d_m_s = Vector2::Zero();
  Vector2 x_m = Vector2::Zero();         ///< measured tool position x(q)
  Vector2 e_rad = Vector2::Zero();       ///< e = q − q_d
  Vector2 e_v_rad_s = Vector2::Zero();   ///< e_v of the active law
  double e_normal_m = 0.0;      ///< nᵀ(x − x_d) (> 0: on the free side of x_d)
  double e_tangential_m = 0.0;  ///< tᵀ(x − x_d)
  double normal_velocity_m_s = 0.0;  ///< nᵀ J q̇ (> 0 leaving the surface)
  double e_fn_n = 0.0;          ///< f_n − f_nd (constrained phase, else 0)
  double e_vfn_n_s = 0.0;       ///< ∫ e_fn (constrained phase, else 0)
  Vector3 beta_hat = Vector3::Zero();  ///< p̂ = (p̂1, p̂2, p̂3) [kg·m²]
  double xi_hat = 0.0;                 ///< ξ̂
  double surface_offset_m = 0.0;       ///< relocated − nominal surface along n (ζ estimate)
  std::optional<PhaseEvent> event;     ///< switch that happened in this cycle
};

class SurfaceFinishingController {
 public:
  /// Validates config and builds the trajectory; throws ConfigError.
  explicit SurfaceFinishingController(const ControllerConfig& config = {});

  /// One control cycle at m.t_s (0 at home C: the first lap's start, or the
  /// task's without laps). Cycle-safe, noexcept, no allocation, no clock.
  Output step(const Measurement& m) noexcept;

  /// Back to the start of the task (phase free, β̂ = β_0, ξ̂ = ξ̂_0, nominal
  /// surface, empty event log). Cycle-safe.
  void reset() noexcept;

  /// Joint position at home C (for initialising a plant) [rad].
  Vector2 home_joint_position_rad() const noexcept;

  Phase phase() const noexcept { return supervisor_.phase(); }
  const PhaseSupervisor& supervisor() const noexcept { return supervisor_; }
  const TaskTrajectory& trajectory() const noexcept { return trajectory_; }
  const StraightConstraint& constraint() const noexcept { return constraint_; }
  const ControllerConfig& config() const noexcept { return config_; }
  const Vector3& beta_hat() const noexcept { return free_law_.beta_hat(); }
  double xi_hat() const noexcept { return constrained_law_.xi_hat(); }
  /// Desired normal force [N] of the constrained law; cycle-safe.
  void set_f_nd_n(double f_nd_n) noexcept { f_nd_target_n_ = f_nd_n; }

 private:
  TaskSample adjusted_sample(const TaskSample& nominal) const noexcept;
  /// The nominal sample at t_s: a lap's (lap > 0) or the task's.
  TaskSample nominal_sample(double t_s, int& lap) const noexcept;

  ControllerConfig config_;
  Arm2LinkKinematics kin_;
  TaskTrajectory trajectory_;
  StraightConstraint constraint_;
  AdaptiveFreeMotionLaw free_law_;
  TransitionLaw transition_law_;
  ConstrainedMotionLaw constrained_law_;
  PhaseSupervisor supervisor_;
  JointReference last_ref_;
  bool have_ref_ = false;
  double f_nd_target_n_ = 45.0;      // f_nd the ramp ends at [N]
  double f_nd_ramp_start_n_ = 0.0;   // f_n when constrained motion began [N]
  double constrained_since_s_ = 0.0; // when constrained motion began [s]
  double approach_depth_m_ = 0.0;    // transition reference moved into the surface [m]
};

}  // namespace hil::control
