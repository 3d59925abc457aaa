// Emergency (CiA 301, 7.2.7): EMCY frames on 0x080+id with 8 bytes
// [error code u16 LE, error register 0x1001 u8, 5 manufacturer bytes]; the
// error-reset message (code 0x0000) when the last active error clears; the
// predefined error field 0x1003 (sub 0 = count, sub 1 = newest; writing 0
// to sub 0 clears the history) and the error register 0x1001.
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <optional>
#include <vector>

#include "drivers/can/can_bus.hpp"
#include "drivers/canopen/common.hpp"
#include "drivers/canopen/object_dictionary.hpp"

namespace hil::canopen {

/// Error register 0x1001 bits (CiA 301, 7.5.2.2).
namespace error_register {
inline constexpr std::uint8_t kGeneric = 0x01;
inline constexpr std::uint8_t kCurrent = 0x02;
inline constexpr std::uint8_t kVoltage = 0x04;
inline constexpr std::uint8_t kTemperature = 0x08;
inline constexpr std::uint8_t kCommunication = 0x10;
inline constexpr std::uint8_t kDeviceProfile = 0x20;
inline constexpr std::uint8_t kManufacturer = 0x80;
}  // namespace error_register

/// Emergency error codes used in this project (CiA 301 Table 21, CiA 402).
namespace emcy_code {
inline constexpr std::uint16_t kErrorReset = 0x0000;        ///< error reset / no error
inline constexpr std::uint16_t kGeneric = 0x1000;
inline constexpr std::uint16_t kCurrent = 0x2000;
inline constexpr std::uint16_t kOverCurrent = 0x2310;       ///< continuous over-current (device output side)
inline constexpr std::uint16_t kVoltage = 0x3000;
inline constexpr std::uint16_t kTemperature = 0x4000;
inline constexpr std::uint16_t kCommunication = 0x8100;
inline constexpr std::uint16_t kCanOverrun = 0x8110;
inline constexpr std::uint16_t kCanErrorPassive = 0x8120;
inline constexpr std::uint16_t kHeartbeatError = 0x8130;    ///< life guard / heartbeat error
inline constexpr std::uint16_t kRecoveredBusOff = 0x8140;
inline constexpr std::uint16_t kPdoLength = 0x8210;         ///< PDO not processed due to length error
inline constexpr std::uint16_t kPdoLengthExceeded = 0x8220; ///< PDO length exceeded
inline constexpr std::uint16_t kUnexpectedSyncLength = 0x8240;
inline constexpr std::uint16_t kRpdoTimeout = 0x8250;
inline constexpr std::uint16_t kSyncLoss = 0x8700;          ///< (CiA 402 style) sync controller error
inline constexpr std::uint16_t kPositionSensor = 0x7300;    ///< sensor / encoder error
inline constexpr std::uint16_t kDeviceSpecific = 0xFF00;
}  // namespace emcy_code

/// One EMCY message as on the wire.
struct EmcyMessage {
  NodeId node = 0;
  std::uint16_t error_code = 0;
  std::uint8_t error_register = 0;
  std::array<std::uint8_t, 5> manufacturer{};
  bool is_reset() const { return error_code == emcy_code::kErrorReset; }
};

/// Encodes an EMCY frame (0x080+node, 8 bytes). Throws CanopenError on an
/// invalid node ID.
can::CanFrame make_emcy_frame(const EmcyMessage& message);
/// Decodes a frame on 0x081..0x0FF with DLC 8; nullopt otherwise (also for
/// the SYNC 0x080). Never throws.
std::optional<EmcyMessage> decode_emcy(const can::CanFrame& frame) noexcept;

/// Device side. Keeps the set of active errors, the error register 0x1001
/// (OR of the active errors' bits, plus kGeneric while any is active) and
/// the history 0x1003 in the OD (which must contain them, see
/// add_communication_objects). Installs a write hook on 0x1003 (only 0 may
/// be written to sub 0; it clears the history).
class EmcyProducer {
 public:
  /// Throws CanopenError on an invalid node ID or if 0x1001/0x1003 are
  /// missing from `od`.
  EmcyProducer(ObjectDictionary& od, can::CanBus& bus, NodeId node_id);
  EmcyProducer(const EmcyProducer&) = delete;
  EmcyProducer& operator=(const EmcyProducer&) = delete;

  /// Raises `error_code` with register bits `register_bits`: records it in
  /// 0x1001 and 0x1003 and sends an EMCY (if enabled). An error already
  /// active is not sent again (returns false). Returns true if a frame was
  /// sent. Never throws; may run in the cycle.
  bool report(std::uint16_t error_code, std::uint8_t register_bits,
              std::array<std::uint8_t, 5> manufacturer = {});
  /// Clears one active error; when the last one clears, sends the error
  /// reset message (code 0x0000, register 0). Returns true if a frame was
  /// sent. Never throws.
  bool clear(std::uint16_t error_code);
  /// Clears all active errors and sends the error reset message (if any
  /// was active or `force`). Never throws.
  bool clear_all(bool force = false);

  /// Sending is enabled in Pre-operational and Operational (CiA 301); the
  /// owner switches it. While disabled, errors are still recorded.
  void set_enabled(bool enabled) { enabled_ = enabled; }
  bool enabled() const { return enabled_; }

  bool active(std::uint16_t error_code) const noexcept;
  const std::vector<std::uint16_t>& active_errors() const { return active_codes_; }
  std::uint8_t error_register() const noexcept;
  /// EMCY frames sent and failed, with the last failure's status.
  const can::SendCounters& send_counters() const noexcept { return send_counters_; }

  /// Forget active errors without sending (NMT reset). Never throws.
  void reset() noexcept;

 private:
  void update_register() noexcept;
  void push_history(std::uint32_t value) noexcept;
  bool send(std::uint16_t code, std::array<std::uint8_t, 5> manufacturer) noexcept;

  ObjectDictionary& od_;
  can::CanBus& bus_;
  NodeId node_id_;
  bool enabled_ = true;
  std::vector<std::uint16_t> active_codes_;
  std::vector<std::uint8_t> active_bits_;
  can::SendCounters send_counters_;
};

/// Master side: decodes EMCY frames of any node and hands them on.
class EmcyConsumer {
 public:
  using Callback = std::function<void(const EmcyMessage&, std::uint64_t now_us)>;
  void set_callback(Callback cb) { on_emcy_ = std::move(cb); }
  /// True for an EMCY frame (0x081..0x0FF). Malformed ones (DLC != 8) are
  /// consumed and counted in bad_frames(). Never throws.
  bool handle(const can::CanFrame& frame, std::uint64_t now_us = 0) noexcept;
  /// Last message per node (nullopt if none). Reset messages included.
  std::optional<EmcyMessage> last(NodeId node) const noexcept;
  std::uint32_t bad_frames() const { return bad_frames_; }

 private:
  Callback on_emcy_;
  std::array<std::optional<EmcyMessage>, 128> last_{};
  std::uint32_t bad_frames_ = 0;
};

}  // namespace hil::canopen
