// CellHardware: the controller's hardware interface to a cell over the bus,
// in the shape of ros2_control's SystemInterface. It brings up what the
// device list says (N CiA 402 drives in CST, one force sensor) and, per
// cycle, reads the state and writes the command at the cycle boundary.
//
//   CellHardware hw(bus, config);   // configure: the masters, nothing sent
//   hw.activate();                  // heartbeat, sensor start, drives enabled (throws)
//   for (;;) {
//     auto r = hw.read(deadline, m);   // SYNC k, sensor request, wait: noexcept
//     auto c = law.step(m);
//     hw.write(c.torque_nm);           // RPDOs, applied at SYNC k+1: noexcept
//   }
//   hw.deactivate();                // zero torque, quick stop, disable, NMT stop
//
// read() and write() never throw and return a HardwareResult with a
// structured cause; the loop decides what a late cycle means, the program
// decides the exit code. Cycle order: docs/design/cycle.md.
#pragma once

#include <array>
#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <span>
#include <string>

#include "control/cell_law.hpp"
#include "drivers/can/can_bus.hpp"
#include "drivers/cell/device_list.hpp"
#include "drivers/cia402/cia402_group.hpp"
#include "hil/controller/drive_feedback_check.hpp"
#include "hil/controller/force_sensor_port.hpp"

namespace hil::controller {

enum class HardwareStatus : std::uint8_t {
  kOk = 0,  ///< every device answered this cycle
  kLate,    ///< feedback missed the deadline: the previous values are held
  kError,   ///< a device fault, a bus error or a protocol violation: stop
};

/// Why a cycle was late or failed. Plain data (cycle-safe); describe()
/// turns it into words at the program boundary.
struct HardwareFault {
  enum class Kind : std::uint8_t {
    kNone = 0,
    kNotActive,          ///< read/write before activate() or after deactivate()
    kSyncSendFailed,     ///< the SYNC could not be sent
    kSensorSendFailed,   ///< the sensor's request could not be sent
    kCommandSendFailed,  ///< an RPDO could not be sent
    kDriveFeedbackLate,  ///< drives in missing_mask sent no TPDO before the deadline
    kSensorReplyLate,    ///< the sensor's sample did not come before the deadline
    kDriveFault,         ///< drive `node_id` reports a fault (statusword, error_code)
    kDriveHeartbeatLost, ///< drive `node_id`'s heartbeat timed out
    kSensorFault,        ///< the sensor's sample is not usable (status_word)
    kBusOff,             ///< the master's CAN controller reported bus-off (CAN_ERR_BUSOFF)
    kForeignMaster,      ///< a SYNC or NMT command another node sent (error_code: its COB-ID)
    /// Drive `node_id`'s TPDO1 fails the plausibility check `check`
    /// (FeedbackVerdict::Kind): `value` against `limit` [rad/s].
    kImplausibleFeedback,
    /// Drive `node_id` is not in Operation enabled though this controller
    /// commands it to be (statusword); drive_state_check.hpp.
    kDriveNotEnabled,
    /// Drive `node_id` reports internal limit active (statusword bit 11)
    /// for a target torque within its 0x6072: `value` the sent target,
    /// `limit` 0x6072 [‰]; drive_state_check.hpp.
    kDriveLimitsUnsentTarget,
    /// Drive `node_id`'s torque actual 0x6077 = `value` [N·m] is outside the
    /// span of the commands it was given by more than `limit` [N·m];
    /// drive_torque_check.hpp.
    kTorqueActualMismatch,
    /// The sensor's force |F| = `value` exceeds the contact force limit
    /// `limit` [N] (CellHardwareConfig::contact_force_limit_n).
    kContactForceLimit,
  };
  Kind kind = Kind::kNone;
  std::uint32_t missing_mask = 0;  ///< kDriveFeedbackLate: bit j = drive j
  std::uint8_t node_id = 0;        ///< the drive concerned
  std::uint16_t statusword = 0;    ///< drive 0x6041, or the sensor's status word
  std::uint16_t error_code = 0;    ///< drive's last EMCY error code
  std::uint8_t error_detail = 0;   ///< its EMCY manufacturer byte 0 (the reason of a 0x8100)
  std::uint8_t check = 0;          ///< kImplausibleFeedback: the FeedbackVerdict::Kind
  double value = 0.0;              ///< the checked quantity (see the kind)
  double limit = 0.0;              ///< its limit (see the kind)
};

/// How long deactivate() waits after a bus-off for the CAN controller to
/// restart before it sends the stop sequence: longer than the usual
/// restart-ms (100 ms) and the drives' heartbeat supervision (0.5 s), so a
/// restarting bus always gets the sequence; a bus that never restarts
/// leaves the stop to the drives' own supervision (docs/safety.md).
inline constexpr std::chrono::milliseconds kBusOffRestartWait{2000};

/// How far a drive's torque actual may lie outside the span of its last
/// commands, per mille of its rated torque 0x6076 (drive_torque_check.hpp).
inline constexpr double kTorqueActualTolerancePermille = 20.0;

struct HardwareResult {
  HardwareStatus status = HardwareStatus::kOk;
  HardwareFault fault;
  bool ok() const noexcept { return status == HardwareStatus::kOk; }
};

struct CellHardwareConfig {
  hil::cell::DeviceList devices;
  std::vector<hil::cia402::DriveMasterConfig> drives;  ///< one per devices.drives entry, same order
  hil::cia402::GroupConfig group;
  ForceSensorPortConfig sensor;  ///< the sensor port's own settings (CiA 401: the scaling)
  /// The plausibility limits of the drives' TPDO1 (drive_feedback_check.hpp).
  DriveFeedbackLimits feedback_limits;
  /// read() stops (kContactForceLimit) when the sensor's |F| exceeds this
  /// [N]; 0: no limit. docs/safety.md, "Corrupted PDOs".
  double contact_force_limit_n = 0.0;
};

class CellHardware {
 public:
  /// configure: builds the drive masters and the sensor port from the
  /// device list (nothing is sent). Throws hil::cell::DeviceListError /
  /// cia402::DriveError for an inconsistent list. The bus must outlive this.
  CellHardware(can::CanBus& bus, CellHardwareConfig config);
  /// Stops the heartbeat; does not deactivate (call deactivate()).
  ~CellHardware();
  CellHardware(const CellHardware&) = delete;
  CellHardware& operator=(const CellHardware&) = delete;

