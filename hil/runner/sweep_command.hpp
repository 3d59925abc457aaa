// `hil sweep`: a grid of scenario variants, several at once on separate
// interfaces, one results table (and Pagilla & Yu's Tables 1 and 2 side by
// side with ours when the grid is that one).
#pragma once

#include <string>

namespace hil::runner {

struct SweepOptions {
  std::string sweep_path;
  std::string out_dir;   ///< empty: the sweep file's [sweep] out
  int jobs = 0;          ///< 0: the sweep file's [sweep] jobs
  std::string hil_bin;   ///< this program (each cell runs as `hil run`)
};

/// Returns the exit status (0: every cell ran; 1: some failed; 2: bad input).
int run_sweep(const SweepOptions& options);

}  // namespace hil::runner
