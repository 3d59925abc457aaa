// `hil sweep`: a grid of scenario variants, several at once (on separate
// interfaces, or each in its own `hil run --bus loopback` process), one
// results table (and Pagilla & Yu's Tables 1 and 2 side by side with ours
// when the grid is that one). Steps: sweep_plan.hpp.
#pragma once

#include <string>

namespace hil::runner {

struct SweepOptions {
  std::string sweep_path;
  std::string out_dir;   ///< empty: the sweep file's [sweep] out
  int jobs = 0;          ///< 0: the sweep file's [sweep] jobs
  std::string bus = "vcan";  ///< "vcan" (cells on the sweep's interfaces) or "loopback"
  std::string hil_bin;   ///< this program (each cell runs as `hil run`)
};

/// Returns the exit status (0: every cell ran; 1: some failed; 2: bad
/// input; 130: interrupted). Never throws.
int run_sweep(const SweepOptions& options);

}  // namespace hil::runner
