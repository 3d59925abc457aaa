// Device side: one CANopen node (CiA 301 slave) bundling an object
// dictionary with the SDO server, PDO engine, NMT slave, heartbeat
// producer and consumer, SYNC consumer and EMCY producer, on one CanBus.
//
// Use (an emulated drive in the plant):
//   ObjectDictionary od;  add_communication_objects(od, params);  od.add(...);
//   LocalNode node(bus, std::move(od), {.node_id = 1});
//   node.set_sync_callback([&](const SyncEvent& s) { /* sample into OD */ });
//   node.start(0);                                   // boot-up, Pre-operational
//   for each received frame: node.handle(frame, t_us);
//   periodically:            node.process(t_us);
//
// Order at SYNC k (docs/design/cycle.md), all inside handle(SYNC, t_k):
//   1. the synchronous RPDOs received after SYNC k-1 are written into the
//      OD (the device's write hooks / written callbacks see them);
//   2. the SYNC callback runs: the device applies the new command and
//      samples its inputs into the OD;
//   3. the synchronous TPDOs are sent (if auto_send_sync_tpdos; otherwise
//      the device calls send_sync_tpdos()), then event-driven TPDOs whose
//      data changed (e.g. the statusword) are sent, subject to inhibit time.
//
// Time: every `t_us` is the caller's time base in microseconds (simulated
// time in the plant: SYNC count x period; WallClock in real-time programs).
// Nothing here reads a clock, blocks, or throws after construction.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <string>

#include "drivers/can/can_bus.hpp"
#include "drivers/canopen/common.hpp"
#include "drivers/canopen/emcy.hpp"
#include "drivers/canopen/heartbeat.hpp"
#include "drivers/canopen/nmt.hpp"
#include "drivers/canopen/object_dictionary.hpp"
#include "drivers/canopen/pdo.hpp"
#include "drivers/canopen/sdo_server.hpp"
#include "drivers/canopen/sync.hpp"

namespace hil::canopen {

struct LocalNodeConfig {
  NodeId node_id = 1;
  /// SYNC loss: no SYNC within this many 0x1006 periods (0x1006 != 0) is
  /// reported (callback + EMCY 0x8700 if emcy_on_sync_loss). 0 = off.
  std::uint32_t sync_loss_periods = 3;
  /// Send the synchronous TPDOs automatically after the SYNC callback.
  bool auto_send_sync_tpdos = true;
  /// CiA 301 allows EMCY only in Pre-operational and Operational; set to
  /// also send them in Stopped (e.g. a drive reporting a fault reaction
  /// caused by NMT stop).
  bool emcy_in_stopped = false;
  /// Raise EMCY 0x8130 (heartbeat error, communication bit) on a consumer
  /// heartbeat timeout; cleared when the node is heard again.
  bool emcy_on_heartbeat_timeout = true;
  /// Raise EMCY 0x8700 on SYNC loss; cleared at the next SYNC.
  bool emcy_on_sync_loss = true;
  /// How the PDO engine sends its TPDOs and how long a mapping may be
  /// (classic CAN, or CAN FD: pdo_mapping.hpp). Use the format the OD's
  /// defaults were built for (CommunicationParameters::pdo_frames).
  PdoFrameFormat pdo_frames{};
};

/// Diagnostics counters.
struct LocalNodeStatistics {
  std::uint32_t frames_handled = 0;
  std::uint32_t frames_ignored = 0;  ///< not for this node
  std::uint32_t syncs = 0;
  std::uint32_t sync_losses = 0;
  std::uint32_t heartbeat_timeouts = 0;
};

class LocalNode {
 public:
  using SyncCallback = std::function<void(const SyncEvent&)>;
  using StateCallback = NmtSlave::StateCallback;
  using ResetCallback = NmtSlave::ResetCallback;
  using HeartbeatCallback = HeartbeatConsumer::EventCallback;
  using SyncLossCallback = SyncConsumer::LossCallback;

