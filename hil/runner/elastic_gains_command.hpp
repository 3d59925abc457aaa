// `hil gains`: the elastic-joint cell's gain preconditions
// (elastic_gain_tools.hpp) for a scenario, as a table on stdout ending with
// the verdict line, and with --map a stability map (CSV, and a PNG through
// tools/plot_gains.py when matplotlib is there).
#pragma once

#include <string>

#include "hil/runner/elastic_gain_tools.hpp"

namespace hil::runner {

struct GainsOptions {
  std::string scenario_path;
  std::string out_dir;      ///< --map: empty means out/<scenario file stem>
  std::string source_dir;   ///< the repository (tools/plot_gains.py)
  bool map = false;         ///< sweep map.x, map.y and write DIR/gain_map.csv (+ .png)
  GainMapOptions map_options;
  bool plot = true;         ///< make the PNG
};

/// Prints the table with the verdict as the last stdout line. Returns 0
/// when the scenario's gains are stable, 1 when not, 2 on bad input
/// (message on stderr). Never throws.
int run_gains(const GainsOptions& options);

}  // namespace hil::runner
