#include "drivers/can/fault_injecting_bus.hpp"

#include <linux/can.h>
#include <linux/can/error.h>

#include <algorithm>

#include "drivers/can/socketcan_bus.hpp"

namespace hil::can {
namespace {
constexpr std::uint32_t kSyncCobId = 0x080;  // CiA 301 SYNC

bool is_sync(const CanFrame& f) noexcept { return !f.extended && !f.rtr && f.id == kSyncCobId; }

// The error frame SocketCAN delivers for `kind` (linux/can/error.h), decoded
// by the same function SocketCanBus uses, so the event is the kernel's.
BusErrorEvent error_event(BusErrorKind kind, const std::string& interface) {
  std::array<std::uint8_t, 8> data{};
  std::uint32_t can_id = CAN_ERR_FLAG;
  switch (kind) {
    case BusErrorKind::kBusOff: can_id |= CAN_ERR_BUSOFF; break;
    case BusErrorKind::kRestarted: can_id |= CAN_ERR_RESTARTED; break;
    case BusErrorKind::kErrorWarning:
      can_id |= CAN_ERR_CRTL;
      data[1] = CAN_ERR_CRTL_TX_WARNING | CAN_ERR_CRTL_RX_WARNING;
      break;
    default:  // error-passive, and any other state asked for
      can_id |= CAN_ERR_CRTL;
      data[1] = CAN_ERR_CRTL_TX_PASSIVE | CAN_ERR_CRTL_RX_PASSIVE;
      break;
  }
  const auto now = std::chrono::system_clock::now().time_since_epoch();
  return decode_error_frame(can_id, data, std::chrono::duration_cast<std::chrono::nanoseconds>(now), interface);
}
}  // namespace

const char* to_string(FrameFaultAction action) {
  switch (action) {
    case FrameFaultAction::kDrop: return "drop";
    case FrameFaultAction::kDelay: return "delay";
    case FrameFaultAction::kCorrupt: return "corrupt";
    case FrameFaultAction::kRewrite: return "rewrite";
  }
  return "unknown";
}

std::uint64_t FaultPlan::advance_sync() {
  const std::uint64_t k = ++syncs_;
  if (k == mark_at_sync_)
    marked_wall_ns_ = std::chrono::duration_cast<std::chrono::nanoseconds>(
                          std::chrono::system_clock::now().time_since_epoch()).count();
  return k;
}

void FaultPlan::send_injected_due(std::uint64_t k) {
  std::lock_guard lock(inject_mutex_);
  while (next_injected_ < injected_frames.size() && injected_frames[next_injected_].at_sync <= k) {
    if (injector_ && !injector_->try_send(injected_frames[next_injected_].frame)) ++injected_sent_;
    ++next_injected_;
  }
}

const FrameFault* FaultPlan::active_fault(std::uint32_t cob_id, std::uint64_t sync) const noexcept {
  for (const auto& f : frame_faults)
    if (f.cob_id == cob_id && sync >= f.from_sync && sync < f.to_sync) return &f;
  return nullptr;
}

FaultInjectingBus::FaultInjectingBus(std::unique_ptr<CanBus> inner, std::shared_ptr<FaultPlan> plan,
                                     bool counts_syncs, bool receives_errors)
    : inner_(std::move(inner)), plan_(std::move(plan)), counts_syncs_(counts_syncs),
      receives_errors_(receives_errors) {}

void FaultInjectingBus::release_held() noexcept {
  std::lock_guard lock(mutex_);
  const std::uint64_t now = plan_->syncs();
  while (!held_.empty() && held_.front().release_sync <= now) {
    (void)inner_->try_send(held_.front().frame);  // lost like any frame the bus refused
    held_.pop_front();
  }
}

std::error_code FaultInjectingBus::try_send(const CanFrame& frame) noexcept {
  if (receives_errors_) {
    std::lock_guard lock(mutex_);
    if (bus_off_) return SendErrc::kQueueFull;  // nothing leaves a bus-off controller (until its restart is reported)
  }
  release_held();
  const bool sync = counts_syncs_ && is_sync(frame);
  // A SYNC falls in the window of its own count, which is advanced before
  // the SYNC leaves: the plant's thread may answer it before try_send returns.
  const std::uint64_t k = sync ? plan_->advance_sync() : plan_->syncs();
  const FrameFault* fault = frame.extended ? nullptr : plan_->active_fault(frame.id, k);
  std::error_code ec;
  if (!fault) {
    ec = inner_->try_send(frame);
  } else {
    ++faulted_;
    CanFrame changed = frame;
    switch (fault->action) {
      case FrameFaultAction::kDrop: break;
      case FrameFaultAction::kDelay: {
        std::lock_guard lock(mutex_);
        held_.push_back({k + fault->delay_syncs, frame});
        break;
      }
      case FrameFaultAction::kCorrupt:
        if (changed.length > 0) {
          changed.data[fault->corrupt_byte % changed.length] ^= fault->corrupt_mask;
          ec = inner_->try_send(changed);
        }
        break;
      case FrameFaultAction::kRewrite:
        if (fault->rewrite) fault->rewrite(changed);
        ec = inner_->try_send(changed);
        break;
    }
  }
  if (sync) plan_->send_injected_due(k);
  return ec;
}

std::optional<BusErrorEvent> FaultInjectingBus::due_error() {
  if (!receives_errors_) return std::nullopt;
  std::lock_guard lock(mutex_);
  if (bus_off_ && std::chrono::steady_clock::now() >= bus_off_until_) {
    bus_off_ = false;
    return error_event(BusErrorKind::kRestarted, inner_->name());
  }
  const auto& errors = plan_->injected_errors;
  if (next_error_ >= errors.size() || errors[next_error_].at_sync > plan_->syncs()) return std::nullopt;
  const InjectedError& e = errors[next_error_++];
  if (e.kind == BusErrorKind::kBusOff) {
    bus_off_ = true;
    bus_off_until_ = std::chrono::steady_clock::now() + e.bus_off_for;
  }
  return error_event(e.kind, inner_->name());
}

std::optional<BusEvent> FaultInjectingBus::receive(std::chrono::microseconds timeout) {
  release_held();
  if (auto e = due_error()) return BusEvent{*e};
  {
    std::lock_guard lock(mutex_);  // wake for the restart
    if (bus_off_)
      timeout = std::clamp(std::chrono::duration_cast<std::chrono::microseconds>(bus_off_until_ -
                                                                                 std::chrono::steady_clock::now()),
                           std::chrono::microseconds(0), timeout);
  }
  if (auto event = inner_->receive(timeout)) return event;
  if (auto e = due_error()) return BusEvent{*e};
  return std::nullopt;
}

}  // namespace hil::can