  /// Torques [N·m] for the joints from the drives' measurement (positions,
  /// velocities; no force), e.g. CellLaw::hold. Must not throw.
  using HoldTorque = std::function<void(const hil::control::CellMeasurement&, std::span<double> torque_nm)>;

  /// activate: master heartbeat, sensor start-up, every drive configured and
  /// walked to Operation enabled. Each cycle of the walk sends `hold`'s
  /// torques (zero if empty), so a drive holds the arm from the SYNC at
  /// which it is enabled and its brake opens. Blocking, not for the cycle.
  /// Throws the driver's error naming the device and step, after disabling
  /// whatever was enabled.
  void activate(const HoldTorque& hold = {});
  /// The sensor's identity after activate() (for the log).
  std::string sensor_identity() const { return sensor_->identity(); }

  /// One cycle's input: sends SYNC k (and the sensor's request unless
  /// `use_sensor` is false and the sensor only answers requests), then
  /// receives until every drive's TPDOs and the sensor's sample of k (if
  /// requested or sent on every SYNC) arrived or `deadline` passes. Fills m.q_rad,
  /// m.qdot_rad_s (joint side: the motor encoder over the gear ratio), the
  /// load-side encoders (when every drive has one), m.joints and the wrench; a late device's previous values
  /// are held (kLate). Cycle-safe, noexcept.
  HardwareResult read(std::chrono::steady_clock::time_point deadline, hil::control::CellMeasurement& m,
                      bool use_sensor = true) noexcept;
  /// One cycle's output: the joint torques [N·m] of joints [0, joint_count())
  /// as RPDOs (applied by the drives at the next SYNC), divided by each
  /// drive's gear ratio into motor torques. Cycle-safe, noexcept.
  HardwareResult write(std::span<const double> torque_nm) noexcept;
  /// Zero torque, quick stop, disable voltage, NMT stop, heartbeat off
  /// (after a bus-off, once the CAN controller restarted: kBusOffRestartWait).
  /// Idempotent, never throws.
  void deactivate() noexcept;

  /// Tare the sensor over its next n usable samples. Cycle-safe.
  void tare(int n_samples) noexcept { sensor_->tare(n_samples); }
  /// SYNCs sent so far (bring-up included); the last read's is sync_count().
  std::uint64_t sync_count() const noexcept { return group_->cycle(); }
  std::size_t joint_count() const noexcept { return config_.devices.drives.size(); }
  bool active() const noexcept { return active_; }
  const CellHardwareConfig& config() const noexcept { return config_; }

  /// The fault in words, e.g. "no TPDO from drive(s) 1 2" or "drive node 2
  /// reports a fault (statusword 0x0218, error code 0x2310)". Not cycle-safe.
  std::string describe(const HardwareFault& fault) const;

 private:
  HardwareResult check_drives() const noexcept;
  // The plausibility of each drive's answer this cycle: TPDO1 (position,
  // velocity) and the statusword against the last command.
  HardwareResult check_plausibility() noexcept;
  HardwareResult check_torque_actual(std::size_t j) noexcept;

  can::CanBus& bus_;
  CellHardwareConfig config_;
  std::unique_ptr<hil::cia402::Cia402Group> group_;
  std::unique_ptr<ForceSensorPort> sensor_;
  ForceSample last_sample_;
  bool active_ = false;
  std::vector<hil::cia402::DriveCommand> commands_;  // sized at configure
  std::vector<std::int32_t> sent_target_permille_;    // the last RPDO's 0x6071 per drive
  // Per drive, the targets of the last kTorqueHistory RPDOs sent [N·m as
  // the drive reads them], newest first; valid once that many were sent in
  // a row (a failed send starts again).
  static constexpr std::size_t kTorqueHistory = 9;
  std::vector<std::array<double, kTorqueHistory>> sent_torque_nm_;
  std::size_t sent_in_a_row_ = 0;
  DriveFeedbackCheck feedback_check_;
};

}  // namespace hil::controller
