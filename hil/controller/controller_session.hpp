// run_controller_session(): the controller program's body (build/bin/controller
// without its command line, configuration loading and signals), so the
// program and an in-process `hil run --bus loopback` run one copy of it.
//
// On the given bus: the per-cycle log, ControlLoop, bring-up, the task with
// the progress observer, the result lines. Includes nothing of plant/.
#pragma once

#include <atomic>
#include <functional>
#include <string>

#include "drivers/can/can_bus.hpp"
#include "hil/controller/control_loop.hpp"
#include "hil/controller/controller_config.hpp"

namespace spdlog {
class logger;
}

namespace hil::controller {

struct ControllerSessionOptions {
  std::string interface_name = "vcan0";  ///< names the bus in messages
  std::string log_path;                  ///< per-cycle CSV; empty: none
  /// Called about every 0.25 s of wall time with "t=1.25/6.00 s phase=free
  /// f_n=0.0 N", from a progress thread of the session (never the cycle's:
  /// the cycle only publishes the numbers). Empty: none.
  std::function<void(const std::string&)> on_progress;
  /// Where the session's own lines go; null: spdlog's default logger.
  spdlog::logger* log = nullptr;
};

struct ControllerSessionResult {
  int exit_status = 0;  ///< 0 task done; 1 bring-up failed or fault; 2 log not writable; 130 stopped
  std::string error;    ///< what ended it early; empty when done
  LoopResult loop;      ///< the cyclic part (zero when it never started)
};

/// Checks the law's own configuration (gains, trajectory) before anything
/// touches a bus; returns the task's duration [s]. Throws what the law's
/// constructor throws. Setup path.
double validate_controller_law(const ControllerProgramConfig& cfg);

/// The bring-up lines: the sensor's identity, the cell and its drives.
void log_bring_up(spdlog::logger& log, const ControlLoop& loop, const ControllerProgramConfig& cfg);
/// The end-of-run lines: the law's events, then the fault or the figures.
void log_result(spdlog::logger& log, const LoopResult& res, const ControllerProgramConfig& cfg);

/// Brings up the drives and the sensor on `bus` and runs the task to its
/// end, a fault or `stop`, leaving the drives disabled. Never throws: a
/// failure is returned (and logged) with its message. Not cycle code; it
/// owns the controller's cycle while it runs.
ControllerSessionResult run_controller_session(can::CanBus& bus, const ControllerProgramConfig& cfg,
                                               const ControllerSessionOptions& options,
                                               const std::atomic<bool>& stop);

}  // namespace hil::controller
