// Shared CANopen (CiA 301) basics: node IDs, the predefined connection set
// (COB-IDs), the project exception family and little-endian byte helpers.
// The services send with the bus's noexcept CanBus::try_send on their
// cyclic paths and count the result in a can::SendCounters.
//
// All multi-byte CANopen data are little-endian (CiA 301, 7.1.3).
#pragma once

#include <bit>
#include <cstdint>
#include <cstring>
#include <span>
#include <stdexcept>
#include <string>
#include <type_traits>

#include "drivers/can/can_bus.hpp"
#include "drivers/can/can_frame.hpp"

namespace hil::canopen {

/// Base of every exception thrown by hil::canopen (setup paths only; the
/// cyclic paths return a status and never throw). Code: Errc::kConfig for
/// a bad argument unless the thrower gives another (SdoAbort: its abort code).
class CanopenError : public Error {
 public:
  explicit CanopenError(const std::string& what, std::error_code code = Errc::kConfig)
      : Error(code, what) {}
};

/// A CANopen node ID, 1..127.
using NodeId = std::uint8_t;
inline constexpr NodeId kMinNodeId = 1;
inline constexpr NodeId kMaxNodeId = 127;

/// Throws CanopenError naming `what` and the value unless 1 <= id <= 127.
void validate_node_id(unsigned id, const char* what = "node ID");

/// Predefined connection set (CiA 301, 7.3.5). `k` is the 1-based PDO number.
namespace cob {
inline constexpr std::uint32_t kNmt = 0x000;
inline constexpr std::uint32_t kSync = 0x080;
inline constexpr std::uint32_t kEmcyBase = 0x080;
inline constexpr std::uint32_t kTpdo1Base = 0x180;
inline constexpr std::uint32_t kRpdo1Base = 0x200;
inline constexpr std::uint32_t kSdoTxBase = 0x580;  ///< server -> client
inline constexpr std::uint32_t kSdoRxBase = 0x600;  ///< client -> server
inline constexpr std::uint32_t kHeartbeatBase = 0x700;

constexpr std::uint32_t emcy(NodeId node) { return kEmcyBase + node; }
/// TPDO k (1..4) of `node`: 0x180 + (k-1)*0x100 + node.
constexpr std::uint32_t tpdo(unsigned k, NodeId node) { return kTpdo1Base + (k - 1) * 0x100 + node; }
/// RPDO k (1..4) of `node`: 0x200 + (k-1)*0x100 + node.
constexpr std::uint32_t rpdo(unsigned k, NodeId node) { return kRpdo1Base + (k - 1) * 0x100 + node; }
constexpr std::uint32_t sdo_tx(NodeId node) { return kSdoTxBase + node; }
constexpr std::uint32_t sdo_rx(NodeId node) { return kSdoRxBase + node; }
constexpr std::uint32_t heartbeat(NodeId node) { return kHeartbeatBase + node; }

/// Bit 31 of a PDO/SYNC/EMCY COB-ID object: the object is not valid.
inline constexpr std::uint32_t kInvalidBit = 0x80000000u;
/// Bit 30 of a PDO COB-ID: no RTR allowed on this PDO.
inline constexpr std::uint32_t kNoRtrBit = 0x40000000u;
/// Bit 29: 29-bit (extended) identifier.
inline constexpr std::uint32_t kExtendedBit = 0x20000000u;
}  // namespace cob

/// Little-endian encode of an arithmetic value into `out` (sizeof(T) bytes).
template <class T>
void put_le(std::uint8_t* out, T value) {
  static_assert(std::is_arithmetic_v<T>);
  std::uint8_t raw[sizeof(T)];
  std::memcpy(raw, &value, sizeof(T));
  if constexpr (std::endian::native == std::endian::little) {
    std::memcpy(out, raw, sizeof(T));
  } else {
    for (std::size_t i = 0; i < sizeof(T); ++i) out[i] = raw[sizeof(T) - 1 - i];
  }
}

/// Little-endian decode of sizeof(T) bytes at `in`.
template <class T>
T get_le(const std::uint8_t* in) {
  static_assert(std::is_arithmetic_v<T>);
  std::uint8_t raw[sizeof(T)];
  if constexpr (std::endian::native == std::endian::little) {
    std::memcpy(raw, in, sizeof(T));
  } else {
    for (std::size_t i = 0; i < sizeof(T); ++i) raw[i] = in[sizeof(T) - 1 - i];
  }
  T value;
  std::memcpy(&value, raw, sizeof(T));
  return value;
}

/// "0x6071:00" style text for an object address.
std::string format_address(std::uint16_t index, std::uint8_t subindex);

}  // namespace hil::canopen
