// The physical cell: ODE world, arm, workpiece (contact law), machining
// process with material removal, and the device physics (drives, F/T
// sensor). No clock, no bus: the owner calls, once per control period,
//   set_torque_commands(τ_k)   (the torques latched at SYNC k, docs/design/cycle.md)
//   drive_sample(j), ft_sample()  (the measurements at t_k)
//   advance_period()           (integrate [t_k, t_k + T] in fixed steps)
// Same inputs give bit-identical outputs (single thread, fixed order).
//
// Per internal step h (plant.step_s; sub-divided by plant.impact_substeps
// while an impact is under way or imminent):
//   1. drive lag: τ_applied += α (sat τ_cmd − τ_applied)
//   2. contact: penetration x = r − (p − s0)·n of the tool circle into the
//      true surface line through s0 = p_s + ζ n with outward normal n
//      (workpiece.surface_point_m / normal; default y = y_s − ζ, n = (0, −1)),
//      within x_min..x_max of the edge coordinate s = pᵀt, contact law →
//      ODE contact joint (soft ERP/CFM, Coulomb friction μ for the probe)
//   3. process: depth of cut δ from the stock profile, process force at the
//      contact point (dBodyAddForceAtPos), stock removed under the tool
//      (process.removal "geometric"); or, for "grinding_energy", the grinding
//      force while the tool touches the edge on the profile's cells and Q h
//      of material taken off as a 45° chamfer (plant/removal_model.hpp)
//   4. dWorldStep; contact force from dJointFeedback
//   5. F/T input: (contact + process) wrench in S about the tool centre, or,
//      with the sensor in the load path (robot.sensor_in_load_path), the
//      sensor spring's wrench between link and tool body
// Every sensor period the sensor takes a sample; every truth period a
// TruthSample goes to the sink; at the end of each period the drives sample
// their encoders.
#pragma once

#include <array>
#include <memory>
#include <span>
#include <vector>

#include <Eigen/Core>

#include "plant/contact_law.hpp"
#include "plant/drive_physics.hpp"
#include "plant/ft_sensor_physics.hpp"
#include "plant/ground_truth.hpp"
#include "plant/material_profile.hpp"
#include "plant/ode_runtime.hpp"
#include "plant/plant_config.hpp"
#include "plant/robot_model.hpp"

namespace hil::plant {

enum class AdvanceStatus { kOk, kBadPeriod };

/// What a load-side encoder reads.
struct LoadSample {
  double position_rad = 0.0;
  double velocity_rad_s = 0.0;
};

class Cell {
 public:
  /// Builds the cell from a validated configuration. Throws PlantError /
  /// PlantConfigError naming the problem. Setup path.
  explicit Cell(const PlantConfig& config);
  ~Cell();
  Cell(const Cell&) = delete;
  Cell& operator=(const Cell&) = delete;

  /// Engages or releases the joints' holding brakes (one per joint; a
  /// robot without brakes ignores it). Cycle-safe.
  void set_joint_brakes(std::span<const bool> engaged) noexcept { robot_->set_joint_brakes(engaged); }

  /// Latches the motor torque commands [N·m] (saturated by the drives).
  /// They act from the next advance on. Cycle-safe.
  void set_torque_commands(std::span<const double> tau_nm) noexcept;

  /// Integrates one control period of `period_s` (a whole number of
  /// internal steps; kBadPeriod otherwise, nothing done) and samples the
  /// drives at its end. Cycle-safe, never throws.
  AdvanceStatus advance_period(double period_s) noexcept;
  /// Same with the configured period.
  AdvanceStatus advance_period() noexcept { return advance_period(config_.sim.period_s); }
  /// Integrates n internal steps without sampling the drives (tests).
  void advance_steps(std::uint64_t n) noexcept;

  /// Actuated joints (= drives) of the cell's robot.
  std::size_t joint_count() const noexcept { return drives_.size(); }
  /// Drive measurement of joint j at the current period boundary.
  const DriveSample& drive_sample(std::size_t j) const noexcept { return drive_samples_[j]; }
  /// Joint j's load-side angle [rad] and rate [rad/s] at the last SYNC edge
  /// (the joint itself for a robot without elasticity).
  const LoadSample& load_sample(std::size_t j) const noexcept { return load_samples_[j]; }
  /// Latest F/T sensor output (taken at or before now).
  const FtSample& ft_sample() const noexcept { return sensor_.latest(); }
  /// Instantaneous ground truth (also what the sink receives).
  TruthSample truth_now() const noexcept;