  /// Takes ownership of `od`, which must contain the communication objects
  /// (add_communication_objects) for `config.node_id`. Throws CanopenError /
  /// OdError on an invalid node ID or missing objects. Sends nothing.
  LocalNode(can::CanBus& bus, ObjectDictionary od, LocalNodeConfig config);
  LocalNode(const LocalNode&) = delete;
  LocalNode& operator=(const LocalNode&) = delete;

  /// Boot: sends the boot-up message, enters Pre-operational, starts the
  /// heartbeat producer (first heartbeat one period after `t_us`).
  void start(std::uint64_t t_us);

  /// Processes one received frame at time `t_us`. Returns true if the frame
  /// concerned this node (NMT, SYNC, its SDO request, its RPDOs, any
  /// heartbeat/boot-up message). Frames are ignored before start(); in
  /// Stopped only NMT and heartbeats are processed (CiA 301). A SYNC with a
  /// DLC other than 0/1 raises EMCY 0x8240. Never throws. Not thread-safe:
  /// call handle/process from one thread.
  bool handle(const can::CanFrame& frame, std::uint64_t t_us);
  /// Timers: heartbeat producer, heartbeat consumer and SYNC-loss timeouts,
  /// SDO segment timeout, event-driven TPDOs (inhibit time, event timer).
  /// Call after the application updated OD values and periodically.
  /// Never throws.
  void process(std::uint64_t t_us) noexcept;

  /// Sends the synchronous TPDOs due now (only needed with
  /// auto_send_sync_tpdos = false; call it from the SYNC callback after
  /// sampling). Returns how many were sent. Never throws.
  unsigned send_sync_tpdos(std::uint64_t t_us);
  /// Requests TPDO k (1..4) at the next process() (event-driven PDOs).
  void request_tpdo(unsigned k) { pdo_.on_change(k); }

  void set_sync_callback(SyncCallback cb) { on_sync_ = std::move(cb); }
  void set_state_callback(StateCallback cb) { on_state_ = std::move(cb); }
  /// Runs on NMT reset node / communication after the OD defaults were
  /// restored, before the boot-up message (the device resets its state).
  void set_reset_callback(ResetCallback cb) { on_reset_ = std::move(cb); }
  void set_heartbeat_callback(HeartbeatCallback cb) { on_heartbeat_ = std::move(cb); }
  void set_sync_loss_callback(SyncLossCallback cb) { on_sync_loss_ = std::move(cb); }

  NmtState state() const { return nmt_.state(); }
  NodeId node_id() const { return config_.node_id; }
  const LocalNodeConfig& config() const { return config_; }
  const LocalNodeStatistics& statistics() const { return stats_; }

  ObjectDictionary& od() { return *od_; }
  const ObjectDictionary& od() const { return *od_; }
  EmcyProducer& emcy() { return *emcy_; }
  PdoEngine& pdo() { return pdo_; }
  SdoServer& sdo() { return sdo_; }
  NmtSlave& nmt() { return nmt_; }
  HeartbeatConsumer& heartbeat_consumer() { return hb_consumer_; }
  HeartbeatProducer& heartbeat_producer() { return hb_producer_; }
  SyncConsumer& sync_consumer() { return sync_; }

 private:
  void on_nmt_state(NmtState previous, NmtState current);
  void on_nmt_reset(NmtReset kind);
  void reload_communication();
  void update_emcy_enabled();

  can::CanBus& bus_;
  LocalNodeConfig config_;
  std::unique_ptr<ObjectDictionary> od_;  // stable address for the services' hooks
  std::unique_ptr<EmcyProducer> emcy_;
  SdoServer sdo_;
  PdoEngine pdo_;
  NmtSlave nmt_;
  HeartbeatProducer hb_producer_;
  HeartbeatConsumer hb_consumer_;
  SyncConsumer sync_;
  std::uint64_t last_t_us_ = 0;
  LocalNodeStatistics stats_;
  SyncCallback on_sync_;
  StateCallback on_state_;
  ResetCallback on_reset_;
  HeartbeatCallback on_heartbeat_;
  SyncLossCallback on_sync_loss_;
};

}  // namespace hil::canopen
