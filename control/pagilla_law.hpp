#pragma once
// Pagilla & Yu (2001) as a CellLaw: the three-phase surface-finishing
// controller (SurfaceFinishingController) behind the cell interface, with
// the sensor's force mapped to the world frame W by the controller's own
// model of the arm:
//   f_W = R(θ) f_S,  θ = q1 + q2 + θ_mount   (the sensor turns with link 2,
//                                              its x axis θ_mount from the link)
//   f_n = nᵀ f_W, f_t = tᵀ f_W               (n, t of the constraint, Sec. 2)
// Signals logged per cycle (controller.csv): q_d, q̇_d, x, x_d, the
// tangential/normal position errors, f_n, f_t, f_W, p̂, ξ̂. The segment is
// the task's (to_string(Segment)) or "free_motion_lap" during the free-motion
// laps before it (ControllerConfig::free_motion_laps).

#include <memory>

#include "control/cell_law.hpp"
#include "control/surface_finishing_controller.hpp"

namespace hil::control {

struct PagillaLawConfig {
  /// Laws, gains, trajectory, the controller's arm model; its
  /// trajectory.surface_y_m is the nominal surface y_s the tool touches.
  ControllerConfig controller;
  /// The controller's model of the tool radius r [m]: the controlled point
  /// x(q) is the tool centre (TCP at the end of link 2), which touches the
  /// nominal surface y_s when it is at y_s − r, so that is the surface the
  /// centre follows (the law's constraint and trajectory use y_s − r).
  double tool_radius_m = 0.005;
  double sensor_mount_angle_rad = 0.0;  ///< the controller's belief of the sensor's mount angle θ_mount
};

/// f_W = R(q1 + q2 + mount) f_S (x, y) [N]. Cycle-safe.
Vector2 planar_force_in_world(const Vector3& force_S_n, double q1_rad, double q2_rad, double mount_rad) noexcept;

class PagillaLaw final : public CellLaw {
 public:
  static constexpr std::size_t kJoints = 2;

  /// Validates the configuration; throws ConfigError naming the bad value.
  explicit PagillaLaw(const PagillaLawConfig& config);

  /// The SurfaceFinishingController's configuration of `config`: the
  /// trajectory's surface moved to the tool centre's, y_s − r. Throws
  /// ConfigError for a negative or non-finite tool radius.
  static ControllerConfig centre_config(const PagillaLawConfig& config);

  std::size_t joint_count() const noexcept override { return kJoints; }
  CellCommand step(const CellMeasurement& m) noexcept override;
  std::span<const LawSignal> signals() const noexcept override;
  double task_duration_s() const noexcept override;
  std::string check_start(const CellMeasurement& m) const override;
  void reset() noexcept override { controller_.reset(); }

  const SurfaceFinishingController& controller() const noexcept { return controller_; }
  const PagillaLawConfig& config() const noexcept { return config_; }

 private:
  PagillaLawConfig config_;
  SurfaceFinishingController controller_;
};

}  // namespace hil::control
