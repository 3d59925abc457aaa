// `hil run`: one scenario, plant + controller on one bus (separate processes
// on a vcan/CAN interface, or both stacks in this process over the
// in-process loopback bus), the bus recorded, metrics and the report written.
#pragma once

#include <chrono>
#include <string>
#include <vector>

namespace hil::runner {

struct RunOptions {
  std::string scenario_path;
  std::string bus = "vcan";              ///< "vcan": child processes on `interface`; "loopback": in process
  std::string interface = "vcan0";
  std::string pacing;                    ///< empty: the scenario's
  std::string out_dir;                   ///< empty: out/<scenario name>
  std::vector<std::string> overrides;    ///< "section.key=value"
  bool report = true;                    ///< run tools/report.py
  bool progress = true;
  bool force = false;                    ///< run an elastic2link scenario whose gains fail the preconditions
  std::string bin_dir;                   ///< where plant and controller are
  std::string source_dir;                ///< where tools/report.py is
};

/// Runs one scenario; returns the process exit status (0 on success, 1 on a
/// failed run, 2 on bad input, 130 when stopped by request_stop()). Never
/// throws. The steps are in run_steps.hpp, vcan_run.hpp, loopback_run.hpp.
int run_scenario(const RunOptions& options);

/// Called by the SIGINT/SIGTERM handler of the hil program with the signal
/// (async-signal-safe: it stores the first signal and its CLOCK_MONOTONIC
/// time, nothing else).
void request_stop(int signal_number = 2 /* SIGINT */);
bool stop_requested();
/// The first signal that asked for the stop (0: none yet).
int stop_signal();
/// When it came (std::chrono::steady_clock, CLOCK_MONOTONIC on Linux).
std::chrono::steady_clock::time_point stop_requested_at();

}  // namespace hil::runner
