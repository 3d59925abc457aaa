// Network management (CiA 301, 7.2.8.3): commands on COB-ID 0x000 as
// [command specifier, node ID] (node 0 = all nodes), the device-side state
// machine with its boot-up message, and the master's command sender.
#pragma once

#include <chrono>
#include <cstdint>
#include <functional>
#include <optional>

#include "drivers/can/can_bus.hpp"
#include "drivers/canopen/common.hpp"

namespace hil::canopen {

/// NMT states, numbered as in the heartbeat message.
enum class NmtState : std::uint8_t {
  kInitialising = 0x00,  ///< also the boot-up message
  kStopped = 0x04,
  kOperational = 0x05,
  kPreOperational = 0x7F,
};
const char* to_string(NmtState state) noexcept;
/// Decodes a heartbeat state byte (bit 7 = toggle of node guarding is
/// masked off); std::nullopt for values that are no state.
std::optional<NmtState> nmt_state_from_byte(std::uint8_t byte) noexcept;

/// NMT command specifiers.
enum class NmtCommand : std::uint8_t {
  kStart = 0x01,
  kStop = 0x02,
  kEnterPreOperational = 0x80,
  kResetNode = 0x81,
  kResetCommunication = 0x82,
};
const char* to_string(NmtCommand command) noexcept;

/// Which part of the node a reset concerns.
enum class NmtReset : std::uint8_t {
  kNode,           ///< whole OD to defaults, application reset, then boot-up
  kCommunication,  ///< 0x1000..0x1FFF to defaults, then boot-up
};

/// Device side: state machine for one node.
///
///   Initialising --boot()--> [boot-up 0x700+id, 0x00] --> Pre-operational
///   Pre-op/Op/Stopped --start--> Operational, --stop--> Stopped,
///   --enter pre-op--> Pre-operational, --reset node/comm--> reset callback,
///   boot-up, Pre-operational.
class NmtSlave {
 public:
  using StateCallback = std::function<void(NmtState previous, NmtState current)>;
  using ResetCallback = std::function<void(NmtReset kind)>;

  /// Throws CanopenError on an invalid node ID. Does not send anything.
  NmtSlave(can::CanBus& bus, NodeId node_id);

  /// Sends the boot-up message and enters Pre-operational. Returns false if
  /// the send failed (the state still changes; counted in send_counters()).
  /// Throws only what the state callback throws.
  bool boot();

  /// Processes an NMT command frame (ID 0x000). Returns true if it was an
  /// NMT frame (addressed to this node or to all); frames with DLC != 2,
  /// unknown command specifiers or other nodes' IDs are not acted on
  /// (returns true for a malformed 0x000 frame, counted in bad_frames()).
  /// Never throws; may run in the cycle.
  bool handle(const can::CanFrame& frame);

  /// Applies a command locally (as if received). Never throws.
  void apply(NmtCommand command);

  NmtState state() const { return state_; }
  NodeId node_id() const { return node_id_; }
  std::uint32_t bad_frames() const { return bad_frames_; }
  /// Boot-up messages sent and failed, with the last failure's status.
  const can::SendCounters& send_counters() const noexcept { return send_counters_; }

  /// Called on every state change (also Initialising -> Pre-operational).
  void set_state_callback(StateCallback cb) { on_state_ = std::move(cb); }
  /// Called on reset node / reset communication before the boot-up message,
  /// so the owner can restore OD defaults and reset its services.
  void set_reset_callback(ResetCallback cb) { on_reset_ = std::move(cb); }

 private:
  void enter(NmtState s);
  can::CanBus& bus_;
  NodeId node_id_;
  NmtState state_ = NmtState::kInitialising;
  std::uint32_t bad_frames_ = 0;
  can::SendCounters send_counters_;
  StateCallback on_state_;
  ResetCallback on_reset_;
};

/// Master side: sends NMT commands.
class NmtMaster {
 public:
  explicit NmtMaster(can::CanBus& bus) : bus_(bus) {}
  /// Sends [command, node] on 0x000; node 0 addresses all nodes. Throws
  /// CanopenError for node > 127 and CanBusError if the bus fails (setup
  /// path; counted in send_counters() too). In a cycle use try_send().
  void send(NmtCommand command, std::uint8_t node);

  /// The same without throwing: {} when sent, SendErrc::kInvalidFrame for
  /// node > 127, else the bus's send status. Counted in send_counters().
  /// Never throws; may run in the cycle (e.g. stopping the drives on a fault).
  std::error_code try_send(NmtCommand command, std::uint8_t node) noexcept;

  /// NMT commands sent and failed, with the last failure's status.
  const can::SendCounters& send_counters() const noexcept { return send_counters_; }

 private:
  can::CanBus& bus_;
  can::SendCounters send_counters_;
};

/// The NMT command frame [cs, node].
can::CanFrame make_nmt_frame(NmtCommand command, std::uint8_t node);

/// Receives from `bus` until the boot-up message of `node` (0x700 + node,
/// one byte 0x00) arrives or `timeout` passes; every other frame goes to
/// `other_frames` (may be empty). True if the boot-up came. Setup path
/// (blocks); throws what the bus throws.
bool receive_boot_up(can::CanBus& bus, NodeId node, std::chrono::milliseconds timeout,
                     const std::function<void(const can::ReceivedFrame&)>& other_frames);

}  // namespace hil::canopen
