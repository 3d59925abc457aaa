// The one interface every protocol stack in drivers/ talks to.
//
// Implementations: SocketCanBus (Linux CAN_RAW, real or virtual interface)
// and LoopbackBus (in-process, several endpoints on one virtual bus, for unit
// tests). Both deliver frames in send order, never busy-wait, and report
// controller errors as typed events instead of frames.
#pragma once

#include <array>
#include <chrono>
#include <cstdint>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <variant>

#include "drivers/can/can_frame.hpp"
#include "drivers/can/send_status.hpp"

namespace hil::can {

/// Failures of the bus itself (interface missing, socket error, transmit
/// queue stuck full). The message names the interface and how to fix it.
/// Code: Errc::kBus, or the can::SendErrc a failed send() reported.
class CanBusError : public Error {
 public:
  explicit CanBusError(const std::string& what, std::error_code code = Errc::kBus)
      : Error(code, what) {}
};

/// Acceptance filter with CAN_RAW_FILTER semantics: a frame passes when
/// (frame_id & mask) == (id & mask); `extended` and `match_frame_format`
/// restrict by ID format like CAN_EFF_FLAG in the mask; `invert` negates.
struct CanFilter {
  std::uint32_t id = 0;
  std::uint32_t mask = 0;
  bool extended = false;
  bool match_frame_format = false;
  bool invert = false;

  static CanFilter exact(std::uint32_t id, bool extended = false) {
    return {id, extended ? kMaxExtendedId : kMaxStandardId, extended, true, false};
  }
  bool matches(const CanFrame& f) const;
};

/// A frame as received, with the time it was received.
struct ReceivedFrame {
  CanFrame frame;
  /// Kernel receive timestamp (SO_TIMESTAMPNS, CLOCK_REALTIME) for
  /// SocketCAN, or the loopback's send time; wall-clock, never used by the
  /// plant's physics.
  std::chrono::nanoseconds timestamp{0};
};

enum class BusErrorKind {
  kBusOff,
  kErrorPassive,
  kErrorWarning,
  kControllerProblem,   ///< CAN_ERR_CRTL other than passive/warning
  kProtocolViolation,
  kTransceiverProblem,
  kNoAck,
  kLostArbitration,
  kBusError,
  kRestarted,
  kTxTimeout,
};

const char* to_string(BusErrorKind kind);

/// An error frame from the CAN controller (CAN_ERR_FLAG), decoded.
struct BusErrorEvent {
  BusErrorKind kind = BusErrorKind::kBusError;
  std::uint32_t raw_error_class = 0;        ///< can_id & CAN_ERR_MASK
  std::array<std::uint8_t, 8> raw_data{};   ///< error frame payload
  std::chrono::nanoseconds timestamp{0};
  std::string description;                  ///< human-readable summary
};

using BusEvent = std::variant<ReceivedFrame, BusErrorEvent>;

class CanBus {
 public:
  virtual ~CanBus() = default;

  /// Queue one frame for transmission; the form for the cycle. Returns {}
  /// when the frame was queued, else why not: SendErrc::kInvalidFrame (an
  /// invalid frame, or FD on a bus without FD), kQueueFull (the transmit
  /// queue stayed full past the bus's bounded wait), kInterfaceDown,
  /// kInterfaceGone, kClosed, or another errno in std::system_category().
  /// Never throws, never allocates; blocks at most the bounded wait.
  virtual std::error_code try_send(const CanFrame& frame) noexcept = 0;

  /// The throwing form, for setup paths: try_send(), then CanFrameError for
  /// an invalid frame and CanBusError (code() = the send status) for the
  /// rest, the message naming the interface and the frame. Implementations
  /// may override it with more specific messages.
  virtual void send(const CanFrame& frame);

  /// Wait up to `timeout` for the next frame or error event. Returns
  /// std::nullopt on timeout. A zero timeout polls. Throws CanBusError when
  /// the interface fails (e.g. went down).
  virtual std::optional<BusEvent> receive(std::chrono::microseconds timeout) = 0;

  /// Replace the receive filters (an empty list receives nothing; call
  /// accept_all() to receive everything again).
  virtual void set_filters(std::span<const CanFilter> filters) = 0;
  virtual void accept_all() = 0;

  /// Interface name ("vcan0", "loopback:name").
  virtual std::string name() const = 0;

  /// Convenience: receive the next *frame*, skipping error events (which are
  /// returned through `error` if given). std::nullopt on timeout.
  std::optional<ReceivedFrame> receive_frame(std::chrono::microseconds timeout,
                                             BusErrorEvent* error = nullptr);
};

}  // namespace hil::can
