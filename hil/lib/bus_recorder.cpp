#include "hil/lib/bus_recorder.hpp"

#include <sys/socket.h>

#include <spdlog/spdlog.h>

#include "drivers/can/bus_factory.hpp"
#include "drivers/can/candump_format.hpp"
#include "drivers/can/socketcan_bus.hpp"

namespace hil::runner {

BusRecorder::BusRecorder(const std::string& interface, const std::string& log_path)
    : BusRecorder(hil::can::open_bus(interface), interface, log_path) {}

BusRecorder::BusRecorder(std::unique_ptr<hil::can::CanBus> bus, const std::string& interface,
                         const std::string& log_path)
    : interface_(interface), bus_(std::move(bus)), log_(log_path) {
  if (!log_) throw std::runtime_error("cannot write bus log " + log_path);
  if (auto* socket = dynamic_cast<hil::can::SocketCanBus*>(bus_.get())) {
    const int bytes = kSocketBufferBytes;  // best effort: the kernel caps it at net.core.rmem_max
    (void)::setsockopt(socket->native_handle(), SOL_SOCKET, SO_RCVBUF, &bytes, sizeof bytes);
  }
  frames_.reserve(1 << 16);
  thread_ = std::thread([this] { run(); });
}

BusRecorder::~BusRecorder() { stop(); }

void BusRecorder::stop() {
  if (stop_.exchange(true)) return;
  if (thread_.joinable()) thread_.join();
  log_.flush();
  if (dropped_ > 0)
    spdlog::warn("bus recorder on {}: the socket dropped {} frames (receive queue full); bus.log and the bus "
                 "load miss them", interface_, dropped_.load());
}

std::vector<hil::can::CanFrame> BusRecorder::frames() const {
  std::lock_guard lock(mutex_);
  return frames_;
}

std::vector<hil::can::CanFrame> BusRecorder::take_frames() {
  std::lock_guard lock(mutex_);
  return std::move(frames_);
}

void BusRecorder::run() {
  using namespace std::chrono_literals;
  auto* socket = dynamic_cast<hil::can::SocketCanBus*>(bus_.get());
  for (;;) {
    const bool stopping = stop_.load();
    try {
      while (const auto event = bus_->receive(0us)) record(*event);
    } catch (const std::exception& e) {
      spdlog::error("bus recorder on {}: {}", interface_, e.what());
      return;
    }
    if (socket) dropped_ = socket->dropped_frames();
    if (stopping) return;  // drained
    std::this_thread::sleep_for(kPollPeriod);
  }
}

void BusRecorder::record(const hil::can::BusEvent& event) {
  if (const auto* rf = std::get_if<hil::can::ReceivedFrame>(&event)) {
    hil::can::LogEntry entry{static_cast<double>(rf->timestamp.count()) * 1e-9, interface_, rf->frame};
    log_ << hil::can::to_log_line(entry) << '\n';
    ++count_;
    const auto& f = rf->frame;
    if (!f.extended && f.id == 0x080) ++syncs_;
    if (!f.extended && f.id > 0x700 && f.id <= 0x77F && f.length == 1 && f.data[0] == 0x00) ++boot_ups_;
    std::lock_guard lock(mutex_);
    frames_.push_back(rf->frame);
  } else {
    const auto& err = std::get<hil::can::BusErrorEvent>(event);
    spdlog::warn("bus {} reports {}: {}", interface_, hil::can::to_string(err.kind), err.description);
    ++errors_;
  }
}

}  // namespace hil::runner
