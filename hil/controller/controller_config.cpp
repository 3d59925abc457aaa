#include "hil/controller/controller_config.hpp"


#include "drivers/cell/device_list_reader.hpp"
#include "drivers/config/toml_file.hpp"
#include "drivers/config/toml_section.hpp"
#include "hil/controller/elastic_law_config.hpp"
#include "hil/controller/fivebar_law_config.hpp"
#include "hil/controller/pagilla_law_config.hpp"

namespace hil::controller {
namespace {

// Strict TOML sections (drivers/config/toml_section.hpp): a key no one reads
// in a strict section is an error naming it, with the nearest known key.
using Section = hil::config::TomlSection<ControllerConfigError>;

std::string read_robot_model(const toml::table& root, const std::string& source) {
  Section robot(root, "robot", source, false);
  return robot.text("model", ControllerProgramConfig{}.robot_model, hil::cell::known_robot_models());
}

PacingConfig read_pacing(const toml::table& root, const std::string& source) {
  PacingConfig p;
  Section s(root, "pacing", source, true);
  p.realtime = s.text("mode", p.realtime ? "realtime" : "lockstep", {"lockstep", "realtime"}) == "realtime";
  p.period_s = s.positive("period_s", p.period_s);
  p.deadline_fraction = s.number("deadline_fraction", p.deadline_fraction);
  if (!(p.deadline_fraction > 0.0 && p.deadline_fraction <= 1.0)) s.fail("deadline_fraction", "must be in (0, 1]");
  p.lockstep_timeout_s = s.positive("lockstep_timeout_s", p.lockstep_timeout_s);
  p.extra_time_s = s.number("extra_time_s", p.extra_time_s);
  p.enable_step_timeout_s = s.positive(
      "enable_step_timeout_s", p.realtime ? p.enable_step_timeout_s : PacingConfig::kLockstepEnableStepTimeout_s);
  p.max_late_cycles = static_cast<int>(s.integer("max_late_cycles", p.max_late_cycles, 0, 100));
  p.drive_sync_timeout_periods =
      static_cast<int>(s.integer("drive_sync_timeout_periods", p.drive_sync_timeout_periods, 0, 255));
  p.lockstep_start_sync = static_cast<int>(s.integer("lockstep_start_sync", p.lockstep_start_sync, 1, 100000));
  s.finish();
  return p;
}

// [devices] sensor_n_per_count / sensor_offset_counts: the CiA 401 sensor's
// scaling (codes -> N), the controller's calibration: required for a
// cia401_analog sensor, refused for any other kind.
std::optional<hil::cia401::ForceScaling> read_sensor_scaling(const Section& dev, const std::string& source,
                                                             const hil::cell::ForceSensorSpec& sensor) {
  constexpr const char* kFactor = "sensor_n_per_count";
  constexpr const char* kOffset = "sensor_offset_counts";
  const bool has_factor = dev.has(kFactor), has_offset = dev.has(kOffset);
  if (sensor.kind != hil::cell::ForceSensorKind::kCia401AnalogInput) {
    for (const char* key : {kFactor, kOffset})
      if (dev.has(key))
        dev.fail(key, std::string("only for a cia401_analog sensor (devices.sensor_kind is \"") +
                          hil::cell::to_string(sensor.kind) + "\")");
    return std::nullopt;
  }
  if (!has_factor || !has_offset)
    throw ControllerConfigError(
        source + ": devices.sensor_n_per_count, devices.sensor_offset_counts: the cia401_analog force sensor (node " +
        std::to_string(sensor.node_id) + ") needs its scaling, the controller's calibration (no default): give " +
        "sensor_n_per_count = [kx, ky, kz] (N per A/D count) and sensor_offset_counts = [ox, oy, oz] (the codes at "
        "zero force); missing: " +
        (!has_factor && !has_offset ? std::string("both") : std::string(has_factor ? kOffset : kFactor)));
  hil::cia401::ForceScaling s;
  s.newton_per_count = dev.fixed<3>(kFactor, {});
  s.offset_counts = dev.fixed<3>(kOffset, {});
  try {
    s.validate();
  } catch (const hil::cia401::ForceScalingError& e) {
    dev.fail(kFactor, e.what());
  }
  return s;
}

DevicesConfig read_devices(const toml::table& root, const std::string& source, const std::string& robot_model,
                           bool realtime) {
  DevicesConfig d;
  try {
    d.list = hil::cell::read_device_list(root, source, robot_model);
  } catch (const hil::cell::DeviceListError& e) {
    throw ControllerConfigError(e.what());
  }
  Section dev(root, "devices", source, false);
  auto ms = [&](const char* key, std::uint16_t def, std::int64_t lo) {
    return static_cast<std::uint16_t>(dev.integer(key, def, lo, 65535));
  };
  d.master_heartbeat_ms = ms("master_heartbeat_ms", d.master_heartbeat_ms, 1);
  d.drive_heartbeat_ms = ms("drive_heartbeat_ms", d.drive_heartbeat_ms, 0);
  d.heartbeat_consumer_ms = ms("heartbeat_consumer_ms", d.heartbeat_consumer_ms, 0);
  d.drive_heartbeat_timeout_ms = ms("drive_heartbeat_timeout_ms",
                                    realtime ? d.drive_heartbeat_timeout_ms
                                             : DevicesConfig::kLockstepDriveHeartbeatTimeout_ms,
                                    0);
  d.sensor_scaling = read_sensor_scaling(dev, source, d.list.sensor);
  return d;
}

ControllerProgramConfig from_table(const toml::table& root, const std::string& source) {
  ControllerProgramConfig cfg;
  cfg.robot_model = read_robot_model(root, source);
  cfg.pacing = read_pacing(root, source);
  cfg.devices = read_devices(root, source, cfg.robot_model, cfg.pacing.realtime);
  // The cell's law (robot.model picks it; one reader per law).
  Section ctl(root, "controller", source, true);
  if (cfg.robot_model == "pagilla") cfg.pagilla = read_pagilla_law_config(root, source, ctl);
  else if (cfg.robot_model == "fivebar") cfg.fivebar = read_fivebar_law_config(root, source, ctl);
  else if (cfg.robot_model == "elastic2link") cfg.elastic = read_elastic_law_config(root, source, ctl);
  cfg.devices.tare_samples = read_tare_samples(ctl, cfg.devices.tare_samples);
  ctl.finish();
  std::unique_ptr<hil::control::CellLaw> law;
  try {
    law = make_law(cfg);  // the law's own checks (gains, trajectory)
  } catch (const std::exception& e) {
    throw ControllerConfigError(source + ": " + e.what());
  }
  try {
    require_law_fits_devices(*law, cfg);
  } catch (const ControllerConfigError& e) {
    throw ControllerConfigError(source + ": " + e.what());
  }
  return cfg;
}

}  // namespace

ControllerProgramConfig parse_controller_config(const std::string& text, const std::string& source) {
  return from_table(hil::config::parse_toml<ControllerConfigError>(text, source), source);
}

ControllerProgramConfig load_controller_config(const std::string& path) {
  return from_table(hil::config::load_toml<ControllerConfigError>(path), path);
}

int read_tare_samples(const Section& ctl, int def) {
  return static_cast<int>(ctl.integer("tare_samples", def, 0, 10000));
}

void require_law_fits_devices(const hil::control::CellLaw& law, const ControllerProgramConfig& cfg) {
  if (law.joint_count() == cfg.devices.list.drives.size()) return;
  throw ControllerConfigError("devices.drive: the " + cfg.robot_model + " law commands " +
                              std::to_string(law.joint_count()) + " joints but the device list has " +
                              std::to_string(cfg.devices.list.drives.size()) +
                              " drives; give one [[devices.drive]] per joint");
}

std::unique_ptr<hil::control::CellLaw> make_law(const ControllerProgramConfig& cfg) {
  if (cfg.robot_model == "pagilla") return std::make_unique<hil::control::PagillaLaw>(cfg.pagilla);
  if (cfg.robot_model == "fivebar") return std::make_unique<hil::control::FivebarLaw>(cfg.fivebar);
  if (cfg.robot_model == "elastic2link") return std::make_unique<hil::control::ElasticImpedanceLaw>(cfg.elastic.law);
  throw ControllerConfigError("robot.model: the controller has no law for \"" + cfg.robot_model + "\"");
}

}  // namespace hil::controller
