#pragma once
// Desired task trajectory C–D–A–B–C of Pagilla & Yu (2001), Section 5 / Fig. 3,
// in the docs/cells/pagilla.md frame (surface y = y_s, free side y < y_s, feed along +x):
//
//   C→D  free motion home C to D, quintic point-to-point (rest to rest).
//   D→A  approach: y goes from y_s − standoff to y_s by a quintic with zero
//        velocity and zero acceleration at A, so without uncertainty the tool
//        lands with zero normal velocity exactly at the nominal surface; at
//        the same time x accelerates smoothly from rest to the feed speed v
//        (quintic Hermite, ẋ = v·(3τ² − 2τ³)), so D = (x_A − v T_DA/2, y_s − standoff).
//   A→B  constant feed x = x_A + v (t − t_A), y = y_s, for v·T_AB metres
//        (docs/cells/pagilla.md). No ramp inside A–B: the feed speed is already v at A.
//   B→C  leave: y quintic back to y_C (zero velocity/acceleration at B), x
//        quintic Hermite from (x_B, v, 0) to (x_C, 0, 0).
//   after t_total: hold at C.
// Every boundary has matching position, velocity and acceleration, so the
// acceleration is continuous everywhere (jerk is not).
// Defaults give 3 + 3 + 4 + 2 = 12 s (A–B between 6 and 10 s, as the paper's
// finishing plots).

#include <array>

#include "control/arm2link_kinematics.hpp"
#include "control/types.hpp"

namespace hil::control {

enum class Segment {
  kHomeToD = 0,   ///< C→D, free motion
  kApproachDA,    ///< D→A, approach to the nominal surface
  kFeedAB,        ///< A→B, constant feed on the surface
  kRetreatBC,     ///< B→C, leave and return home
  kDone,          ///< after the task: hold at C (also before t = 0)
};

/// Short lower-case name ("home_to_d", "approach_da", "feed_ab",
/// "retreat_bc", "done"), static storage. Cycle-safe.
const char* to_string(Segment segment) noexcept;

struct TrajectoryParams {
  Vector2 home_C_m = Vector2(0.20, 0.35);  ///< home C [m]
  double surface_y_m = 0.55;   ///< nominal surface y_s [m] (docs/cells/pagilla.md)
  double start_A_x_m = -0.25;  ///< x of A [m] (docs/cells/pagilla.md A = (−0.25, y_s))
  double standoff_D_m = 0.05;  ///< D is this far below the nominal surface [m]
  double feed_speed_m_s = 0.07;///< v along A–B [m/s] (paper: 0.07 or 0.14)
  double t_CD_s = 3.0;         ///< duration C→D [s]
  double t_DA_s = 3.0;         ///< duration D→A [s]
  double t_AB_s = 4.0;         ///< duration A→B [s]
  double t_BC_s = 2.0;         ///< duration B→C [s]
  Elbow elbow = Elbow::kPositive;  ///< inverse-kinematics branch for q_d

  /// Throws ConfigError naming the bad value: durations finite and > 0,
  /// 0 < v <= 2 m/s, standoff > 0, all finite, C strictly on the free side.
  void validate() const;
};

/// One task-space sample.
struct TaskSample {
  Segment segment = Segment::kDone;
  double segment_time_s = 0.0;  ///< time since the segment started [s]
  Vector2 x_d_m = Vector2::Zero();
  Vector2 xdot_d_m_s = Vector2::Zero();
  Vector2 xddot_d_m_s2 = Vector2::Zero();
};

class TaskTrajectory {
 public:
  /// Builds the path and checks that every point of it is reachable with the
  /// chosen elbow, away from the singularity (|sin q2| >= 0.05). Throws
  /// ConfigError with the offending time and point otherwise. Setup path.
  TaskTrajectory(const TrajectoryParams& params, const Arm2LinkGeometry& geometry);

  /// Desired x_d, ẋ_d, ẍ_d at t_s (any t: held at C outside [0, total]).
  /// Cycle-safe, noexcept.
  TaskSample sample(double t_s) const noexcept;

  /// Joint reference via inverse kinematics, J and J̇ (see
  /// Arm2LinkKinematics::joint_reference). False if unreachable. Cycle-safe.
  bool joint_reference(const TaskSample& s, JointReference& out) const noexcept;

  const TrajectoryParams& params() const noexcept { return params_; }
  const Arm2LinkKinematics& kinematics() const noexcept { return kin_; }
  Vector2 point_A() const noexcept { return A_; }
  Vector2 point_B() const noexcept { return B_; }
  Vector2 point_C() const noexcept { return params_.home_C_m; }
  Vector2 point_D() const noexcept { return D_; }
  /// Start time of a segment [s] (kDone: total duration).
  double segment_start_s(Segment segment) const noexcept;
  double total_duration_s() const noexcept { return t_end_[3]; }

 private:
  TrajectoryParams params_;
  Arm2LinkKinematics kin_;
  Vector2 A_, B_, D_;
  std::array<double, 4> t_end_{};  // end times of C→D, D→A, A→B, B→C
};

}  // namespace hil::control