  /// Optional sink for the truth rows (not owned; nullptr: none).
  void set_truth_sink(TruthSink* sink) noexcept { sink_ = sink; }

  double time_s() const noexcept { return static_cast<double>(steps_) * config_.sim.step_s; }
  std::uint64_t steps() const noexcept { return steps_; }
  const PlantConfig& config() const noexcept { return config_; }
  RobotModel& robot() noexcept { return *robot_; }
  const RobotModel& robot() const noexcept { return *robot_; }
  const ContactLaw& contact_law() const noexcept { return contact_; }
  const MaterialProfile& profile() const noexcept { return profile_; }
  /// Removed volume [m³]: geometric Σ (h0 − h) ds × workpiece.thickness_m,
  /// grinding_energy Σ A_i ds (MaterialProfile::removed_volume_m3).
  double removed_volume_m3() const noexcept { return profile_.removed_volume_m3(config_.workpiece.thickness_m); }
  /// Contact force on the tool [N] in W from the last step.
  const Eigen::Vector3d& contact_force_W() const noexcept { return f_contact_W_; }
  /// Process force on the tool [N] in W from the last step.
  const Eigen::Vector3d& process_force_W() const noexcept { return f_process_W_; }
  /// Normal contact force (along n) of the last step [N].
  double normal_contact_force_n() const noexcept { return f_contact_W_.dot(n_W_); }
  double true_surface_y_m() const noexcept { return config_.workpiece.true_surface_y_m(); }
  /// A point of the true surface line [m] (W): p_s + ζ n.
  const Eigen::Vector3d& true_surface_point_W() const noexcept { return s0_W_; }
  const Eigen::Vector3d& surface_normal_W() const noexcept { return n_W_; }
  const Eigen::Vector3d& feed_direction_W() const noexcept { return t_W_; }
  /// Geometric penetration of the tool into the true surface now [m].
  double penetration_m() const noexcept;
  const DrivePhysics& drive(std::size_t j) const noexcept { return drives_[j]; }

 private:
  void base_step() noexcept;
  void sub_step(double h) noexcept;
  void sample_drives(double period_s) noexcept;
  void emit_truth() noexcept;
  /// The sensor frame S in W now (the tool's S turned by the mount angle).
  Eigen::Matrix3d sensor_frame_W() const noexcept;
  /// The latest F/T output's force projected on the workpiece normal n [N]
  /// (what a sensor log at its own rate shows of f_n), with S as the last
  /// sub-step left it (R_WS_last_: no second kinematics per output).
  double sensor_output_normal_force_n() const noexcept;
  static MaterialProfile make_profile(const ProcessConfig& p);
  static std::vector<DrivePhysics> make_drives(const PlantConfig& c);

  PlantConfig config_;
  OdeWorld ode_;                       // declared before the robot: destroyed after it
  std::unique_ptr<RobotModel> robot_;
  ContactLaw contact_;
  MaterialProfile profile_;
  std::vector<DrivePhysics> drives_;        // one per joint (devices.list.drives), sized at construction
  FtSensorPhysics sensor_;
  std::vector<DriveSample> drive_samples_;
  std::vector<LoadSample> load_samples_;
  std::vector<double> tau_applied_;
  Eigen::Vector3d n_W_{0.0, -1.0, 0.0};  // outward normal of the workpiece (workpiece.normal, docs/plant.md)
  Eigen::Vector3d t_W_{1.0, 0.0, 0.0};   // feed direction: n turned by +90° about z
  Eigen::Vector3d s0_W_{0.0, 0.55, 0.0}; // a point of the true surface line
  Eigen::Vector3d f_contact_W_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d f_process_W_ = Eigen::Vector3d::Zero();
  double depth_of_cut_ = 0.0;
  dJointFeedback feedback_{};
  std::uint64_t steps_ = 0;
  std::uint64_t sensor_every_ = 5;
  std::uint64_t truth_every_ = 10;
  double kw_ = 1e8, kt_ = 1e10;
  // truth window
  double win_max_fn_ = 0.0;
  double win_max_pen_ = -1e9;
  bool win_contact_ = false;
  Eigen::Matrix3d R_WS_last_ = Eigen::Matrix3d::Identity();  // S in W after the last sub-step
  double win_max_sensor_fn_ = -1e300;  // largest sensor output's f_n in the window (none yet: -1e300)
  TruthSink* sink_ = nullptr;
};

}  // namespace hil::plant
