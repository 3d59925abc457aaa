// `hil faults SCENARIO --trials N [--kinds ...] [--seed S] [--out DIR]`: a
// fault-injection campaign. N trials of each fault kind (faults_plan.hpp),
// each at a random SYNC of the task drawn from its own seed, run in process
// over the loopback bus in lockstep pacing (faults_trial.hpp), or, with
// `--bus vcan`, the process kinds (a signal to the controller or the plant)
// with plant and controller as processes on --can IFACE in realtime pacing
// (faults_process_trial.hpp); every trial's
// seed and the command that replays it are printed and written to
// DIR/faults.csv, the per-kind figures to DIR/faults.md (docs/safety.md).
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "hil/runner/faults_trial.hpp"

namespace hil::runner {

struct FaultsOptions {
  std::string scenario_path;
  int trials = 3;                          ///< per kind
  std::vector<std::string> kinds;          ///< empty: every kind of the bus
  std::string bus = "loopback";            ///< "loopback": the in-process kinds; "vcan": the process kinds
  std::string interface = "vcan0";         ///< --bus vcan: the CAN interface of plant and controller
  std::string pacing;                      ///< --bus vcan: "realtime" (empty: the default) or "lockstep"
  std::uint64_t seed = 1;                  ///< the campaign's; trial seeds follow from it
  std::optional<std::uint64_t> trial_seed; ///< replay: one trial of each kind with exactly this seed
  std::string out_dir;                     ///< empty: out/faults_<scenario name>
  std::vector<std::string> overrides;      ///< "section.key=value", as `hil run --set`
  bool keep = false;                       ///< keep every trial's folder (default: only the UNSAFE ones)
  double force_limit_n = 0.0;              ///< a contact force above it after the fault is UNSAFE; <= 0: none
  std::string bin_dir;
  std::string source_dir;
};

/// The per-kind figures of a campaign.
struct KindFigures {
  std::string kind;
  int trials = 0, stopped = 0, rode_through = 0, unsafe = 0, logs_complete = 0;
  int stopped_by_drives = 0;                  ///< of the stopped trials: shown by the drives' EMCYs, not the truth
  int void_trials = 0;                        ///< process trials whose run ended before the fault (in no other count)
  int torque_off_in_bound = 0;                ///< of the stopped trials
  std::optional<double> median_s, worst_s;    ///< torque-off times of the stopped trials (TrialResult::torque_off_s)
  double max_contact_force_after_n = 0.0;     ///< over every trial of the kind
};

/// Figures of `kind` over `trials` (those of other kinds are skipped); a
/// stopped trial counts as torque off within the bound when it is safe
/// (its verdict held the time to the bound).
KindFigures kind_figures(const std::string& kind, const std::vector<TrialResult>& trials);

/// faults.csv: a header and one row per trial (the replay command last).
std::string faults_csv(const std::vector<TrialResult>& trials, const std::vector<std::string>& replay_commands);

/// The `hil faults` command line that replays one trial (its kind and seed).
std::string replay_command(const FaultsOptions& options, const TrialResult& trial);

/// Runs the campaign. Exit status: 0 every trial safe, 1 some UNSAFE (or
/// every trial of a kind void: nothing measured), 2 bad input, 130 stopped by
/// a signal. faults.md and faults.csv are rewritten after every trial. Never
/// throws.
int run_faults(const FaultsOptions& options);

}  // namespace hil::runner
