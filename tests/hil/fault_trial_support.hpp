// Shared set-up of the in-process fault-trial tests (faults_test.cpp,
// corrupt_pdo_test.cpp): tests/hil/short_following.toml in lockstep over
// the loopback bus, no report, no progress line.
#pragma once

#include <string>

#include "hil/runner/run_command.hpp"

namespace hil::runner::testing {

/// The run options every in-process fault trial of the tests uses.
inline RunOptions short_following_lockstep() {
  RunOptions opt;
  opt.scenario_path = std::string(HIL_SOURCE_DIR) + "/tests/hil/short_following.toml";
  opt.bus = "loopback";
  opt.pacing = "lockstep";
  opt.report = opt.progress = false;
  return opt;
}

}  // namespace hil::runner::testing
