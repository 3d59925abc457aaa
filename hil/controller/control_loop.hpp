// ControlLoop: the controller's cyclic operation on a CAN bus, as one class
// used by build/bin/controller and by the in-process lockstep benchmark.
//
// One cycle follows ../shared/design/cycle.md: SYNC k -> READ_SG -> wait for
// TPDO1 of both drives and the wrench of sample k -> the law
// (SurfaceFinishingController) -> RPDO k, which the drives apply at SYNC k+1.
// Pacing: realtime (SYNC on an absolute monotonic clock, overruns counted)
// or lockstep (the next SYNC as soon as RPDO k is out). Feedback late for
// more than pacing.max_late_cycles cycles in a row, a drive fault or a lost
// heartbeat, a sensor error or `stop` ends the run: zero torque, quick stop,
// disable, NMT stop.
#pragma once

#include <atomic>
#include <functional>
#include <memory>
#include <string>

#include "control/surface_finishing_controller.hpp"
#include "drivers/ati/ft_sensor_master.hpp"
#include "drivers/can/can_bus.hpp"
#include "drivers/cia402/cia402_group.hpp"
#include "hil/controller/controller_config.hpp"
#include "hil/controller/cycle_log.hpp"

namespace hil::controller {

struct LoopResult {
  int exit_code = 0;          ///< 0 task done, 1 fault, 130 interrupted by `stop`
  std::string fault;          ///< what ended the run early; empty when done
  long cycles = 0;            ///< cycles run (tare included)
  long total_cycles = 0;      ///< cycles the task needs (tare included)
  long overruns = 0;          ///< cycles that missed the realtime deadline or had late feedback
  long late_cycles = 0;       ///< cycles whose feedback came after its deadline
  int longest_late_run = 0;   ///< most late cycles in a row (against pacing.max_late_cycles)
  double wall_s = 0.0;        ///< first SYNC of the task to the drives disabled
};

class ControlLoop {
 public:
  /// Called after each cycle with its log row and the task time [s] (0
  /// during the tare); on the cycle's thread, so it must be quick.
  using CycleObserver = std::function<void(const CycleRecord&, double task_t_s)>;

  /// `interface_name` only names the bus in messages. Throws what the law's
  /// constructor throws on a bad configuration.
  ControlLoop(can::CanBus& bus, const ControllerProgramConfig& cfg, std::string interface_name);
  ~ControlLoop();
  ControlLoop(const ControlLoop&) = delete;
  ControlLoop& operator=(const ControlLoop&) = delete;

  /// Starts the heartbeat, reads the sensor's identity and brings both
  /// drives to Operation enabled (CST). Throws std::exception naming what
  /// failed, after disabling whatever was enabled.
  void bring_up();
  /// The sensor's identity, after bring_up().
  const ati::SensorInfo& sensor_info() const;

  /// Tares the sensor and runs the task to its end, a fault or `stop`.
  /// Never throws. Leaves the drives disabled and the log closed (a log that
  /// lost rows or could not be written is a fault).
  LoopResult run(const std::atomic<bool>& stop, CycleLog* log, const CycleObserver& on_cycle = {});

  const control::SurfaceFinishingController& law() const { return *law_; }

 private:
  // The end of every run once the drives are enabled.
  void stop_drives_and_close(CycleLog* log, LoopResult& result);

  can::CanBus& bus_;
  ControllerProgramConfig cfg_;
  std::string interface_;
  std::unique_ptr<control::SurfaceFinishingController> law_;
  ati::FtSensorMaster sensor_;
  std::unique_ptr<cia402::Cia402Group> group_;
};

}  // namespace hil::controller
