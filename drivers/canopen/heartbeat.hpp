// Heartbeat (CiA 301, 7.2.8.3.2.2): producer on 0x700+id with one state
// byte; consumer of other nodes' heartbeats with per-node timeouts as in
// 0x1016 (entries node<<16 | ms). Monitoring of a node starts at the first
// heartbeat received from it; a timeout is reported once per loss as an
// event. Time enters as a parameter (`now_us`): the services never read a
// clock, so a simulated plant can drive them with its simulated time.
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <optional>
#include <span>
#include <vector>

#include "drivers/can/can_bus.hpp"
#include "drivers/canopen/common.hpp"
#include "drivers/canopen/nmt.hpp"

namespace hil::canopen {

/// Producer, used by devices (0x1017) and by the master (node 0x7F).
class HeartbeatProducer {
 public:
  /// Throws CanopenError on an invalid node ID.
  HeartbeatProducer(can::CanBus& bus, NodeId node_id, std::uint16_t period_ms = 0);

  /// 0 disables. Takes effect from the next process() call: the next
  /// heartbeat goes out at once, then every period.
  void set_period_ms(std::uint16_t period_ms);
  std::uint16_t period_ms() const { return period_ms_; }

  /// Sends a heartbeat with `state` when one is due at `now_us`. Returns
  /// true if one was sent. Never throws (a failed send counts in
  /// send_counters()); may run in the cycle.
  bool process(std::uint64_t now_us, NmtState state) noexcept;
  /// Arms the producer: the first heartbeat goes out one period after
  /// `now_us` (used after the boot-up message). Never throws.
  void start(std::uint64_t now_us) noexcept;
  /// Sends one heartbeat now and restarts the period. Returns false if the
  /// send failed (counted in send_counters()). Never throws.
  bool send_now(std::uint64_t now_us, NmtState state) noexcept;

  /// Heartbeats sent and failed, with the last failure's status.
  const can::SendCounters& send_counters() const noexcept { return send_counters_; }

 private:
  can::CanBus& bus_;
  NodeId node_id_;
  std::uint16_t period_ms_;
  std::optional<std::uint64_t> next_due_us_;
  can::SendCounters send_counters_;
};

/// What the consumer reports.
struct HeartbeatEvent {
  enum class Kind : std::uint8_t {
    kStarted,       ///< first heartbeat of a monitored node: monitoring begins
    kTimeout,       ///< no heartbeat within the consumer time (once per loss)
    kResumed,       ///< heartbeat again after a timeout
    kStateChanged,  ///< the reported NMT state changed
    kBootUp,        ///< boot-up message (state 0x00): the node (re)started
  };
  Kind kind;
  NodeId node;
  NmtState state;          ///< last state reported by the node
  std::uint64_t time_us;   ///< `now_us` of the handle/process call that saw it
};
const char* to_string(HeartbeatEvent::Kind kind) noexcept;

/// Consumer: monitors nodes; also tracks the state of unmonitored nodes.
class HeartbeatConsumer {
 public:
  using EventCallback = std::function<void(const HeartbeatEvent&)>;

  HeartbeatConsumer() = default;

  /// Monitors `node` with `timeout_ms` (0 removes monitoring). Throws
  /// CanopenError on an invalid node ID. Resets that node's monitoring (it
  /// restarts at the next heartbeat). Setup path.
  void monitor(NodeId node, std::uint16_t timeout_ms);
  /// Replaces the monitored set by 0x1016-style entries (node<<16 | ms;
  /// entries with node 0 or ms 0 are unused). Never throws (invalid node
  /// IDs are skipped).
  void configure(std::span<const std::uint32_t> entries) noexcept;
  /// Forgets every node.
  void clear() noexcept;

  /// Processes a frame; returns true for a heartbeat/boot-up frame
  /// (0x701..0x77F). A heartbeat with DLC != 1 or an unknown state byte is
  /// consumed but ignored (counted in bad_frames()). Never throws.
  bool handle(const can::CanFrame& frame, std::uint64_t now_us) noexcept;
  /// Checks timeouts at `now_us`. Never throws; may run in the cycle.
  void process(std::uint64_t now_us) noexcept;

  void set_event_callback(EventCallback cb) { on_event_ = std::move(cb); }
  /// Events since the last call, oldest first. Events are queued only while
  /// no callback is set (at most 64; older ones are dropped).
  std::vector<HeartbeatEvent> take_events();

  /// Last state heard from `node` (monitored or not), nullopt if never heard.
  std::optional<NmtState> state(NodeId node) const noexcept;
  /// True while a monitored node is in timeout.
  bool timed_out(NodeId node) const noexcept;
  /// True if some monitored node is in timeout.
  bool any_timed_out() const noexcept;
  std::uint32_t bad_frames() const { return bad_frames_; }

 private:
  struct Node {
    std::uint16_t timeout_ms = 0;   // 0: not monitored
    bool active = false;            // first heartbeat seen
    bool timed_out = false;
    std::uint64_t last_us = 0;
    std::optional<NmtState> state;
  };
  void emit(HeartbeatEvent e);
  std::array<Node, 128> nodes_{};
  std::vector<HeartbeatEvent> events_;
  EventCallback on_event_;
  std::uint32_t bad_frames_ = 0;
};

}  // namespace hil::canopen
