#include "drivers/canopen/common.hpp"

#include <cstdio>

namespace hil::canopen {

void validate_node_id(unsigned id, const char* what) {
  if (id < kMinNodeId || id > kMaxNodeId) {
    throw CanopenError(std::string(what) + " " + std::to_string(id) +
                       " is out of range: CANopen node IDs are 1..127");
  }
}

std::string format_address(std::uint16_t index, std::uint8_t subindex) {
  char buf[16];
  std::snprintf(buf, sizeof buf, "0x%04X:%02X", unsigned{index}, unsigned{subindex});
  return buf;
}

}  // namespace hil::canopen
