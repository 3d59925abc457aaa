#include "drivers/canopen/heartbeat.hpp"

namespace hil::canopen {

HeartbeatProducer::HeartbeatProducer(can::CanBus& bus, NodeId node_id, std::uint16_t period_ms)
    : bus_(bus), node_id_(node_id), period_ms_(period_ms) {
  validate_node_id(node_id, "heartbeat producer node ID");
}

void HeartbeatProducer::set_period_ms(std::uint16_t period_ms) {
  if (period_ms != period_ms_) next_due_us_.reset();
  period_ms_ = period_ms;
}

void HeartbeatProducer::start(std::uint64_t now_us) noexcept {
  next_due_us_ = now_us + std::uint64_t{period_ms_} * 1000;
}

bool HeartbeatProducer::send_now(std::uint64_t now_us, NmtState state) noexcept {
  next_due_us_ = now_us + std::uint64_t{period_ms_} * 1000;
  can::CanFrame frame;  // node ID checked (1..127) in the constructor
  frame.id = cob::heartbeat(node_id_);
  frame.length = 1;
  frame.data[0] = static_cast<std::uint8_t>(state);
  return !send_counters_.record(bus_.try_send(frame));
}

bool HeartbeatProducer::process(std::uint64_t now_us, NmtState state) noexcept {
  if (period_ms_ == 0) {
    next_due_us_.reset();
    return false;
  }
  if (next_due_us_ && now_us < *next_due_us_) return false;
  return send_now(now_us, state);
}

const char* to_string(HeartbeatEvent::Kind kind) noexcept {
  switch (kind) {
    case HeartbeatEvent::Kind::kStarted: return "heartbeat monitoring started";
    case HeartbeatEvent::Kind::kTimeout: return "heartbeat timeout";
    case HeartbeatEvent::Kind::kResumed: return "heartbeat resumed";
    case HeartbeatEvent::Kind::kStateChanged: return "NMT state changed";
    case HeartbeatEvent::Kind::kBootUp: return "boot-up";
  }
  return "?";
}

void HeartbeatConsumer::monitor(NodeId node, std::uint16_t timeout_ms) {
  validate_node_id(node, "monitored heartbeat node ID");
  Node& n = nodes_[node];
  n.timeout_ms = timeout_ms;
  n.active = false;
  n.timed_out = false;
}

void HeartbeatConsumer::configure(std::span<const std::uint32_t> entries) noexcept {
  for (Node& n : nodes_) {
    n.timeout_ms = 0;
    n.active = false;
    n.timed_out = false;
  }
  for (std::uint32_t e : entries) {
    const unsigned node = (e >> 16) & 0xFF;
    const std::uint16_t ms = static_cast<std::uint16_t>(e & 0xFFFF);
    if (node < kMinNodeId || node > kMaxNodeId || ms == 0) continue;
    nodes_[node].timeout_ms = ms;
  }
}

void HeartbeatConsumer::clear() noexcept {
  for (Node& n : nodes_) n = Node{};
  events_.clear();
}

void HeartbeatConsumer::emit(HeartbeatEvent e) {
  if (on_event_) {
    on_event_(e);
    return;
  }
  if (events_.size() >= 64) events_.erase(events_.begin());
  events_.push_back(e);
}

std::vector<HeartbeatEvent> HeartbeatConsumer::take_events() {
  std::vector<HeartbeatEvent> out;
  out.swap(events_);
  return out;
}

bool HeartbeatConsumer::handle(const can::CanFrame& frame, std::uint64_t now_us) noexcept {
  if (frame.extended || frame.rtr || frame.id <= cob::kHeartbeatBase ||
      frame.id > cob::kHeartbeatBase + kMaxNodeId) {
    return false;
  }
  const NodeId node = static_cast<NodeId>(frame.id - cob::kHeartbeatBase);
  if (frame.length != 1) {
    ++bad_frames_;
    return true;
  }
  const std::optional<NmtState> state = nmt_state_from_byte(frame.data[0]);
  if (!state) {
    ++bad_frames_;
    return true;
  }
  Node& n = nodes_[node];
  const std::optional<NmtState> previous = n.state;
  n.state = *state;
  // Kept: emit() runs the application's callback or grows the bounded event
  // list; neither may stop the receive loop (no send is wrapped here).
  try {
    if (*state == NmtState::kInitialising) {
      emit({HeartbeatEvent::Kind::kBootUp, node, *state, now_us});
    } else if (previous && *previous != *state) {
      emit({HeartbeatEvent::Kind::kStateChanged, node, *state, now_us});
    }
    if (n.timeout_ms != 0) {
      if (!n.active) {
        n.active = true;
        emit({HeartbeatEvent::Kind::kStarted, node, *state, now_us});
      } else if (n.timed_out) {
        emit({HeartbeatEvent::Kind::kResumed, node, *state, now_us});
      }
      n.timed_out = false;
      n.last_us = now_us;
    }
  } catch (...) {
  }
  return true;
}

void HeartbeatConsumer::process(std::uint64_t now_us) noexcept {
  for (unsigned id = kMinNodeId; id <= kMaxNodeId; ++id) {
    Node& n = nodes_[id];
    if (n.timeout_ms == 0 || !n.active || n.timed_out) continue;
    if (now_us > n.last_us + std::uint64_t{n.timeout_ms} * 1000) {
      n.timed_out = true;
      try {  // kept, as in handle(): emit() is the application's callback
        emit({HeartbeatEvent::Kind::kTimeout, static_cast<NodeId>(id),
              n.state.value_or(NmtState::kInitialising), now_us});
      } catch (...) {
      }
    }
  }
}

std::optional<NmtState> HeartbeatConsumer::state(NodeId node) const noexcept {
  if (node > kMaxNodeId) return std::nullopt;
  return nodes_[node].state;
}

bool HeartbeatConsumer::timed_out(NodeId node) const noexcept {
  return node <= kMaxNodeId && nodes_[node].timed_out;
}

bool HeartbeatConsumer::any_timed_out() const noexcept {
  for (const Node& n : nodes_) if (n.timed_out) return true;
  return false;
}

}  // namespace hil::canopen
