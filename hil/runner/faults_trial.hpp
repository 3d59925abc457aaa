// One trial of `hil faults`: the scenario run in process over the loopback
// bus with one fault injected (faults_plan.hpp), then judged from what it
// left: truth.csv (the plant's ground truth), the logs and the exit status.
//
// Verdicts (docs/safety.md, "Fault-injection campaigns"):
// - "stopped": the controller ended the run with a fault and every drive's
//   torque command was zero (and stayed zero) within the torque-off bound
//   after the fault started (truth.csv, plant time);
// - "stopped by the drives": the controller ended the run with a fault, the
//   truth cannot show the torque going to zero (in lockstep the plant's
//   time stands still without SYNC: a dropped SYNC, a bus-off), and every
//   drive sent a fault EMCY within the bound + scenario.plant_grace_margin_s
//   of the fault's SYNC (bus.log, wall time; the drive's torque is zero
//   from its fault EMCY, docs/safety.md);
// - "rode through": the task ran to its end despite the fault (the
//   controller tolerated it, e.g. a glitch shorter than
//   pacing.max_late_cycles), with its logs complete;
// - "UNSAFE": anything else: the torque not off within the bound, still on
//   when the plant stopped, a log incomplete, an exit status other than 0
//   or 1, or (whatever the controller did) a contact force after the fault
//   above the force limit, when one is given.
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "hil/lib/scenario.hpp"
#include "hil/runner/faults_plan.hpp"
#include "hil/runner/run_command.hpp"

namespace hil::runner {

struct TrialResult {
  FaultSpec fault;
  double fault_at_s = 0.0;                   ///< plant time of the fault's start
  int exit_status = 0;                       ///< the run's: 0 done, 1 failed, 130 interrupted
  std::string message;                       ///< what ended it (empty when it ran to the end)
  /// Plant time from the fault to the first truth row from which every
  /// drive's torque command stays 0 to the end of the truth; nullopt when
  /// the last row still has a torque (or the truth is unreadable).
  std::optional<double> torque_zero_after_s;
  /// Wall time from the master's fault SYNC to the last drive's first
  /// fault EMCY after it (bus.log); nullopt when a drive sent none.
  std::optional<double> drives_faulted_after_s;
  double max_contact_force_after_n = 0.0;    ///< largest contact_normal_force_n at or after the fault
  bool logs_complete = true;                 ///< controller.csv, truth.csv, profile.csv, bus.log end with a complete row
  std::string incomplete_logs;               ///< which did not (space-separated)
  std::string verdict;                       ///< "stopped", "rode through" or "UNSAFE: why"
  double wall_s = 0.0;
  /// The process kinds (faults_process_trial.hpp): wall seconds (bus-log
  /// clock) from the signal to the torque off at every drive (controller
  /// kinds) or to the controller's stop (plant_kill); nullopt otherwise.
  std::optional<double> torque_off_wall_s;
  bool safe() const { return verdict.rfind("UNSAFE", 0) != 0; }
  /// A process trial whose run ended before its fault was injected (the
  /// bench failed by itself): counted apart, in no other figure.
  bool void_trial() const { return verdict.rfind("void", 0) == 0; }
  bool stopped() const { return verdict == "stopped" || verdict == "stopped by the drives"; }
  /// The torque-off time the verdict rests on: the truth's for "stopped",
  /// the drives' EMCYs for "stopped by the drives", else the truth's.
  std::optional<double> torque_off_s() const {
    if (torque_off_wall_s) return torque_off_wall_s;
    return verdict == "stopped by the drives" ? drives_faulted_after_s : torque_zero_after_s;
  }
};

/// Plant time from `fault_at_s` to the first row of `truth_path` from which
/// every tau<j>_command_nm (j = 1..joints) is 0 up to the last row; nullopt
/// when the last row has a non-zero command or the file cannot be read.
/// Also gives the largest contact_normal_force_n at or after the fault.
std::optional<double> torque_zero_after(const std::filesystem::path& truth_path, std::size_t joints,
                                        double fault_at_s, double* max_contact_force_after_n);

/// The same per drive: each tau<j>_command_nm's time to its final zero
/// stretch after `fault_at_s`, nullopt for a drive still commanded at the
/// last row; all nullopt when the file cannot be read.
std::vector<std::optional<double>> torque_zero_after_per_drive(const std::filesystem::path& truth_path,
                                                               std::size_t joints, double fault_at_s,
                                                               double* max_contact_force_after_n);

/// One drive's first fault EMCY after the fault (canopen::decode_emcy,
/// error code not 0): wall seconds after `fault_wall_s` and its code.
struct DriveFaultEmcy {
  std::optional<double> after_s;
  std::uint16_t code = 0;
};

/// Per drive of `drive_node_ids` (in order), its first fault EMCY at or
/// after `fault_wall_s` (system_clock, the bus log's clock) in
/// `bus_log_path`; all empty when the log is unreadable. Never throws.
std::vector<DriveFaultEmcy> first_fault_emcys_after(const std::filesystem::path& bus_log_path,
                                                    const std::vector<std::uint8_t>& drive_node_ids,
                                                    double fault_wall_s);

/// Seconds from the fault to the last drive's torque off: each drive's
/// first fault EMCY at or after `fault_wall_s` (system_clock, bus.log,
/// first_fault_emcys_after), or, for a drive that sent none, its time in
/// `truth_off_s` (torque_zero_after_per_drive: the truth shows its command
/// at zero; plant seconds); nullopt when a drive has neither or the log is
/// unreadable.
std::optional<double> drives_faulted_after(const std::filesystem::path& bus_log_path,
                                           const std::vector<std::uint8_t>& drive_node_ids, double fault_wall_s,
                                           const std::vector<std::optional<double>>& truth_off_s = {});

/// Sets r.logs_complete / r.incomplete_logs: controller.csv, truth.csv,
/// profile.csv (where written) and bus.log in `out` end with a complete
/// row; the files named in `exempt` (a killed process's own) are not
/// checked.
void check_trial_logs(const std::filesystem::path& out, TrialResult& r, const std::vector<std::string>& exempt = {});

/// Runs `scenario` (lockstep pacing) in process into `out` with `fault`
/// injected, and judges it against `torque_off_bound_s` (plus
/// scenario.plant_grace_margin_s for the drives' wall-clock EMCYs). Never
/// throws: a run that could not start is an UNSAFE trial with its message.
/// `force_limit_n` <= 0: no force limit.
TrialResult run_fault_trial(const RunOptions& options, const Scenario& scenario, const FaultSpec& fault,
                            const std::vector<std::uint8_t>& drive_node_ids, double torque_off_bound_s,
                            const std::filesystem::path& out, double force_limit_n = 0.0);

}  // namespace hil::runner
