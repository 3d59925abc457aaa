// `hil run`: one scenario, plant + controller as separate processes on one
// interface, the bus recorded, metrics and the report written.
#pragma once

#include <string>
#include <vector>

namespace hil::runner {

struct RunOptions {
  std::string scenario_path;
  std::string interface = "vcan0";
  std::string pacing;                    ///< empty: the scenario's
  std::string out_dir;                   ///< empty: out/<scenario name>
  std::vector<std::string> overrides;    ///< "section.key=value"
  bool report = true;                    ///< run tools/report.py
  bool progress = true;
  std::string bin_dir;                   ///< where plant and controller are
  std::string source_dir;                ///< where tools/report.py is
};

/// Runs one scenario; returns the process exit status (0 on success, 1 on a
/// failed run, 2 on bad input). Never throws.
int run_scenario(const RunOptions& options);

/// Set by the SIGINT/SIGTERM handler of the hil program.
void request_stop();
bool stop_requested();

}  // namespace hil::runner
