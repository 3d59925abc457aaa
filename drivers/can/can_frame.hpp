// A classic CAN or CAN FD frame, independent of any transport.
//
// One implementation of the ID and DLC/length rules for the whole project:
//   classic CAN: 0..8 data bytes, DLC = length;
//   CAN FD: lengths 0..8, 12, 16, 20, 24, 32, 48, 64 (DLC 0..15);
//   standard IDs are 11 bit (0..0x7FF), extended IDs 29 bit (0..0x1FFFFFFF).
#pragma once

#include <array>
#include <cstdint>
#include <span>
#include <stdexcept>
#include <string>

#include "drivers/error/error.hpp"

namespace hil::can {

/// Bad frame content (ID out of range, illegal length, ...). Thrown on
/// construction paths, never by the cyclic receive path. Code: Errc::kInvalidFrame.
class CanFrameError : public Error {
 public:
  explicit CanFrameError(const std::string& what, std::error_code code = Errc::kInvalidFrame)
      : Error(code, what) {}
};

inline constexpr std::uint32_t kMaxStandardId = 0x7FF;
inline constexpr std::uint32_t kMaxExtendedId = 0x1FFFFFFF;
inline constexpr std::size_t kMaxClassicLength = 8;
inline constexpr std::size_t kMaxFdLength = 64;

/// True if `length` bytes is a legal CAN FD payload length.
bool is_valid_fd_length(std::size_t length) noexcept;
/// Smallest legal CAN FD payload length >= `length` (throws above 64).
std::size_t round_up_fd_length(std::size_t length);
/// CAN FD DLC code (0..15) for a legal FD length; throws otherwise.
std::uint8_t fd_length_to_dlc(std::size_t length);
/// Payload length for a DLC code; classic DLC 9..15 means 8 bytes.
std::size_t dlc_to_length(std::uint8_t dlc, bool fd);

struct CanFrame {
  std::uint32_t id = 0;      ///< 11- or 29-bit identifier (no flag bits)
  bool extended = false;     ///< 29-bit identifier
  bool rtr = false;          ///< remote transmission request (classic only)
  bool fd = false;           ///< CAN FD frame
  bool bitrate_switch = false;     ///< FD BRS flag
  bool error_state_indicator = false;  ///< FD ESI flag
  std::uint8_t length = 0;   ///< payload bytes (for RTR: requested DLC)
  std::array<std::uint8_t, kMaxFdLength> data{};

  /// Classic frame; picks extended if `id` > 0x7FF unless forced.
  /// Throws CanFrameError on an ID out of range or more than 8 bytes.
  static CanFrame classic(std::uint32_t id, std::span<const std::uint8_t> payload,
                          bool extended = false);
  static CanFrame classic(std::uint32_t id, std::initializer_list<std::uint8_t> payload,
                          bool extended = false);
  /// CAN FD frame; throws CanFrameError unless the length is a legal FD length.
  static CanFrame fd_frame(std::uint32_t id, std::span<const std::uint8_t> payload,
                           bool extended = false, bool bitrate_switch = false);

  std::span<const std::uint8_t> payload() const { return {data.data(), length}; }

  /// Throws CanFrameError when the frame breaks an ID or length rule.
  void validate() const;
  /// The rules of validate() without the message: true if the frame is
  /// legal. Never throws; cycle-safe (CanBus::try_send uses it).
  bool is_valid() const noexcept;

  friend bool operator==(const CanFrame& a, const CanFrame& b);
};

}  // namespace hil::can
