#include "drivers/canopen/realtime_driver.hpp"

namespace hil::canopen {

bool drive_node_once(can::CanBus& bus, LocalNode& node, const WallClock& clock,
                     std::chrono::microseconds max_wait) {
  const std::optional<can::ReceivedFrame> rf = bus.receive_frame(max_wait);
  const std::uint64_t now = clock.now_us();
  if (rf) node.handle(rf->frame, now);
  node.process(now);
  return rf.has_value();
}

}  // namespace hil::canopen
