#include "drivers/can/can_frame.hpp"

#include <algorithm>
#include <cstring>

namespace hil::can {
namespace {
constexpr std::array<std::uint8_t, 16> kFdDlcToLength = {0, 1, 2, 3, 4, 5, 6, 7,
                                                          8, 12, 16, 20, 24, 32, 48, 64};
}

bool is_valid_fd_length(std::size_t length) noexcept {
  return std::find(kFdDlcToLength.begin(), kFdDlcToLength.end(), length) != kFdDlcToLength.end();
}

std::size_t round_up_fd_length(std::size_t length) {
  for (auto l : kFdDlcToLength)
    if (l >= length) return l;
  throw CanFrameError("CAN FD payload of " + std::to_string(length) + " bytes exceeds 64");
}

std::uint8_t fd_length_to_dlc(std::size_t length) {
  for (std::size_t dlc = 0; dlc < kFdDlcToLength.size(); ++dlc)
    if (kFdDlcToLength[dlc] == length) return static_cast<std::uint8_t>(dlc);
  throw CanFrameError("illegal CAN FD length " + std::to_string(length) +
                      " (legal: 0..8, 12, 16, 20, 24, 32, 48, 64)");
}

std::size_t dlc_to_length(std::uint8_t dlc, bool fd) {
  if (dlc > 15) throw CanFrameError("DLC " + std::to_string(dlc) + " is above 15");
  if (fd) return kFdDlcToLength[dlc];
  return std::min<std::size_t>(dlc, 8);
}

bool CanFrame::is_valid() const noexcept {
  if (id > (extended ? kMaxExtendedId : kMaxStandardId)) return false;
  if (fd) return !rtr && is_valid_fd_length(length);
  return length <= kMaxClassicLength && !bitrate_switch && !error_state_indicator;
}

void CanFrame::validate() const {
  if (is_valid()) return;
  const std::uint32_t max_id = extended ? kMaxExtendedId : kMaxStandardId;
  if (id > max_id)
    throw CanFrameError("CAN ID 0x" + [&] {
      char b[16];
      std::snprintf(b, sizeof b, "%X", id);
      return std::string(b);
    }() + (extended ? " exceeds 29 bits" : " exceeds 11 bits (use an extended ID)"));
  if (fd) {
    if (rtr) throw CanFrameError("CAN FD frames have no RTR");
    if (!is_valid_fd_length(length))
      throw CanFrameError("illegal CAN FD length " + std::to_string(length));
  } else {
    if (length > kMaxClassicLength)
      throw CanFrameError("classic CAN frame of " + std::to_string(length) +
                          " bytes (at most 8; use CAN FD)");
    if (bitrate_switch || error_state_indicator)
      throw CanFrameError("BRS/ESI flags only exist on CAN FD frames");
  }
}

CanFrame CanFrame::classic(std::uint32_t id, std::span<const std::uint8_t> payload, bool ext) {
  CanFrame f;
  f.id = id;
  f.extended = ext || id > kMaxStandardId;
  if (payload.size() > kMaxClassicLength)
    throw CanFrameError("classic CAN frame of " + std::to_string(payload.size()) +
                        " bytes (at most 8; use CAN FD)");
  f.length = static_cast<std::uint8_t>(payload.size());
  std::copy(payload.begin(), payload.end(), f.data.begin());
  f.validate();
  return f;
}

CanFrame CanFrame::classic(std::uint32_t id, std::initializer_list<std::uint8_t> payload, bool ext) {
  return classic(id, std::span<const std::uint8_t>(payload.begin(), payload.size()), ext);
}

CanFrame CanFrame::fd_frame(std::uint32_t id, std::span<const std::uint8_t> payload, bool ext,
                            bool brs) {
  CanFrame f;
  f.id = id;
  f.extended = ext || id > kMaxStandardId;
  f.fd = true;
  f.bitrate_switch = brs;
  if (!is_valid_fd_length(payload.size()))
    throw CanFrameError("illegal CAN FD length " + std::to_string(payload.size()) +
                        " (legal: 0..8, 12, 16, 20, 24, 32, 48, 64)");
  f.length = static_cast<std::uint8_t>(payload.size());
  std::copy(payload.begin(), payload.end(), f.data.begin());
  f.validate();
  return f;
}

bool operator==(const CanFrame& a, const CanFrame& b) {
  return a.id == b.id && a.extended == b.extended && a.rtr == b.rtr && a.fd == b.fd &&
         a.bitrate_switch == b.bitrate_switch &&
         a.error_state_indicator == b.error_state_indicator && a.length == b.length &&
         (a.rtr || std::memcmp(a.data.data(), b.data.data(), a.length) == 0);
}

}  // namespace hil::can
