// SYNC (CiA 301, 7.2.5): producer (COB-ID 0x1005, default 0x080; DLC 0, or
// a 1-byte counter 1..overflow when 0x1019 > 1) and consumer, which also
// reports the loss of the SYNC stream (no SYNC within a timeout, normally
// N x 0x1006; none while 0x1006 = 0, as CANopenNode's CO_SYNC) and measures
// the time that passed between two SYNCs (SyncEvent::since_previous_us).
// Time is a parameter, never read from a clock.
#pragma once

#include <cstdint>
#include <functional>
#include <optional>

#include "drivers/can/can_bus.hpp"
#include "drivers/canopen/common.hpp"

namespace hil::canopen {

/// One received (or produced) SYNC.
struct SyncEvent {
  std::uint8_t counter = 0;  ///< 1..overflow, 0 if the SYNC has no counter
  std::uint64_t time_us = 0; ///< `now_us` given with the frame
  /// Consumer side: `time_us` minus that of the previous SYNC this consumer
  /// took, in the caller's time base [us]; 0 for the first SYNC after
  /// construction or reset(), and in the events a SyncProducer returns.
  std::uint64_t since_previous_us = 0;
};

/// Master side (or a SYNC-producing device).
class SyncProducer {
 public:
  /// `counter_overflow` as 0x1019: 0 or 1 sends DLC 0; 2..240 sends a
  /// counter running 1..overflow. Throws CanopenError on an overflow > 240
  /// or a COB-ID above 0x7FF.
  explicit SyncProducer(can::CanBus& bus, std::uint8_t counter_overflow = 0,
                        std::uint32_t cob_id = cob::kSync);

  /// Sends one SYNC now. Returns the event (counter) it sent, or nullopt if
  /// the send failed (counted in send_counters(); the counter does not
  /// advance). Never throws; may run in the cycle.
  std::optional<SyncEvent> send(std::uint64_t now_us = 0) noexcept;

  /// Optional own pacing: with a period set (us, 0 = off), process() sends
  /// when due. Never throws.
  void set_period_us(std::uint64_t period_us);
  std::optional<SyncEvent> process(std::uint64_t now_us) noexcept;

  std::uint8_t next_counter() const { return counter_; }
  /// SYNCs sent and failed, with the last failure's status.
  const can::SendCounters& send_counters() const noexcept { return send_counters_; }

 private:
  can::CanBus& bus_;
  std::uint8_t overflow_;
  std::uint32_t cob_id_;
  std::uint8_t counter_ = 1;
  std::uint64_t period_us_ = 0;
  std::optional<std::uint64_t> next_due_us_;
  can::SendCounters send_counters_;
};

/// Device side (or a master that watches the SYNC).
class SyncConsumer {
 public:
  using SyncCallback = std::function<void(const SyncEvent&)>;
  using LossCallback = std::function<void(std::uint64_t now_us, std::uint64_t last_sync_us)>;

  explicit SyncConsumer(std::uint32_t cob_id = cob::kSync) : cob_id_(cob_id) {}

  void set_cob_id(std::uint32_t cob_id) { cob_id_ = cob_id & 0x7FF; }
  std::uint32_t cob_id() const { return cob_id_; }

  /// Loss detection: a SYNC gap longer than `timeout_us` (0 = off) is
  /// reported once via the loss callback; monitoring starts at the first
  /// SYNC and restarts with the next SYNC after a loss.
  void set_loss_timeout_us(std::uint64_t timeout_us) { loss_timeout_us_ = timeout_us; }
  std::uint64_t loss_timeout_us() const { return loss_timeout_us_; }

  /// Processes a frame; true if it is a SYNC (ID = COB-ID, not RTR). DLC 0
  /// or 1 is a SYNC (the callback runs); any other DLC is consumed but not
  /// acted on (counted in bad_frames()). Never throws; may run in the cycle.
  bool handle(const can::CanFrame& frame, std::uint64_t now_us) noexcept;
  /// Checks for loss at `now_us`. Never throws.
  void process(std::uint64_t now_us) noexcept;

  void set_sync_callback(SyncCallback cb) { on_sync_ = std::move(cb); }
  void set_loss_callback(LossCallback cb) { on_loss_ = std::move(cb); }

  /// Forget the stream (e.g. after NMT reset): loss monitoring restarts at
  /// the next SYNC, whose since_previous_us is 0.
  void reset() noexcept;

  bool lost() const { return lost_; }
  std::uint64_t sync_count() const { return count_; }
  std::optional<SyncEvent> last() const { return last_; }
  std::uint32_t bad_frames() const { return bad_frames_; }

 private:
  std::uint32_t cob_id_;
  std::uint64_t loss_timeout_us_ = 0;
  std::optional<SyncEvent> last_;
  bool lost_ = false;
  std::uint64_t count_ = 0;
  std::uint32_t bad_frames_ = 0;
  SyncCallback on_sync_;
  LossCallback on_loss_;
};

}  // namespace hil::canopen
