#include "hil/runner/drive_supervision.hpp"

#include <algorithm>

#include "drivers/cia402/drive_object_dictionary.hpp"
#include "hil/controller/bus_setup.hpp"
#include "hil/controller/controller_config.hpp"

namespace hil::runner {

double DriveSupervision::bound_s() const noexcept { return std::max(heartbeat_consumer_s, sync_loss_s); }

DriveSupervision drive_supervision(const hil::controller::CellHardwareConfig& hw) {
  DriveSupervision s;
  s.master_node_id = hw.devices.master_node_id;
  s.period_s = hw.group.cycle_period_us * 1e-6;
  const std::uint8_t drive_default_factor = hil::cia402::DriveParameters{}.sync_timeout_factor;
  for (const auto& d : hw.drives) {
    s.drive_node_ids.push_back(d.node_id);
    s.heartbeat_consumer_s = std::max(s.heartbeat_consumer_s, d.master_heartbeat_timeout_ms * 1e-3);
    const std::uint8_t factor = d.sync_timeout_factor.value_or(drive_default_factor);
    s.sync_loss_s = std::max(s.sync_loss_s, factor * d.cycle_period_us * 1e-6);
  }
  return s;
}

DriveSupervision drive_supervision_of(const std::string& config_path) {
  return drive_supervision(hil::controller::hardware_config(hil::controller::load_controller_config(config_path)));
}

double plant_grace_s(const DriveSupervision& supervision, double margin_s) noexcept {
  return supervision.bound_s() + margin_s;
}

}  // namespace hil::runner
