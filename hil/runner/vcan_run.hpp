// `hil run` over a CAN interface (the default, and the reference): the plant
// and the controller as child processes (build/bin/plant, build/bin/controller)
// on one vcan/CAN interface, the runner's recorder on its own socket.
#pragma once

#include <chrono>
#include <filesystem>
#include <memory>
#include <string>

#include "hil/lib/bus_recorder.hpp"
#include "drivers/process/child_process.hpp"
#include "hil/lib/scenario.hpp"
#include "hil/runner/run_command.hpp"
#include "hil/runner/run_steps.hpp"

namespace hil::runner {

/// True when options.interface exists; otherwise logs how to get it (the
/// tools/vcan-vm command where the kernel has no CAN) and returns false.
bool check_vcan_interface(const RunOptions& options);

/// Runs `plant --check` and `controller --check` on `config`; 0 when both
/// accept it, else 2 (the refusal logged). Never throws.
int check_configs_with_programs(const RunOptions& options, const std::string& config,
                                const std::filesystem::path& out);

/// A started vcan run.
struct VcanRun {
  std::unique_ptr<BusRecorder> recorder;
  std::unique_ptr<ChildProcess> plant, controller;
};

/// Starts the recorder (for CAN FD frames when the scenario's
/// devices.can_fd is set: hil::cell::open_cell_bus, which refuses an
/// interface without FD naming the fix), and the plant, waits (30 s at most)
/// for the drives' boot-up messages, then starts the controller. Returns
/// the exit status to end with (1 failed, 130 stopped) or 0 with `run`
/// started. Never throws.
int start_vcan_run(const RunOptions& options, const Scenario& scenario, const std::string& config,
                   const std::filesystem::path& out, VcanRun& run);

/// Shows the progress until the controller ends, a child dies, a stop is
/// requested or `deadline` passes; then stops the controller and the plant
/// and the recorder. A controller that died without its stop sequence
/// (killed by a signal) leaves the plant serving for `plant_grace_s` first
/// (drive_supervision.hpp; under realtime pacing the plant is sent SIGUSR1,
/// the master is gone). Returns the outcome (status, error, recorded frames).
RunOutcome supervise_vcan_run(const RunOptions& options, const Scenario& scenario, VcanRun& run,
                              std::chrono::steady_clock::time_point deadline, double plant_grace_s);

}  // namespace hil::runner
