// Optional wall-clock driver for a LocalNode in a program that runs in real
// time (e.g. a drive emulator on vcan that is not paced by a simulation):
// waits for the next frame at most `max_wait`, hands it to the node with the
// wall-clock time, then runs the node's timers. The plant does not use
// this: it calls LocalNode::handle/process with its simulated time.
#pragma once

#include <chrono>

#include "drivers/can/can_bus.hpp"
#include "drivers/canopen/local_node.hpp"
#include "drivers/canopen/wall_clock.hpp"

namespace hil::canopen {

/// One iteration: receive (up to `max_wait`), node.handle(frame, now),
/// node.process(now). Returns true if a frame was received. Bus error
/// events are skipped. Throws CanBusError if the interface fails; the node
/// itself never throws.
bool drive_node_once(can::CanBus& bus, LocalNode& node, const WallClock& clock,
                     std::chrono::microseconds max_wait = std::chrono::microseconds(1000));

}  // namespace hil::canopen
