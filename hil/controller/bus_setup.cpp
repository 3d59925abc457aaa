#include "hil/controller/bus_setup.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>

namespace hil::controller {

CellHardwareConfig hardware_config(const ControllerProgramConfig& cfg) {
  CellHardwareConfig s;
  s.devices = cfg.devices.list;
  const double T = cfg.pacing.period_s;
  const auto T_us = static_cast<std::uint32_t>(std::lround(T * 1e6));
  // In lockstep there is no fixed SYNC spacing: the SYNC-loss supervision
  // must outlast the lockstep deadline. 0x2000 holds at most 255 periods;
  // when that is shorter (a 0.5 ms period: 127 ms against a 0.5 s
  // deadline) the supervision is off (0) and the drives' master-heartbeat
  // consumer (0x1016) alone stops them if the controller dies.
  const long needed = std::lround(std::ceil(cfg.pacing.lockstep_timeout_s / T)) + 1;
  const auto lockstep_factor = static_cast<std::uint8_t>(needed > 255 ? 0 : std::max(needed, 3L));
  for (const auto& drive : cfg.devices.list.drives) {
    hil::cia402::DriveMasterConfig d;
    d.node_id = drive.node_id;
    d.cycle_period_us = T_us;
    if (!cfg.pacing.realtime) {
      d.sync_timeout_factor = lockstep_factor;
      // The statusword with every SYNC, so the enable walk sees each SYNC's
      // state whatever the threads' timing: the walk, and the run, repeat.
      d.tpdo2_transmission_type = 1;
    } else if (cfg.pacing.drive_sync_timeout_periods > 0)
      d.sync_timeout_factor = static_cast<std::uint8_t>(cfg.pacing.drive_sync_timeout_periods);
    d.drive_heartbeat_ms = cfg.devices.drive_heartbeat_ms;
    d.master_node_id = cfg.devices.list.master_node_id;
    d.master_heartbeat_timeout_ms = cfg.devices.heartbeat_consumer_ms;
    d.step_timeout = std::chrono::milliseconds(std::lround(cfg.pacing.enable_step_timeout_s * 1e3));
    if (drive.has_load_encoder()) d.load_counts_per_rev = static_cast<std::uint32_t>(std::lround(drive.load_counts_per_rev));
    d.can_fd = cfg.devices.list.can_fd;  // FD PDOs; with a load encoder the 16-byte TPDO1
    s.drives.push_back(d);
  }
  s.group.master_node_id = cfg.devices.list.master_node_id;
  s.group.master_heartbeat_ms = cfg.devices.master_heartbeat_ms;
  s.group.cycle_period_us = T_us;
  s.group.lockstep = !cfg.pacing.realtime;
  s.group.lockstep_timeout_us = static_cast<std::uint32_t>(cfg.pacing.lockstep_timeout_s * 1e6);
  s.group.drive_heartbeat_timeout_ms = cfg.devices.drive_heartbeat_timeout_ms;
  s.sensor.cia401_scaling = cfg.devices.sensor_scaling;
  s.sensor.master_node_id = cfg.devices.list.master_node_id;
  s.sensor.module_heartbeat_ms = cfg.devices.drive_heartbeat_ms;
  s.sensor.master_heartbeat_timeout_ms = cfg.devices.heartbeat_consumer_ms;
  return s;
}

}  // namespace hil::controller
