// summary.json of a run that did not complete: failed (status 1) or
// interrupted (130, SIGINT/SIGTERM). It holds none of the task's figures
// (a partial run's force statistics would read as a result); it says what
// ended the run and when, how far it got, whether every log ends with a
// complete row, and, when the controller died without its stop sequence,
// what the drives did (hil/lib/controller_loss.hpp). Keys: docs/safety.md.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "hil/lib/controller_loss.hpp"
#include "hil/lib/scenario.hpp"
#include "hil/runner/drive_supervision.hpp"
#include "hil/runner/run_steps.hpp"

namespace hil::runner {

/// The stop a signal asked for (run_command.hpp's request_stop()).
struct RunInterruption {
  int signal = 0;          ///< SIGINT, SIGTERM; 0: none
  double at_s = 0.0;       ///< wall-clock seconds from the start of `hil run` to the signal
};

/// One log file of the run and whether it ends with a complete row.
struct LogCompleteness {
  std::string file;        ///< name in the output folder
  std::size_t rows = 0;    ///< complete rows (after a header)
  bool complete = true;    ///< no partial last line; the last row has the header's cells
};

struct IncompleteRunSummary {
  std::string scenario, pacing;
  double period_s = 0.0;
  std::string outcome;     ///< "failed" or "interrupted"
  std::string error;       ///< what ended it (one line)
  std::optional<RunInterruption> interruption;
  long cycles = 0;         ///< complete rows of controller.csv
  double sim_s = 0.0;      ///< t_s of its last complete row
  double wall_s = 0.0;
  std::vector<LogCompleteness> logs;
  bool controller_lost = false;
  double plant_grace_s = 0.0;
  DriveSupervision supervision;
  std::optional<ControllerLoss> loss;  ///< with controller_lost

  std::string to_json() const;
};

/// Reads what the run left in `out` (controller.csv, truth.csv, profile.csv,
/// bus.log) for the summary of `outcome`. `supervision` gives the cell's
/// nodes and bound (only used with outcome.controller_lost). Throws
/// nothing: a file that cannot be read counts as incomplete.
IncompleteRunSummary summarize_incomplete_run(const std::filesystem::path& out, const Scenario& scenario,
                                              const RunOutcome& outcome,
                                              const std::optional<RunInterruption>& interruption, double wall_s,
                                              const DriveSupervision& supervision);

/// "SIGINT", "SIGTERM", ... ("signal N" for another).
std::string signal_name(int signal_number);

}  // namespace hil::runner
