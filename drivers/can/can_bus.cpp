#include "drivers/can/can_bus.hpp"

#include <algorithm>

#include "drivers/can/candump_format.hpp"

namespace hil::can {

bool CanFilter::matches(const CanFrame& f) const {
  bool pass = (f.id & mask) == (id & mask);
  if (match_frame_format) pass = pass && (f.extended == extended);
  return invert ? !pass : pass;
}

const char* to_string(BusErrorKind kind) {
  switch (kind) {
    case BusErrorKind::kBusOff: return "bus-off";
    case BusErrorKind::kErrorPassive: return "error-passive";
    case BusErrorKind::kErrorWarning: return "error-warning";
    case BusErrorKind::kControllerProblem: return "controller problem";
    case BusErrorKind::kProtocolViolation: return "protocol violation";
    case BusErrorKind::kTransceiverProblem: return "transceiver problem";
    case BusErrorKind::kNoAck: return "no ACK";
    case BusErrorKind::kLostArbitration: return "lost arbitration";
    case BusErrorKind::kBusError: return "bus error";
    case BusErrorKind::kRestarted: return "controller restarted";
    case BusErrorKind::kTxTimeout: return "TX timeout";
  }
  return "unknown";
}

void CanBus::send(const CanFrame& frame) {
  frame.validate();  // the detailed CanFrameError for a broken rule
  const std::error_code ec = try_send(frame);
  if (!ec) return;
  const std::string text = "cannot send " + to_compact(frame) + " on " + name() + ": " + ec.message();
  if (ec == SendErrc::kInvalidFrame) throw CanFrameError(text);
  throw CanBusError(text, ec);
}

std::optional<ReceivedFrame> CanBus::receive_frame(std::chrono::microseconds timeout,
                                                   BusErrorEvent* error) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  for (;;) {
    const auto now = std::chrono::steady_clock::now();
    const auto left = std::max(std::chrono::microseconds(0),
                               std::chrono::duration_cast<std::chrono::microseconds>(deadline - now));
    auto event = receive(left);
    if (!event) return std::nullopt;
    if (auto* frame = std::get_if<ReceivedFrame>(&*event)) return *frame;
    if (error) *error = std::get<BusErrorEvent>(*event);
    if (left.count() == 0) return std::nullopt;
  }
}

}  // namespace hil::can
