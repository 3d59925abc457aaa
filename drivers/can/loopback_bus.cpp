#include "drivers/can/loopback_bus.hpp"

#include <algorithm>

namespace hil::can {

std::shared_ptr<LoopbackNetwork> LoopbackNetwork::create(std::string name) {
  return std::shared_ptr<LoopbackNetwork>(new LoopbackNetwork(std::move(name)));
}

std::unique_ptr<LoopbackBus> LoopbackNetwork::endpoint(bool receive_own) {
  auto bus = std::unique_ptr<LoopbackBus>(new LoopbackBus(shared_from_this(), receive_own));
  attach(bus.get());
  return bus;
}

void LoopbackNetwork::attach(LoopbackBus* bus) {
  std::lock_guard lock(mutex_);
  endpoints_.push_back(bus);
}

void LoopbackNetwork::detach(LoopbackBus* bus) {
  std::lock_guard lock(mutex_);
  endpoints_.erase(std::remove(endpoints_.begin(), endpoints_.end(), bus), endpoints_.end());
}

void LoopbackNetwork::broadcast(const LoopbackBus* sender, const CanFrame& frame) {
  std::lock_guard lock(mutex_);
  if (history_limit_ > 0) {  // 0: no history (a long run's frames are recorded elsewhere)
    history_.push_back(frame);
    if (history_.size() > history_limit_) history_.pop_front();
  }
  const auto now = std::chrono::duration_cast<std::chrono::nanoseconds>(
      std::chrono::system_clock::now().time_since_epoch());
  for (auto* ep : endpoints_) {
    if (ep == sender && !ep->receive_own_) continue;
    ep->deliver(ReceivedFrame{frame, now}, !sender->in_burst_);
  }
}

void LoopbackNetwork::wake_due() {
  std::lock_guard lock(mutex_);
  for (auto* ep : endpoints_) ep->wake_if_due();
}

void LoopbackNetwork::inject_error(const BusErrorEvent& event) {
  std::lock_guard lock(mutex_);
  for (auto* ep : endpoints_) ep->deliver(event);
}

std::vector<CanFrame> LoopbackNetwork::history() const {
  std::lock_guard lock(mutex_);
  return {history_.begin(), history_.end()};
}

void LoopbackNetwork::set_history_limit(std::size_t frames) {
  std::lock_guard lock(mutex_);
  history_limit_ = frames;
  while (history_.size() > history_limit_) history_.pop_front();
}

LoopbackBus::LoopbackBus(std::shared_ptr<LoopbackNetwork> network, bool receive_own)
    : network_(std::move(network)), receive_own_(receive_own) {}

LoopbackBus::~LoopbackBus() { network_->detach(this); }

std::error_code LoopbackBus::try_send(const CanFrame& frame) noexcept {
  if (!frame.is_valid()) return SendErrc::kInvalidFrame;
  {
    std::lock_guard lock(mutex_);
    if (send_failure_) return send_failure_;
  }
  // broadcast() allocates only when an endpoint's queue or the history
  // grows; std::bad_alloc there ends the process (noexcept), as it would
  // anywhere else in the cycle.
  network_->broadcast(this, frame);
  if (in_burst_) burst_sent_ = true;
  return {};
}

void LoopbackBus::end_burst() noexcept {
  in_burst_ = false;
  if (!burst_sent_) return;
  burst_sent_ = false;
  network_->wake_due();
}

void LoopbackBus::wake_if_due() {
  std::lock_guard lock(mutex_);
  if (!wake_due_) return;
  wake_due_ = false;
  cv_.notify_one();
}

void LoopbackBus::fail_sends(std::error_code status) noexcept {
  std::lock_guard lock(mutex_);
  send_failure_ = status;
}

void LoopbackBus::deliver(const BusEvent& event, bool wake) {
  std::lock_guard lock(mutex_);
  if (const auto* rf = std::get_if<ReceivedFrame>(&event)) {
    if (!accept_all_ &&
        std::none_of(filters_.begin(), filters_.end(),
                     [&](const CanFilter& f) { return f.matches(rf->frame); }))
      return;
  }
  queue_.push_back(event);
  if (wake) cv_.notify_one();
  else wake_due_ = true;
}

std::optional<BusEvent> LoopbackBus::receive(std::chrono::microseconds timeout) {
  if (in_burst_) end_burst();
  std::unique_lock lock(mutex_);
  if (!cv_.wait_for(lock, timeout, [&] { return !queue_.empty(); })) return std::nullopt;
  BusEvent e = std::move(queue_.front());
  queue_.pop_front();
  return e;
}

void LoopbackBus::set_filters(std::span<const CanFilter> filters) {
  std::lock_guard lock(mutex_);
  filters_.assign(filters.begin(), filters.end());
  accept_all_ = false;
}

void LoopbackBus::accept_all() {
  std::lock_guard lock(mutex_);
  filters_.clear();
  accept_all_ = true;
}

std::string LoopbackBus::name() const { return "loopback:" + network_->name(); }

std::size_t LoopbackBus::pending() const {
  std::lock_guard lock(mutex_);
  return queue_.size();
}

}  // namespace hil::can
