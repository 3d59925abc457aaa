#include "drivers/canopen/sync.hpp"

namespace hil::canopen {

SyncProducer::SyncProducer(can::CanBus& bus, std::uint8_t counter_overflow, std::uint32_t cob_id)
    : bus_(bus), overflow_(counter_overflow), cob_id_(cob_id) {
  if (counter_overflow > 240) {
    throw CanopenError("SYNC counter overflow " + std::to_string(counter_overflow) +
                       " is invalid: use 0 (no counter) or 2..240");
  }
  if (cob_id > can::kMaxStandardId) {
    throw CanopenError("SYNC COB-ID " + std::to_string(cob_id) + " is not an 11-bit identifier");
  }
}

std::optional<SyncEvent> SyncProducer::send(std::uint64_t now_us) noexcept {
  SyncEvent e{0, now_us};
  can::CanFrame frame;  // COB-ID checked (11 bit) in the constructor
  frame.id = cob_id_;
  if (overflow_ > 1) {
    e.counter = counter_;
    frame.length = 1;
    frame.data[0] = counter_;
  }
  if (send_counters_.record(bus_.try_send(frame))) return std::nullopt;
  if (overflow_ > 1) counter_ = counter_ >= overflow_ ? 1 : static_cast<std::uint8_t>(counter_ + 1);
  return e;
}

void SyncProducer::set_period_us(std::uint64_t period_us) {
  period_us_ = period_us;
  next_due_us_.reset();
}

std::optional<SyncEvent> SyncProducer::process(std::uint64_t now_us) noexcept {
  if (period_us_ == 0) return std::nullopt;
  if (next_due_us_ && now_us < *next_due_us_) return std::nullopt;
  // Absolute schedule: the next SYNC is one period after the due time, not
  // after the (possibly late) call, so the rate does not drift.
  next_due_us_ = next_due_us_ ? *next_due_us_ + period_us_ : now_us + period_us_;
  if (*next_due_us_ <= now_us) next_due_us_ = now_us + period_us_;  // fell behind: resync
  return send(now_us);
}

bool SyncConsumer::handle(const can::CanFrame& frame, std::uint64_t now_us) noexcept {
  if (frame.id != cob_id_ || frame.extended || frame.rtr || frame.fd) return false;
  if (frame.length > 1) {
    ++bad_frames_;
    return true;
  }
  SyncEvent e{frame.length == 1 ? frame.data[0] : std::uint8_t{0}, now_us};
  if (last_ && now_us > last_->time_us) e.since_previous_us = now_us - last_->time_us;
  last_ = e;
  lost_ = false;
  ++count_;
  if (on_sync_) {
    // Kept: the callback is the application's; one that throws must not
    // stop the receive loop (no send is wrapped here).
    try {
      on_sync_(e);
    } catch (...) {
    }
  }
  return true;
}

void SyncConsumer::process(std::uint64_t now_us) noexcept {
  if (loss_timeout_us_ == 0 || !last_ || lost_) return;
  if (now_us > last_->time_us + loss_timeout_us_) {
    lost_ = true;
    if (on_loss_) {
      // Kept: as for the SYNC callback, the application's code is isolated.
      try {
        on_loss_(now_us, last_->time_us);
      } catch (...) {
      }
    }
  }
}

void SyncConsumer::reset() noexcept {
  last_.reset();
  lost_ = false;
}

}  // namespace hil::canopen
