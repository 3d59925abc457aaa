#include "drivers/canopen/nmt.hpp"

namespace hil::canopen {

const char* to_string(NmtState state) noexcept {
  switch (state) {
    case NmtState::kInitialising: return "Initialising";
    case NmtState::kStopped: return "Stopped";
    case NmtState::kOperational: return "Operational";
    case NmtState::kPreOperational: return "Pre-operational";
  }
  return "unknown NMT state";
}

std::optional<NmtState> nmt_state_from_byte(std::uint8_t byte) noexcept {
  switch (byte & 0x7F) {
    case 0x00: return NmtState::kInitialising;
    case 0x04: return NmtState::kStopped;
    case 0x05: return NmtState::kOperational;
    case 0x7F: return NmtState::kPreOperational;
    default: return std::nullopt;
  }
}

const char* to_string(NmtCommand command) noexcept {
  switch (command) {
    case NmtCommand::kStart: return "start remote node";
    case NmtCommand::kStop: return "stop remote node";
    case NmtCommand::kEnterPreOperational: return "enter pre-operational";
    case NmtCommand::kResetNode: return "reset node";
    case NmtCommand::kResetCommunication: return "reset communication";
  }
  return "unknown NMT command";
}

NmtSlave::NmtSlave(can::CanBus& bus, NodeId node_id) : bus_(bus), node_id_(node_id) {
  validate_node_id(node_id, "NMT slave node ID");
}

void NmtSlave::enter(NmtState s) {
  const NmtState previous = state_;
  state_ = s;
  if (previous != s && on_state_) on_state_(previous, s);
}

bool NmtSlave::boot() {
  if (state_ != NmtState::kInitialising) enter(NmtState::kInitialising);
  can::CanFrame bootup;  // [0x00] on 0x700 + node ID (checked in the constructor)
  bootup.id = cob::heartbeat(node_id_);
  bootup.length = 1;
  const bool ok = !send_counters_.record(bus_.try_send(bootup));
  enter(NmtState::kPreOperational);
  return ok;
}

void NmtSlave::apply(NmtCommand command) {
  switch (command) {
    case NmtCommand::kStart: enter(NmtState::kOperational); break;
    case NmtCommand::kStop: enter(NmtState::kStopped); break;
    case NmtCommand::kEnterPreOperational: enter(NmtState::kPreOperational); break;
    case NmtCommand::kResetNode:
    case NmtCommand::kResetCommunication:
      enter(NmtState::kInitialising);
      if (on_reset_) {
        on_reset_(command == NmtCommand::kResetNode ? NmtReset::kNode : NmtReset::kCommunication);
      }
      boot();
      break;
  }
}

bool NmtSlave::handle(const can::CanFrame& frame) {
  if (frame.id != cob::kNmt || frame.extended || frame.rtr) return false;
  if (frame.length != 2) {
    ++bad_frames_;
    return true;
  }
  const std::uint8_t cs = frame.data[0];
  const std::uint8_t node = frame.data[1];
  if (node != 0 && node != node_id_) return false;
  switch (cs) {
    case 0x01: apply(NmtCommand::kStart); break;
    case 0x02: apply(NmtCommand::kStop); break;
    case 0x80: apply(NmtCommand::kEnterPreOperational); break;
    case 0x81: apply(NmtCommand::kResetNode); break;
    case 0x82: apply(NmtCommand::kResetCommunication); break;
    default: ++bad_frames_; break;
  }
  return true;
}

can::CanFrame make_nmt_frame(NmtCommand command, std::uint8_t node) {
  if (node > kMaxNodeId) {
    throw CanopenError("NMT command to node " + std::to_string(node) +
                       ": node must be 0 (all) or 1..127");
  }
  return can::CanFrame::classic(cob::kNmt, {static_cast<std::uint8_t>(command), node});
}

void NmtMaster::send(NmtCommand command, std::uint8_t node) {
  const can::CanFrame frame = make_nmt_frame(command, node);
  try {
    bus_.send(frame);
  } catch (const can::CanBusError& e) {
    send_counters_.record(e.code());
    throw;
  }
  send_counters_.record({});
}

std::error_code NmtMaster::try_send(NmtCommand command, std::uint8_t node) noexcept {
  if (node > kMaxNodeId) return send_counters_.record(can::SendErrc::kInvalidFrame);
  can::CanFrame frame;
  frame.id = cob::kNmt;
  frame.length = 2;
  frame.data[0] = static_cast<std::uint8_t>(command);
  frame.data[1] = node;
  return send_counters_.record(bus_.try_send(frame));
}

bool receive_boot_up(can::CanBus& bus, NodeId node, std::chrono::milliseconds timeout,
                     const std::function<void(const can::ReceivedFrame&)>& other_frames) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  const std::uint32_t boot_id = cob::heartbeat(node);
  for (auto now = std::chrono::steady_clock::now(); now < deadline; now = std::chrono::steady_clock::now()) {
    const auto rf = bus.receive_frame(std::chrono::duration_cast<std::chrono::microseconds>(deadline - now));
    if (!rf) continue;
    const can::CanFrame& f = rf->frame;
    if (f.id == boot_id && !f.rtr && f.length == 1 && f.data[0] == 0x00) return true;
    if (other_frames) other_frames(*rf);
  }
  return false;
}

}  // namespace hil::canopen
