// The controller program's configuration, read from the scenario file.
//
// Sections the controller owns (every key checked; an unknown key is an
// error naming it): [trajectory] [controller] [pacing]. From the sections it
// shares with the plant it reads only what it needs, type-checked:
// [robot] link1_length_m, link2_length_m; [workpiece] surface_y_m (the
// *nominal* surface: the controller never sees the true one); [tool]
// radius_m (the tool centre follows the surface offset by the radius);
// [devices] drive_node_ids, master_node_id, sensor_base, sensor_streaming,
// sensor_mount_angle_rad, master_heartbeat_ms, drive_heartbeat_ms,
// heartbeat_consumer_ms, rated_torque_nm.
// Defaults: the paper's gains and CELL.md's cell (docs/scenarios.md lists
// every key with its unit).
#pragma once

#include <array>
#include <cstdint>
#include <string>

#include "control/surface_finishing_controller.hpp"

namespace hil::controller {

struct PacingConfig {
  bool realtime = false;             ///< [pacing] mode = "realtime" | "lockstep"
  double period_s = 0.004;           ///< control period T [s]
  double deadline_fraction = 0.8;    ///< realtime: feedback due within this fraction of T
  double lockstep_timeout_s = 0.5;   ///< lockstep: feedback due within this time [s]
  double extra_time_s = 0.0;         ///< run this long after the task ends [s]
  /// Longest stay in one CiA 402 state while enabling [s] (standard masters
  /// 0.4 s; lockstep runs on a slow machine get 2 s by default).
  double enable_step_timeout_s = 0.4;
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
  std::array<std::uint8_t, 2> drive_node_ids{1, 2};
  std::uint8_t master_node_id = 0x7F;
  std::uint8_t sensor_base = 0x01;
  bool sensor_streaming = false;       ///< our SYNC-streaming extension of the ATI protocol
  double sensor_mount_angle_rad = 0.0; ///< sensor x axis relative to link 2 (along the link)
  std::uint16_t master_heartbeat_ms = 20;
  std::uint16_t drive_heartbeat_ms = 50;
  std::uint16_t heartbeat_consumer_ms = 500;  ///< drives fault if the master is silent this long
  /// The master stops when a drive's heartbeat is silent this long (default
  /// 150 ms realtime, 1000 ms lockstep).
  std::uint16_t drive_heartbeat_timeout_ms = 150;
  int tare_samples = 25;              ///< sensor tare: mean of this many samples at start
};

struct ControllerProgramConfig {
  hil::control::ControllerConfig control;
  PacingConfig pacing;
  DevicesConfig devices;
};

/// Reads and validates the controller's part of a scenario file. Throws
/// std::runtime_error naming the file and `section.key` of the first
/// problem (unknown key, wrong type, bad value).
ControllerProgramConfig load_controller_config(const std::string& path);

}  // namespace hil::controller
