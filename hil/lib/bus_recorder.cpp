#include "hil/lib/bus_recorder.hpp"

#include <spdlog/spdlog.h>

#include "drivers/can/bus_factory.hpp"
#include "drivers/can/candump_format.hpp"

namespace hil::runner {

BusRecorder::BusRecorder(const std::string& interface, const std::string& log_path)
    : BusRecorder(hil::can::open_bus(interface), interface, log_path) {}

BusRecorder::BusRecorder(std::unique_ptr<hil::can::CanBus> bus, const std::string& interface,
                         const std::string& log_path)
    : interface_(interface), bus_(std::move(bus)), log_(log_path) {
  if (!log_) throw std::runtime_error("cannot write bus log " + log_path);
  frames_.reserve(1 << 16);
  thread_ = std::thread([this] { run(); });
}

BusRecorder::~BusRecorder() { stop(); }

void BusRecorder::stop() {
  if (stop_.exchange(true)) return;
  if (thread_.joinable()) thread_.join();
  log_.flush();
}

std::vector<hil::can::CanFrame> BusRecorder::frames() const {
  std::lock_guard lock(mutex_);
  return frames_;
}

void BusRecorder::run() {
  using namespace std::chrono_literals;
  for (;;) {
    const bool stopping = stop_.load();
    std::optional<hil::can::BusEvent> event;
    try {
      event = bus_->receive(stopping ? 0us : 50ms);
    } catch (const std::exception& e) {
      spdlog::error("bus recorder on {}: {}", interface_, e.what());
      return;
    }
    if (!event) {
      if (stopping) return;  // drained
      continue;
    }
    if (auto* rf = std::get_if<hil::can::ReceivedFrame>(&*event)) {
      hil::can::LogEntry entry{static_cast<double>(rf->timestamp.count()) * 1e-9, interface_,
                               rf->frame};
      log_ << hil::can::to_log_line(entry) << '\n';
      ++count_;
      const auto& f = rf->frame;
      if (!f.extended && f.id == 0x080) ++syncs_;
      if (!f.extended && f.id > 0x700 && f.id <= 0x77F && f.length == 1 && f.data[0] == 0x00) ++boot_ups_;
      std::lock_guard lock(mutex_);
      frames_.push_back(rf->frame);
    } else {
      const auto& err = std::get<hil::can::BusErrorEvent>(*event);
      spdlog::warn("bus {} reports {}: {}", interface_, hil::can::to_string(err.kind),
                   err.description);
      ++errors_;
    }
  }
}

}  // namespace hil::runner
