// The controller program's configuration, read from the scenario file.
//
// Sections the controller owns (every key checked; an unknown key is an
// error naming it): [trajectory] [controller] [pacing] [control_model].
// [trajectory], [controller] and [control_model] hold the keys of the law of
// robot.model only (pagilla_law_config.hpp, fivebar_law_config.hpp,
// elastic_law_config.hpp).
// [control_model] is the controller's own model of the cell (link lengths,
// tool radius, sensor mount angle): it defaults to the nominal values and
// never reads the plant's true parameters, so a scenario can give the
// controller a calibration error. From the sections it shares with the
// plant it reads: [robot] model (which cell: robot, devices, law);
// [workpiece] surface_y_m (the *nominal* surface; the controller never sees
// the true one); [devices] the device list (drivers/cell/device_list_reader.hpp)
// and the heartbeat settings.
// Every default is the member's initialiser below or in the law's config
// struct (docs/scenarios.md lists every key with its unit).
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>

#include "control/cell_law.hpp"
#include "control/fivebar_law.hpp"
#include "control/pagilla_law.hpp"
#include "drivers/cell/device_list.hpp"
#include "drivers/cia401/analog_input_master.hpp"
#include "drivers/error/error.hpp"
#include "hil/controller/elastic_cell_config.hpp"

namespace hil::config {
template <class Error>
class TomlSection;
}  // namespace hil::config

namespace hil::controller {

/// A controller configuration that cannot work; the message names the file
/// and `section.key`. Setup path only.
class ControllerConfigError : public hil::Error {
 public:
  explicit ControllerConfigError(const std::string& what) : hil::Error(hil::Errc::kConfig, what) {}
};

struct PacingConfig {
  bool realtime = false;             ///< [pacing] mode = "realtime" | "lockstep"
  double period_s = 0.004;           ///< control period T [s]
  double deadline_fraction = 0.8;    ///< realtime: feedback due within this fraction of T
  double lockstep_timeout_s = 0.5;   ///< lockstep: feedback due within this time [s]
  double extra_time_s = 0.0;         ///< run this long after the task ends [s]
  /// Longest stay in one CiA 402 state while enabling [s]: standard masters
  /// give 0.4 s (realtime default); lockstep runs on a slow machine get
  /// kLockstepEnableStepTimeout_s by default.
  double enable_step_timeout_s = 0.4;
  static constexpr double kLockstepEnableStepTimeout_s = 2.0;
  /// Feedback (TPDOs, wrench) missing its deadline this many cycles in a
  /// row is tolerated (the last measurement is held; counted as overruns);
  /// one more is a fault.
  int max_late_cycles = 2;
  /// Realtime: the drives' SYNC-loss supervision (0x2000) in periods; 0
  /// leaves the drive's own setting. Lockstep derives it from the timeout.
  int drive_sync_timeout_periods = 0;
  /// Lockstep: the SYNC number (counted from the first of the bring-up) at
  /// which the task's first cycle starts. The bring-up needs a varying
  /// number of SYNCs (12-14 here); the controller pads with zero-torque
  /// cycles up to this one, so the plant's clock, and the sensor noise drawn
  /// on it, are the same at the start of every run of a scenario.
  int lockstep_start_sync = 50;
};

struct DevicesConfig {
  hil::cell::DeviceList list;          ///< drives and force sensor (the robot's defaults unless set)
  std::uint16_t master_heartbeat_ms = 20;
  std::uint16_t drive_heartbeat_ms = 50;
  std::uint16_t heartbeat_consumer_ms = 500;  ///< drives fault if the master is silent this long
  /// The master stops when a drive's heartbeat is silent this long [ms]
  /// (realtime default; lockstep: kLockstepDriveHeartbeatTimeout_ms).
  std::uint16_t drive_heartbeat_timeout_ms = 150;
  static constexpr std::uint16_t kLockstepDriveHeartbeatTimeout_ms = 1000;
  /// kCia401AnalogInput sensor: codes -> N ([devices] sensor_n_per_count,
  /// sensor_offset_counts), the controller's calibration; no default (a
  /// cia401_analog cell without it is refused). Unset for other kinds.
  std::optional<hil::cia401::ForceScaling> sensor_scaling;
  int tare_samples = 25;              ///< sensor tare: mean of this many samples at start ([controller] tare_samples)
};

struct ControllerProgramConfig {
  std::string robot_model = hil::cell::kDefaultRobotModel;  ///< [robot] model: the cell
  hil::control::PagillaLawConfig pagilla; ///< the law of robot.model = "pagilla"
  hil::control::FivebarLawConfig fivebar; ///< the law of robot.model = "fivebar"
  ElasticCellConfig elastic;              ///< the law (and its process) of robot.model = "elastic2link"
  PacingConfig pacing;
  DevicesConfig devices;
};

/// Reads and validates the controller's part of a scenario file. Throws
/// ControllerConfigError naming the file and `section.key` of the first
/// problem (unknown key, wrong type, bad value).
ControllerProgramConfig load_controller_config(const std::string& path);
/// The same from TOML text (`source` names it in messages).
ControllerProgramConfig parse_controller_config(const std::string& toml_text, const std::string& source = "<string>");

/// The law of the configured cell, validated. Throws what the law's
/// constructor throws (control::ConfigError) on a bad configuration, and
/// ControllerConfigError for a cell without a law.
std::unique_ptr<hil::control::CellLaw> make_law(const ControllerProgramConfig& cfg);

/// [controller] tare_samples (the controller program's own key, whatever the
/// law), `def` if absent. Throws ControllerConfigError out of [0, 10000].
int read_tare_samples(const hil::config::TomlSection<ControllerConfigError>& controller, int def);

/// Throws ControllerConfigError unless `law` commands as many joints as
/// the device list has drives. Setup path.
void require_law_fits_devices(const hil::control::CellLaw& law, const ControllerProgramConfig& cfg);

}  // namespace hil::controller
