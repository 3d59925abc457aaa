// The faults of `hil faults` (docs/safety.md, "Fault-injection campaigns"):
// the kinds that run in process over the loopback bus, the process kinds
// that need plant and controller as processes (`--bus vcan`: a signal to
// one of them, faults_process_trial.hpp), and one trial's fault
// drawn from its seed: which kind, at which SYNC of the task, for how long,
// on which COB-ID, and the FaultPlan (drivers/can/fault_injecting_bus.hpp)
// that injects it. The same seed gives the same fault (replay).
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "drivers/can/fault_injecting_bus.hpp"
#include "drivers/cell/device_list.hpp"

namespace hil::runner {

enum class FaultKind : std::uint8_t {
  kDrop,            ///< frames of one COB-ID not sent for a while
  kDelay,           ///< frames of one COB-ID sent 1-5 SYNCs late for a while
  kCorrupt,         ///< one bit of the frames of one COB-ID flipped for a while
  kSensorOverload,  ///< the F/T sensor's samples railed (gauges at +32767, status bit 15) for a while
  kDriveEmcy,       ///< one drive sends a fault EMCY
  kSecondMaster,    ///< a second master: NMT to all nodes, or a second SYNC producer
  kErrorPassive,    ///< the controller's CAN controller reports error-passive
  kBusOff,          ///< the controller's CAN controller goes bus-off (sends fail), then restarts
  // The process kinds (--bus vcan): a signal to a process of the run.
  kControllerKill,  ///< the controller process gets SIGKILL (no stop sequence)
  kControllerStop,  ///< the controller process is frozen (SIGSTOP) for freeze_s, then SIGCONT
  kPlantKill,       ///< the plant process (the drives and the sensor) gets SIGKILL
};

/// Every in-process kind, in campaign order.
const std::vector<FaultKind>& in_process_fault_kinds();
/// Every process kind (plant and controller as processes over vcan), in campaign order.
const std::vector<FaultKind>& process_fault_kinds();
/// True for controller_kill, controller_stop and plant_kill.
bool is_process_kind(FaultKind kind) noexcept;
const char* to_string(FaultKind kind);
/// The kind named `name` ("drop", "sensor_overload", "controller_kill"; a
/// '-' may stand for each '_'); nullopt otherwise.
std::optional<FaultKind> fault_kind(std::string_view name);

/// The freeze of controller_stop: log-uniform in [kMinFreezeS, kMaxFreezeS].
/// 20 ms is 5 periods of 4 ms, more than a default pacing.max_late_cycles
/// (2) of missing feedback; 1 s is the drives' supervision bound of the
/// process scenario (SYNC loss 250 x 4 ms; the heartbeat consumer fires at
/// 0.5 s), so freezes below and above the drives' heartbeat timeout both
/// occur (docs/safety.md).
inline constexpr double kMinFreezeS = 0.020;
inline constexpr double kMaxFreezeS = 1.0;

/// The task's SYNCs in lockstep pacing: the n-th SYNC starts plant time
/// (n − 1) · period_s; faults fall in [first_sync, last_sync].
struct TaskSyncs {
  std::uint64_t first_sync = 0;
  std::uint64_t last_sync = 0;
  double period_s = 0.004;
};

/// One trial's fault: what the plan injects, and in words.
struct FaultSpec {
  FaultKind kind = FaultKind::kDrop;
  std::uint64_t seed = 0;
  std::uint64_t at_sync = 0;          ///< the fault starts with this SYNC
  std::uint64_t duration_syncs = 0;   ///< how long it lasts (0: one event)
  double freeze_s = 0.0;              ///< controller_stop: SIGSTOP to SIGCONT [s, wall]
  std::string detail;                 ///< e.g. "drop 0x181 (TPDO1 of drive 1) for 37 SYNCs"
  std::vector<can::FrameFault> frame_faults;
  std::vector<can::InjectedFrame> injected_frames;
  std::vector<can::InjectedError> injected_errors;

  /// Plant time [s] at which the fault starts: (at_sync − 1) · period.
  double at_s(double period_s) const noexcept { return (static_cast<double>(at_sync) - 1.0) * period_s; }
  /// A new plan with this fault (no injector set).
  std::shared_ptr<can::FaultPlan> make_plan() const;
};

/// The seed of trial `trial` (0-based) of `kind` in a campaign of
/// `campaign_seed` (splitmix64 of the three; never 0).
std::uint64_t trial_seed(std::uint64_t campaign_seed, FaultKind kind, int trial) noexcept;

/// Draws the fault of a trial from its seed, for the cell `devices` (its
/// COB-IDs) and the task's SYNCs (a process kind: the SYNC from which the
/// signal is sent, and the freeze). Deterministic. Throws std::invalid_argument
/// for sensor_overload on a cell without an ATI sensor.
FaultSpec draw_fault(FaultKind kind, std::uint64_t seed, const TaskSyncs& task, const hil::cell::DeviceList& devices);

}  // namespace hil::runner
