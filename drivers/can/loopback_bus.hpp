// In-process virtual CAN bus: several endpoints on one LoopbackNetwork see
// each other's frames in send order, like nodes on one wire. Thread-safe, so
// a device emulator and a master can run in separate threads of one test.
#pragma once

#include <condition_variable>
#include <deque>
#include <memory>
#include <mutex>
#include <vector>

#include "drivers/can/can_bus.hpp"

namespace hil::can {

class LoopbackBus;

/// The shared "wire". Create one per test, then endpoints with endpoint().
class LoopbackNetwork : public std::enable_shared_from_this<LoopbackNetwork> {
 public:
  static std::shared_ptr<LoopbackNetwork> create(std::string name = "loopback");

  /// A new endpoint. Like a SocketCAN socket with default options, an
  /// endpoint does not receive its own frames unless `receive_own` is set.
  std::unique_ptr<LoopbackBus> endpoint(bool receive_own = false);

  /// Deliver an error event to every endpoint (tests of error handling).
  void inject_error(const BusErrorEvent& event);

  /// The frames sent on this network, in order (for assertions): the newest
  /// `history_limit()` of them, so long runs use bounded memory.
  std::vector<CanFrame> history() const;
  std::size_t history_limit() const { return history_limit_; }
  void set_history_limit(std::size_t frames);

  const std::string& name() const { return name_; }

 private:
  friend class LoopbackBus;
  explicit LoopbackNetwork(std::string name) : name_(std::move(name)) {}
  void attach(LoopbackBus* bus);
  void detach(LoopbackBus* bus);
  void broadcast(const LoopbackBus* sender, const CanFrame& frame);
  void wake_due();

  std::string name_;
  mutable std::mutex mutex_;
  std::vector<LoopbackBus*> endpoints_;
  std::deque<CanFrame> history_;
  std::size_t history_limit_ = 1 << 16;
};

class LoopbackBus final : public CanBus {
 public:
  ~LoopbackBus() override;
  /// Delivers the frame to every other endpoint (and to this one with
  /// receive_own). Returns SendErrc::kInvalidFrame for an invalid frame, or
  /// the failure set with fail_sends(); {} otherwise. Never throws.
  std::error_code try_send(const CanFrame& frame) noexcept override;
  std::optional<BusEvent> receive(std::chrono::microseconds timeout) override;
  void set_filters(std::span<const CanFilter> filters) override;
  void accept_all() override;
  std::string name() const override;

  /// Frames waiting to be received (tests).
  std::size_t pending() const;

  /// A burst of sends (the TPDOs a SYNC triggers, the sensor's two replies):
  /// between begin_burst() and end_burst() the frames are queued at the
  /// receivers at once, in order, but their receivers are woken once, by
  /// end_burst(), not once per frame (a woken receiver that preempts the
  /// sender per frame costs two context switches a frame on a loaded
  /// machine; docs/performance.md, "A lockstep cycle"). What a receiver gets
  /// and in what order does not change. A receive() on the endpoint ends
  /// its burst first, so no thread waits with wake-ups held back. One thread
  /// sends on an endpoint; bursts do not nest. Never throws.
  void begin_burst() noexcept { in_burst_ = true; }
  void end_burst() noexcept;

  /// Test double of a failing transmitter: while `status` is non-zero
  /// (e.g. SendErrc::kQueueFull, kInterfaceDown) every try_send of this
  /// endpoint returns it and sends nothing; {} restores normal sending.
  void fail_sends(std::error_code status) noexcept;

 private:
  friend class LoopbackNetwork;
  LoopbackBus(std::shared_ptr<LoopbackNetwork> network, bool receive_own);
  // Called with the network locked; `wake` false: only marks the wake-up due.
  void deliver(const BusEvent& event, bool wake = true);
  void wake_if_due();  // called with the network locked

  std::shared_ptr<LoopbackNetwork> network_;
  bool receive_own_;
  mutable std::mutex mutex_;
  std::condition_variable cv_;
  std::deque<BusEvent> queue_;
  std::vector<CanFilter> filters_;
  bool accept_all_ = true;
  std::error_code send_failure_;  // guarded by mutex_
  bool wake_due_ = false;         // guarded by mutex_: a frame came in a sender's burst
  bool in_burst_ = false;         // this endpoint's sending thread only
  bool burst_sent_ = false;       // this endpoint's sending thread only
};

/// begin_burst() / end_burst() of `bus` if it is a LoopbackBus (else
/// nothing), for the scope of this object.
class SendBurst {
 public:
  explicit SendBurst(LoopbackBus* bus) noexcept : bus_(bus) {
    if (bus_) bus_->begin_burst();
  }
  ~SendBurst() {
    if (bus_) bus_->end_burst();
  }
  SendBurst(const SendBurst&) = delete;
  SendBurst& operator=(const SendBurst&) = delete;

 private:
  LoopbackBus* bus_;
};

}  // namespace hil::can
