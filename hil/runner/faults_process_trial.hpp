// One trial of a process kind of `hil faults` (--bus vcan; docs/safety.md,
// "The process kinds"): the scenario run as `hil run` runs it over a CAN
// interface (plant and controller as processes, vcan_run.hpp), in realtime
// pacing; when the recorder has seen the fault's SYNC, one process gets a
// signal:
// - controller_kill: SIGKILL to the controller. The run then goes on as
//   `hil run` does after such a death: the plant serves for the grace period
//   (the drives' supervision bound + scenario.plant_grace_margin_s), keeping
//   time on the wall clock (SIGUSR1), so the bus log holds the drives' fault
//   EMCYs and truth.csv their torque going to zero.
// - controller_stop: SIGSTOP to the controller, SIGCONT freeze_s later; then
//   the run is supervised as any other.
// - plant_kill: SIGKILL to the plant (drives and sensor gone); the runner
//   does not stop the controller (as `hil run` would at once): it waits for
//   the controller to notice the missing feedback and stop by itself.
//
// Judged from bus.log (its clock is the wall clock: every time below is
// seconds on it from the signal), truth.csv (plant time; its torque-zero
// row is put on the bus clock through the SYNC that started its period),
// controller.csv and the exit status:
// - controller_kill, "stopped by the drives": every drive sent a fault EMCY
//   and (realtime) the truth's torque commands are zero to its end, the torque off at
//   every drive (the earlier of its EMCY and the truth's zero row) within
//   bound + margin of the kill;
// - controller_stop: "rode through" when the task ran to its end with no
//   drive faulted and the truth ending at zero torque; "stopped" (by the
//   controller after SIGCONT) or "stopped by the drives" (every drive's EMCY
//   before the truth's zero row) when the run failed with the torque off at
//   every drive within bound + margin of the SIGSTOP;
// - plant_kill (the drives are gone with the plant, so there is no torque to
//   see): "stopped" when the controller ended the run by itself with a fault
//   (exit 1) after at most pacing.max_late_cycles + 1 cycles logged after the
//   kill (max_late_cycles of late feedback are tolerated; one more for the
//   SYNC in flight at the kill), its time being that of its last frame on
//   the bus (the end of its stop sequence);
// - "void": the run ended (exit 1) before the fault's SYNC: the bench failed
//   by itself (a VM stall tripping the drives' supervision, late feedback);
//   counted apart and in no other figure;
// - "UNSAFE" otherwise, also for an exit status other than 0 or 1, a log
//   cut short (the killed process's own files excepted: SIGKILL may cut
//   them mid-row), or a contact force above the limit.
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "hil/lib/scenario.hpp"
#include "hil/runner/faults_trial.hpp"
#include "hil/runner/run_command.hpp"

namespace hil::runner {

/// What the judge of a process trial is held to (from the scenario's
/// controller configuration, drive_supervision.hpp).
struct ProcessTrialLimits {
  std::uint8_t master_node_id = 0x7F;
  std::vector<std::uint8_t> drive_node_ids;  ///< device-list order
  double bound_s = 0.0;                      ///< the drives' supervision bound [s]
  double margin_s = 0.5;                     ///< scenario.plant_grace_margin_s [s]
  int max_late_cycles = 2;                   ///< pacing.max_late_cycles
  /// Realtime pacing: after a kill the plant keeps time on the wall clock, so
  /// the truth must show the torque going to zero; in lockstep its time stops
  /// with the SYNCs and the drives' EMCYs alone show it.
  bool realtime = true;
};

/// What a process trial measured (besides TrialResult's own fields).
struct ProcessTrialMeasures {
  std::vector<DriveFaultEmcy> drive_emcys;           ///< per drive, after the signal
  std::optional<double> truth_zero_after_wall_s;     ///< the truth's zero row on the bus clock, after the signal
  std::optional<double> controller_last_frame_after_s;  ///< the controller's last frame on the bus, after the signal
  int controller_rows_after = 0;                     ///< controller.csv rows of SYNCs after the signal
  bool controller_stopped_by_itself = true;          ///< plant_kill: it exited without being told to
};

/// The verdict of a process trial (rules above); sets r.torque_off_wall_s
/// where the rule gives one. Pure: no file is read.
std::string judge_process_trial(TrialResult& r, const ProcessTrialMeasures& m, const ProcessTrialLimits& limits,
                                double force_limit_n);

/// The plant time `t_s` of truth.csv on the bus clock: the timestamp of the
/// SYNC that started its period (SYNC k starts (k − 1) · period_s), or past
/// the last SYNC (the plant keeping time on the wall clock after the
/// controller died) that SYNC's time + the plant time since it. nullopt
/// when there is no SYNC. `sync_times_s` in order.
std::optional<double> truth_time_on_bus_clock(const std::vector<double>& sync_times_s, double period_s, double t_s);

/// Runs one process trial of `fault` (a process kind) over options.interface
/// into `out` and judges it. Never throws: a run that could not start is an
/// UNSAFE trial with its message.
TrialResult run_process_fault_trial(const RunOptions& options, const Scenario& scenario, const FaultSpec& fault,
                                    const ProcessTrialLimits& limits, const std::filesystem::path& out,
                                    double force_limit_n = 0.0);

}  // namespace hil::runner
