// Open a CanBus from a one-string description, as given on a command line
// (`--can vcan0`), so programs need not know which implementation they get.
//
//   vcan0                          SocketCAN on vcan0, default options
//   socketcan:can0                 the same, explicit
//   vcan1,fd,own                   with options (comma-separated):
//       fd             CAN FD frames (interface MTU 72)
//       own            receive own messages (CAN_RAW_RECV_OWN_MSGS)
//       no-loopback    CAN_RAW_LOOPBACK off
//       no-errors      error mask 0 (no BusErrorEvents)
//       tx-wait-ms=N   transmit wait bound in ms (default 50)
//   loopback:cell[,own]            endpoint on the in-process loopback network
//                                  named "cell" (shared by every open_bus of
//                                  that name in this process)
#pragma once

#include <memory>
#include <string>

#include "drivers/can/can_bus.hpp"
#include "drivers/can/loopback_bus.hpp"
#include "drivers/can/socketcan_bus.hpp"

namespace hil::can {

/// A parsed bus description.
struct BusSpec {
  enum class Kind { kSocketCan, kLoopback };
  Kind kind = Kind::kSocketCan;
  std::string name;            ///< interface ("vcan0") or loopback network name
  SocketCanOptions socketcan;  ///< SocketCAN options (kind == kSocketCan)
  bool receive_own = false;    ///< loopback endpoint sees its own frames
};

/// Parse a spec (grammar above). Throws CanBusError naming the bad part and
/// the accepted forms. Kernel-independent; not for the cycle.
BusSpec parse_bus_spec(const std::string& spec);

/// Open the bus a spec describes. Throws CanBusError as parse_bus_spec and
/// as SocketCanBus's constructor (missing interface, no kernel CAN, ...).
/// Not for the cycle.
std::unique_ptr<CanBus> open_bus(const std::string& spec);
std::unique_ptr<CanBus> open_bus(const BusSpec& spec);

/// The process-wide loopback network of this name, created on first use and
/// kept while any endpoint of it lives. Thread-safe.
std::shared_ptr<LoopbackNetwork> shared_loopback_network(const std::string& name);

}  // namespace hil::can
