// FaultInjectingBus: a CanBus that wraps another (an endpoint of the
// in-process bus) and, following a FaultPlan shared by every wrapped
// endpoint, drops, delays, corrupts or rewrites the frames of one COB-ID it
// sends, reports CAN error states (error-passive, bus-off) to its owner as
// SocketCAN reports them (CAN_ERR_FLAG frames decoded to BusErrorEvent), and
// lets a foreign node (the plan's injector endpoint) send frames: a drive's
// EMCY, a second master's NMT or SYNC. Used by `hil faults` (docs/safety.md,
// "Fault-injection campaigns").
//
// The plan's clock is the count of SYNC frames (COB-ID 0x080) sent through
// the wrapper made with `counts_syncs` (the master's endpoint): in lockstep
// pacing the plant's time is that count, so a fault window in SYNCs falls on
// the same plant time in every run (deterministic, replayable).
#pragma once

#include <atomic>
#include <chrono>
#include <cstdint>
#include <deque>
#include <functional>
#include <memory>
#include <mutex>
#include <vector>

#include "drivers/can/can_bus.hpp"

namespace hil::can {

/// What happens to the frames of one COB-ID inside a fault window.
enum class FrameFaultAction : std::uint8_t {
  kDrop,     ///< not sent (the sender is told it was)
  kDelay,    ///< held back and sent `delay_syncs` SYNCs later
  kCorrupt,  ///< data[corrupt_byte % length] ^= corrupt_mask (a frame of length 0 is dropped)
  kRewrite,  ///< `rewrite` changes the frame (e.g. a railed sensor sample)
};

const char* to_string(FrameFaultAction action);

/// One fault window on the frames of `cob_id` (standard IDs), in SYNCs of
/// the plan's clock: from the `from_sync`-th SYNC up to, not including, the
/// `to_sync`-th.
struct FrameFault {
  std::uint32_t cob_id = 0;
  FrameFaultAction action = FrameFaultAction::kDrop;
  std::uint64_t from_sync = 0;
  std::uint64_t to_sync = 0;
  std::uint64_t delay_syncs = 1;       ///< kDelay
  std::uint8_t corrupt_byte = 0;       ///< kCorrupt
  std::uint8_t corrupt_mask = 0x01;    ///< kCorrupt
  std::function<void(CanFrame&)> rewrite;  ///< kRewrite
};

/// A frame a foreign node sends right after the `at_sync`-th SYNC.
struct InjectedFrame {
  std::uint64_t at_sync = 0;
  CanFrame frame;
};

/// A CAN error state the owner's controller reports after the `at_sync`-th
/// SYNC. kBusOff: then every send fails with SendErrc::kQueueFull for
/// `bus_off_for` of wall time (a bus-off controller sends nothing; the
/// kernel's queue fills), after which a kRestarted event follows, as with
/// the kernel's restart-ms. (Wall time, as the kernel's: in lockstep the
/// plant's time stands still meanwhile, there being no SYNC.)
struct InjectedError {
  std::uint64_t at_sync = 0;
  BusErrorKind kind = BusErrorKind::kErrorPassive;
  std::chrono::microseconds bus_off_for{0};
};

/// The faults of one run, shared by the wrapped endpoints (thread-safe once
/// the run starts: the lists are read-only then).
class FaultPlan {
 public:
  std::vector<FrameFault> frame_faults;
  std::vector<InjectedFrame> injected_frames;  ///< sent through injector()
  std::vector<InjectedError> injected_errors;  ///< reported by the wrapper made with `receives_errors`

  /// SYNCs counted so far.
  std::uint64_t syncs() const noexcept { return syncs_.load(); }
  /// The foreign node's endpoint for injected_frames (none: they are not sent).
  void set_injector(std::unique_ptr<CanBus> injector) { injector_ = std::move(injector); }
  /// Frames injected so far (sent without error).
  std::uint64_t injected_sent() const noexcept { return injected_sent_.load(); }
  /// Keep the wall time at which the master sends its `k`-th SYNC (the
  /// fault's start; set before the run).
  void mark_sync(std::uint64_t k) noexcept { mark_at_sync_ = k; }
  /// That time, system_clock seconds since the epoch (bus.log's clock); 0
  /// until it was sent.
  double marked_sync_wall_s() const noexcept { return static_cast<double>(marked_wall_ns_.load()) * 1e-9; }

 private:
  friend class FaultInjectingBus;
  // Advances the SYNC count to k before SYNC k goes out (so that a device
  // answering it at once is judged in window k, not k - 1) and returns k.
  std::uint64_t advance_sync();
  // Sends the injected frames due at SYNC k (after SYNC k went out).
  void send_injected_due(std::uint64_t k);
  const FrameFault* active_fault(std::uint32_t cob_id, std::uint64_t sync) const noexcept;

  std::atomic<std::uint64_t> syncs_{0};
  std::atomic<std::uint64_t> injected_sent_{0};
  std::uint64_t mark_at_sync_ = 0;
  std::atomic<std::int64_t> marked_wall_ns_{0};
  std::size_t next_injected_ = 0;  // guarded by inject_mutex_
  std::mutex inject_mutex_;
  std::unique_ptr<CanBus> injector_;
};

class FaultInjectingBus final : public CanBus {
 public:
  /// `counts_syncs`: this endpoint's SYNCs are the plan's clock (one
  /// endpoint, the master's). `receives_errors`: the plan's error states
  /// are this endpoint's controller's.
  FaultInjectingBus(std::unique_ptr<CanBus> inner, std::shared_ptr<FaultPlan> plan, bool counts_syncs,
                    bool receives_errors);

  std::error_code try_send(const CanFrame& frame) noexcept override;
  std::optional<BusEvent> receive(std::chrono::microseconds timeout) override;
  void set_filters(std::span<const CanFilter> filters) override { inner_->set_filters(filters); }
  void accept_all() override { inner_->accept_all(); }
  std::string name() const override { return inner_->name(); }

  /// Frames of this endpoint the plan dropped, delayed, corrupted or rewrote.
  std::uint64_t faulted_frames() const noexcept { return faulted_.load(); }

 private:
  struct Held {
    std::uint64_t release_sync;
    CanFrame frame;
  };
  void release_held() noexcept;
  std::optional<BusErrorEvent> due_error();

  std::unique_ptr<CanBus> inner_;
  std::shared_ptr<FaultPlan> plan_;
  bool counts_syncs_, receives_errors_;
  std::mutex mutex_;  // guards held_, next_error_, bus_off_, bus_off_until_
  std::deque<Held> held_;
  std::size_t next_error_ = 0;
  bool bus_off_ = false;
  std::chrono::steady_clock::time_point bus_off_until_{};
  std::atomic<std::uint64_t> faulted_{0};
};

}  // namespace hil::can
