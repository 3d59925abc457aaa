// Why a frame was not sent, as an std::error_code (category "can.send"), and
// the per-service tally of sends the cyclic code keeps instead of throwing or
// logging.
//
//   if (const std::error_code ec = bus.try_send(frame)) ...   // noexcept
//   counters_.record(bus.try_send(frame));                    // sent / failed / last_error
//
// CanBus::try_send returns a SendErrc code, or the errno of a failed write
// in std::system_category() for anything else. Each SendErrc maps to the
// portable std::errc condition (kQueueFull == std::errc::no_buffer_space,
// kInterfaceDown == std::errc::network_down, ...), so a caller can test
// either form.
#pragma once

#include <cstdint>
#include <system_error>

namespace hil::can {

enum class SendErrc : int {
  kQueueFull = 1,  ///< the transmit queue stayed full past the bounded wait (ENOBUFS/EAGAIN)
  kInterfaceDown,  ///< the interface is down (ENETDOWN)
  kInterfaceGone,  ///< the interface disappeared (ENODEV/ENXIO)
  kInvalidFrame,   ///< the frame breaks an ID/length rule, or is FD on a classic bus
  kClosed,         ///< the bus was closed or moved from
};

}  // namespace hil::can

template <>
struct std::is_error_code_enum<hil::can::SendErrc> : std::true_type {};

namespace hil::can {

/// The "can.send" category. message() names the failure; its
/// default_error_condition() is the matching std::errc. Never throws.
const std::error_category& send_category() noexcept;

/// std::error_code{e, send_category()} (found by ADL). Never throws.
std::error_code make_error_code(SendErrc e) noexcept;

/// Sends of one service (SYNC producer, a PDO engine, heartbeat, ...): how
/// many went out, how many failed and why the last one failed. Plain data,
/// read through the service's const accessor; cycle-safe.
struct SendCounters {
  std::uint64_t sent = 0;
  std::uint64_t failed = 0;
  std::error_code last_error;  ///< of the last failed send; {} if none failed

  /// Counts one send attempt with its result and returns `result`, so
  /// `return counters.record(bus.try_send(f));` reads naturally. Never throws.
  std::error_code record(std::error_code result) noexcept {
    if (result) {
      ++failed;
      last_error = result;
    } else {
      ++sent;
    }
    return result;
  }
};

}  // namespace hil::can
