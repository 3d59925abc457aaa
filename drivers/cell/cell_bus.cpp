#include "drivers/cell/cell_bus.hpp"

#include <string_view>

#include "drivers/can/bus_factory.hpp"

namespace hil::cell {

std::string fd_interface_refused(const std::string& interface, const std::string& bus_message) {
  return "devices.can_fd = true (the drives' PDOs on CAN FD frames) needs a CAN FD interface: " + bus_message +
         "; in tools/vcan-vm give --mtu 72 (`tools/vcan-vm --ifaces " + interface +
         " --mtu 72 -- ...`), or run the cell on classic CAN with devices.can_fd = false";
}

std::unique_ptr<can::CanBus> open_cell_bus(const std::string& spec, bool can_fd) {
  can::BusSpec bus = can::parse_bus_spec(spec);
  if (!can_fd || bus.kind == can::BusSpec::Kind::kLoopback) return can::open_bus(bus);
  bus.socketcan.fd = true;
  try {
    return can::open_bus(bus);
  } catch (const can::CanBusError& e) {
    // Only the FD refusal (socketcan_messages::interface_not_fd) is
    // reworded; a missing or down interface says so itself.
    const std::string prefix = "CAN interface " + bus.name + " has MTU ";
    if (std::string_view(e.what()).substr(0, prefix.size()) != prefix) throw;
    throw can::CanBusError(fd_interface_refused(bus.name, e.what()), e.code());
  }
}

}  // namespace hil::cell
