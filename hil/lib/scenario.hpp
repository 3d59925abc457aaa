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

#include "drivers/error/error.hpp"
#include "hil/lib/metrics.hpp"

namespace hil::runner {

/// A scenario file or override that cannot be used. Code: Errc::kConfig.
class ScenarioError : public Error {
 public:
  explicit ScenarioError(const std::string& what, std::error_code code = Errc::kConfig)
      : Error(code, what) {}
};

struct Scenario {
  std::string path;
  std::string name;
  std::string pacing = "lockstep";  ///< [pacing] mode
  double period_s = 0.004;          ///< [pacing] period_s
  double timeout_s = 600.0;         ///< [scenario] timeout_s: wall-clock limit of a run
  /// [scenario] plant_grace_margin_s: after the controller dies, the plant
  /// serves on for the drives' supervision bound plus this [s]
  /// (hil/runner/drive_supervision.hpp, docs/safety.md).
  double plant_grace_margin_s = 0.5;
  MeasureConfig measure;
  bool can_fd = false;              ///< devices.can_fd: the bus carries CAN FD PDOs (the recorder opens it for FD)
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
  void read_torque_limits(const toml::table& table, const std::string& path);
};

}  // namespace hil::runner
