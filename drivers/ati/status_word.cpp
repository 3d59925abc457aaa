#include "drivers/ati/status_word.hpp"

namespace hil::ati {

const char* status_bit_name(int bit) {
  switch (bit) {
    case 0: return "watchdog reset";
    case 1: return "DAC/ADC check too high";
    case 2: return "DAC/ADC check too low";
    case 3: return "artificial analog ground out of range";
    case 4: return "power supply too high";
    case 5: return "power supply too low";
    case 6: return "bad active calibration";
    case 7: return "EEPROM failure";
    case 8: return "configuration invalid";
    case 9: return "reserved bit 9";
    case 10: return "reserved bit 10";
    case 11: return "sensor temperature too high";
    case 12: return "sensor temperature too low";
    case 13: return "reserved bit 13";
    case 14: return "CAN bus error";
    case 15: return "any error";
    default: return "no such bit";
  }
}

std::string describe_status(std::uint16_t status) {
  if (status == 0) return "ok";
  std::string out;
  for (int bit = 0; bit < 16; ++bit) {
    const auto mask = static_cast<std::uint16_t>(1u << bit);
    if (!(status & mask)) continue;
    if (!out.empty()) out += ", ";
    out += "bit " + std::to_string(bit) + " " + status_bit_name(bit);
    if (mask & kCriticalStatusMask) out += " (critical)";
  }
  return out;
}

}  // namespace hil::ati
