#pragma once
// The law interface of a cell: what the controller's cycle calls, whatever
// the robot. One implementation per robot (PagillaLaw: Pagilla & Yu 2001);
// the loop (hil/controller/control_loop.hpp) is written once against it.
//
//   CellMeasurement m = hardware.read(...);   // encoders + the force sensor
//   CellCommand c = law.step(m);              // noexcept, no allocation, no clock
//   hardware.write(c.torque_nm);
//
// Everything is SI. The force sensor's wrench comes in the sensor frame S
// (as the sensor reports it, bias removed); each law maps it to the frames
// it works in with its own model of the robot (never the plant's truth).
// A law also names the per-cycle signals it logs (controller.csv columns
// between the joint states and the torques).

#include <array>
#include <cstddef>
#include <optional>
#include <span>
#include <string>

#include "control/types.hpp"

namespace hil::control {

/// Most actuated joints a cell may have (fixed-size arrays in the cycle).
inline constexpr std::size_t kMaxJoints = 6;
/// Most signals a law may log per cycle.
inline constexpr std::size_t kMaxLawSignals = 32;

/// One cycle's measurement. Entries [0, joints) are valid.
struct CellMeasurement {
  double t_s = 0.0;         ///< task time of the sample [s] (0 at the task start)
  double period_s = 0.004;  ///< control period [s] (> 0)
  std::size_t joints = 0;   ///< actuated joints measured
  std::array<double, kMaxJoints> q_rad{};       ///< joint positions [rad] (motor encoders)
  std::array<double, kMaxJoints> qdot_rad_s{};  ///< joint velocities [rad/s]
  /// Load-side (link) encoders, for cells whose joints are elastic (a
  /// second encoder after the transmission; ElasticImpedanceLaw): link
  /// positions and velocities, valid when has_load_side. The rigid cells
  /// leave them unset; q_rad/qdot_rad_s stay the motor side.
  bool has_load_side = false;
  std::array<double, kMaxJoints> q_load_rad{};       ///< link positions [rad] (load-side encoders)
  std::array<double, kMaxJoints> qdot_load_rad_s{};  ///< link velocities [rad/s]
  Vector3 force_S_n = Vector3::Zero();    ///< force on the tool, sensor frame S [N]
  Vector3 torque_S_nm = Vector3::Zero();  ///< torque about the sensor origin, in S [N·m]
};

/// A per-cycle signal a law logs: its column name (with unit) and the
/// significant digits it is written with.
struct LawSignal {
  const char* name;
  int digits;
};

/// Something a law reports once (a phase switch), text NUL-terminated.
struct LawEvent {
  double t_s = 0.0;
  std::array<char, 160> text{};
  const char* c_str() const noexcept { return text.data(); }
};

enum class LawStatus {
  kOk = 0,
  kInvalidMeasurement,    ///< non-finite input or period <= 0: zero torque
  kReferenceUnreachable,  ///< the reference left the workspace: previous reference held
  /// Sustained torque saturation (the arm cannot hold itself, e.g. no
  /// balancer lift): the law has stopped the task and commands zero torque
  /// from now on (latched until reset()). The loop should end the task as a
  /// fault: deactivate the drives (quick stop) and exit non-zero. FivebarLaw.
  kSaturationStop,
};

const char* to_string(LawStatus status) noexcept;

/// What one step computed. Entries [0, joints) of torque_nm are commanded.
struct CellCommand {
  LawStatus status = LawStatus::kOk;
  std::array<double, kMaxJoints> torque_nm{};  ///< motor torques to command [N·m] (within the limits)
  const char* phase = "";     ///< name of the law's phase (static text)
  const char* segment = "";   ///< name of the trajectory segment (static text)
  std::array<double, kMaxLawSignals> signals{};  ///< values of signals(), in order
  std::optional<LawEvent> event;  ///< set in the cycle where something happened
};

class CellLaw {
 public:
  virtual ~CellLaw() = default;

  /// Actuated joints the law commands (the cell's drive count). Cycle-safe.
  virtual std::size_t joint_count() const noexcept = 0;
  /// One control cycle. Cycle-safe: noexcept, no allocation, no clock.
  virtual CellCommand step(const CellMeasurement& m) noexcept = 0;
  /// The signals step() fills, in order (at most kMaxLawSignals). Cycle-safe.
  virtual std::span<const LawSignal> signals() const noexcept = 0;
  /// Length of the task [s] (the run lasts this long plus the pacing's extra time).
  virtual double task_duration_s() const noexcept = 0;
  /// Whether the measured state is a valid start of the task (e.g. the tool
  /// at home); empty if so, else what is wrong and how to fix it. Setup path
  /// (allocates on failure only).
  virtual std::string check_start(const CellMeasurement& m) const = 0;
  /// Back to the start of the task. Cycle-safe.
  virtual void reset() noexcept = 0;
  /// Torques [N·m] that hold the arm still where it was at the first call
  /// since reset(), without the task (the loop commands them while it pads
  /// to the task's start and tares the sensor): zero for an arm that gravity
  /// does not move (the default), a position hold with gravity and balancer
  /// compensation for one that it does. Writes torque_nm[0, joint_count()).
  /// Cycle-safe.
  virtual void hold(const CellMeasurement& m, std::span<double> torque_nm) noexcept {
    (void)m;
    for (double& t : torque_nm) t = 0.0;
  }
};

}  // namespace hil::control
