// Opening the cell's bus in the frame format its device list asks for: the
// plant, the controller and the runner's recorder all open it through this
// one function, so a CAN FD cell (devices.can_fd) gets FD sockets
// everywhere or a clear refusal before anything is sent.
#pragma once

#include <memory>
#include <string>

#include "drivers/can/can_bus.hpp"

namespace hil::cell {

/// Opens `spec` (hil::can::open_bus: "vcan0", "can0,own", "loopback:NAME")
/// with CAN_RAW_FD_FRAMES when `can_fd` (an in-process loopback bus always
/// carries FD frames). Throws hil::can::CanBusError as open_bus does; when
/// `can_fd` is asked of an interface without FD support the message names
/// devices.can_fd, the interface and the fix (`ip link set IFACE mtu 72`
/// for vcan, `fd on` with a data bit rate for a real controller). Not for
/// the cycle.
std::unique_ptr<can::CanBus> open_cell_bus(const std::string& spec, bool can_fd);

/// The message of that refusal, from the bus's own (exposed for tests).
std::string fd_interface_refused(const std::string& interface, const std::string& bus_message);

}  // namespace hil::cell
