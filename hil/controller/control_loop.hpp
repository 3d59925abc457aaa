// ControlLoop: the controller's cyclic operation on a CAN bus, written once
// for every cell: pacing + hardware read + law step + hardware write + log.
// Used by build/bin/controller, the in-process runs and the benchmarks.
//
// One cycle follows docs/design/cycle.md: SYNC k -> the sensor's request ->
// the drives' TPDOs and the sample of k (CellHardware::read) -> the law
// (control::CellLaw::step) -> RPDO k (CellHardware::write), which the drives
// apply at SYNC k+1. Pacing: realtime (SYNC on an absolute monotonic clock,
// overruns counted) or lockstep (the next SYNC as soon as RPDO k is out).
// Feedback late for more than pacing.max_late_cycles cycles in a row, a
// device fault, the law's LawStatus::kSaturationStop (a fault, named in
// LoopResult::law_status), or `stop` ends the run: zero torque, quick stop,
// disable, NMT stop. Nothing in the cycle throws, allocates or logs; the run's
// events and its fault come back in the LoopResult.
#pragma once

#include <atomic>
#include <chrono>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "control/cell_law.hpp"
#include "drivers/can/can_bus.hpp"
#include "drivers/can/loopback_bus.hpp"
#include "hil/controller/cell_hardware.hpp"
#include "hil/controller/controller_config.hpp"
#include "hil/controller/cycle_log.hpp"

namespace hil::controller {

enum class LoopOutcome : std::uint8_t {
  kDone = 0,     ///< the task ran to its end
  kFault,        ///< a device, the bus, the law or the log failed (see LoopResult::fault)
  kInterrupted,  ///< `stop` was set (SIGINT/SIGTERM)
};

struct LoopResult {
  LoopOutcome outcome = LoopOutcome::kDone;
  std::string fault;          ///< what ended the run early, in words; empty when done
  HardwareFault cause;        ///< the hardware's cause, when the hardware ended it
  /// The law's cause, when the law ended it (kSaturationStop); kOk otherwise.
  hil::control::LawStatus law_status = hil::control::LawStatus::kOk;
  long cycles = 0;            ///< cycles run (tare included)
  long total_cycles = 0;      ///< cycles the task needs (tare included)
  long overruns = 0;          ///< cycles that missed the realtime deadline or had late feedback
  long late_cycles = 0;       ///< cycles whose feedback came after its deadline
  int longest_late_run = 0;   ///< most late cycles in a row (against pacing.max_late_cycles)
  double wall_s = 0.0;        ///< first SYNC of the task to the drives disabled
  std::vector<hil::control::LawEvent> events;  ///< what the law reported, in order (at most kMaxEvents)
  static constexpr std::size_t kMaxEvents = 256;
};

/// The program's exit status for a run: 0 done, 1 fault, 130 interrupted.
int exit_code(const LoopResult& result) noexcept;

class ControlLoop {
 public:
  /// Called after each cycle with its log row and the task time [s] (0
  /// during the tare); on the cycle's thread, so it must be quick and must
  /// not block.
  using CycleObserver = std::function<void(const CycleRecord&, double task_t_s)>;

  /// Builds the cell's law and hardware (configure; nothing is sent).
  /// `interface_name` only names the bus in messages. Throws what the law's
  /// constructor or CellHardware's throws on a bad configuration.
  ControlLoop(can::CanBus& bus, const ControllerProgramConfig& cfg, std::string interface_name);
  /// The same with a given law instead of make_law(cfg) (tests, tools); the
  /// law must command as many joints as the device list has drives.
  ControlLoop(can::CanBus& bus, const ControllerProgramConfig& cfg, std::string interface_name,
              std::unique_ptr<hil::control::CellLaw> law);
  ~ControlLoop();
  ControlLoop(const ControlLoop&) = delete;
  ControlLoop& operator=(const ControlLoop&) = delete;

  /// CellHardware::activate(): heartbeat, sensor start-up, every drive to
  /// Operation enabled (CST). Throws naming what failed, after disabling
  /// whatever was enabled.
  void bring_up();
  /// The sensor's identity, after bring_up().
  std::string sensor_identity() const { return hardware_->sensor_identity(); }

  /// Tares the sensor and runs the task to its end, a fault or `stop`.
  /// Never throws. Leaves the drives disabled and the log closed (a log that
  /// lost rows or could not be written is a fault).
  LoopResult run(const std::atomic<bool>& stop, CycleLog* log, const CycleObserver& on_cycle = {});

  const hil::control::CellLaw& law() const { return *law_; }
  const CellHardware& hardware() const { return *hardware_; }
  /// The columns of this cell's controller.csv (joints and the law's signals).
  CycleLogLayout log_layout() const;
  /// The task's length plus the pacing's extra time [s].
  double run_duration_s() const { return law_->task_duration_s() + cfg_.pacing.extra_time_s; }

 private:
  using Clock = std::chrono::steady_clock;
  struct CycleState;

  bool pad_to_task_start(const std::atomic<bool>& stop, LoopResult& result);
  bool run_cycle(long k, CycleState& s, LoopResult& result, CycleLog* log, const CycleObserver& on_cycle);
  bool accept_read(long k, const HardwareResult& read, CycleState& s, LoopResult& result);
  void fail(LoopResult& result, const HardwareFault& cause, std::string what) const;
  void fail_law_stop(const hil::control::CellCommand& cmd, LoopResult& result) const;
  void stop_drives_and_close(CycleLog* log, LoopResult& result);

  ControllerProgramConfig cfg_;
  std::string interface_;
  std::unique_ptr<hil::control::CellLaw> law_;
  std::unique_ptr<CellHardware> hardware_;
  can::LoopbackBus* loopback_ = nullptr;  // the bus, when in process (its sends in bursts)
};

}  // namespace hil::controller
