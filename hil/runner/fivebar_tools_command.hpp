// `hil lift-band` and `hil workspace`: the five-bar's model figures
// (fivebar_model_tools.hpp) from a scenario's five-bar law config, as CSV
// and (through tools/plot_fivebar.py, when matplotlib is there) PNG.
#pragma once

#include <string>

#include "hil/runner/fivebar_model_tools.hpp"

namespace hil::runner {

struct FivebarToolOptions {
  std::string scenario_path;
  std::string out_dir;      ///< empty: out/<scenario file stem>
  std::string source_dir;   ///< the repository (tools/plot_fivebar.py)
  bool plot = true;         ///< make the PNG
};

/// Writes DIR/lift_band.csv (+ lift_band.png); prints the table's summary
/// and, as the last stdout line, lift_band_line(). Returns 0, or 2 on bad
/// input (message on stderr). Never throws.
int run_lift_band(const FivebarToolOptions& options, const LiftBandOptions& lift);

/// Writes DIR/workspace.csv (+ workspace.png). Returns 0, or 2 on bad
/// input. Never throws.
int run_workspace(const FivebarToolOptions& options, const WorkspaceOptions& workspace);

}  // namespace hil::runner
