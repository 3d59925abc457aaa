// A scenario file as the runner sees it: a TOML document whose sections are
// read by the plant ([robot] [tool] [workpiece] [process] [devices] [plant])
// and the controller ([robot] [workpiece] [trajectory] [controller] [pacing]
// [devices]); the runner itself reads [scenario] [pacing] [measure].
// Each program checks the keys of its own sections; the runner checks the
// section names and its own keys, and applies sweep overrides.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include <toml++/toml.h>

#include "hil/lib/metrics.hpp"

namespace hil::runner {

class ScenarioError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct Scenario {
  std::string path;
  std::string name;
  std::string pacing = "lockstep";  ///< [pacing] mode
  double period_s = 0.004;          ///< [pacing] period_s
  double timeout_s = 600.0;         ///< [scenario] timeout_s: wall-clock limit of a run
  MeasureConfig measure;
  toml::table table;

  /// Reads and checks a scenario; throws ScenarioError naming the file and
  /// the offending section or key.
  static Scenario load(const std::string& path);
  /// Sets `dotted.key = value` (value in TOML syntax, e.g. "0.0025",
  /// "\"high\"") and re-checks. Throws ScenarioError on a bad key or value.
  void set(const std::string& dotted_key, const std::string& toml_value);
  /// Writes the effective scenario (after overrides) as TOML.
  void write(const std::string& path) const;

 private:
  void check_and_extract();
};

}  // namespace hil::runner
