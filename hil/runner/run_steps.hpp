// The steps of `hil run` that both buses share: the scenario with its
// overrides, the output folder, the metrics, the report. (Starting and
// supervising the run: vcan_run.hpp, loopback_run.hpp.)
#pragma once

#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "drivers/can/can_frame.hpp"
#include "hil/lib/metrics.hpp"
#include "hil/lib/scenario.hpp"
#include "hil/runner/run_command.hpp"

namespace hil::runner {

/// What a started run left for the metrics.
struct RunOutcome {
  int status = 0;                      ///< 0 ran to the end; 1 failed; 130 stopped
  std::vector<can::CanFrame> frames;   ///< every frame recorded on the bus
  std::string error;                   ///< what ended it early (one line); empty when it ran to the end
  /// The controller died without its stop sequence (killed, crashed): the
  /// plant then served on for plant_grace_s (docs/safety.md).
  bool controller_lost = false;
  double plant_grace_s = 0.0;
};

/// "section.key=value" split at the first '=' into {"section.key", "value"}.
/// Throws ScenarioError when there is no '='.
std::pair<std::string, std::string> parse_override(const std::string& text);

/// The scenario file with the --set overrides and --pacing applied. Throws
/// ScenarioError naming the file, key or override.
Scenario prepare_scenario(const RunOptions& options);

/// The elastic2link cell's gain check (elastic_gain_tools.hpp), before any
/// process starts: the refusal (the eigenvalue, the condition of Eq. 37/38,
/// the fix, --force) when the scenario's gains violate the preconditions and
/// options.force is off; empty otherwise (another cell, stable gains, or
/// --force, which logs the refusal as a warning). Throws
/// controller::ControllerConfigError on a bad controller section.
std::string gain_precondition_refusal(const RunOptions& options, const Scenario& scenario);

/// --out, or out/<scenario name>.
std::filesystem::path output_folder(const RunOptions& options, const Scenario& scenario);

/// Creates `out` and writes the effective scenario to out/scenario.toml;
/// returns that path. Throws std::runtime_error / ScenarioError.
std::string prepare_output(const std::filesystem::path& out, const Scenario& scenario);

/// The `hil run` command line that repeats this run over vcan (what the
/// runner prints for tools/vcan-vm), as argv.
std::vector<std::string> vcan_rerun_argv(const RunOptions& options);

/// Reads out/controller.csv, truth.csv and (if present) profile.csv, computes
/// the summary with `wall_s` and the bus load of `frames`, adds the cycle
/// split of controller.csv and plant.log (cycle_timing.hpp), writes
/// out/summary.json and logs the headline figures. Throws std::runtime_error
/// naming a missing file or column.
Summary collect_metrics(const std::filesystem::path& out, const Scenario& scenario, double wall_s,
                        const std::vector<can::CanFrame>& frames);

/// argv of the report: python3 tools/report.py OUT (no shell involved).
std::vector<std::string> report_argv(const std::string& source_dir, const std::filesystem::path& out);

/// Runs the report (plots, index.html) with its output in out/report.log;
/// true when it succeeded. Never throws.
bool write_report(const std::string& source_dir, const std::filesystem::path& out);

}  // namespace hil::runner
