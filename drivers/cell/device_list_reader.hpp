// Reading a cell's device list from a scenario: the robot's defaults
// (robot_devices), replaced by the scenario's [[devices.drive]] entries if
// it has any, and the [devices] keys of the bus layout. The plant and the
// controller both read the list through this one function, so they agree
// on it. Setup path only (allocates, throws).
//
//   [devices]
//   master_node_id = 0x7F        # the controller's node
//   sensor_kind = "ati_netcanoem"
//   sensor_base = 0x01           # ATI: IDs 0x010..0x01F
//   sensor_streaming = false
//   can_fd = false               # true: the drives' PDOs on CAN FD (docs/bus.md)
//   [[devices.drive]]            # one per joint, in joint order
//   node_id = 1
//   name = "base"
//   rated_torque_nm = 245.0
//   torque_limit_nm = 245.0
//   counts_per_rev = 156400
//   encoders = ["motor"]
#pragma once

#include <set>
#include <string>
#include <string_view>

#include <toml++/toml.h>

#include "drivers/cell/device_list.hpp"

namespace hil::cell {

/// The [devices] keys read_device_list() reads (for a caller's strict
/// [devices] section that also holds its own keys).
const std::set<std::string>& device_list_keys();

/// The device list of `robot_model` as the scenario `root` (from `source`)
/// sets it, validated. Throws DeviceListError naming `source` and the key.
DeviceList read_device_list(const toml::table& root, const std::string& source, std::string_view robot_model);

}  // namespace hil::cell
