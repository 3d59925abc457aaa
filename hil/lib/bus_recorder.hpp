// Records every frame on an interface to a `candump -l` compatible log, on a
// background thread, from its own socket (it sees what every process sends)
// or its own endpoint of an in-process bus.
//
// The thread never waits for a frame: it drains what has arrived, then
// sleeps kPollPeriod, so a sender on the cycle's path never wakes it (a
// waiting receiver costs each frame a futex or socket wake-up and a context
// switch on the machine the cycle runs on; docs/performance.md, "A lockstep
// cycle"). The socket's receive buffer is raised to kSocketBufferBytes (the
// kernel caps it at net.core.rmem_max) to hold the frames of one sleep;
// frames the kernel still dropped are reported by stop() and dropped_frames().
#pragma once

#include <atomic>
#include <chrono>
#include <fstream>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "drivers/can/can_bus.hpp"

namespace hil::runner {

class BusRecorder {
 public:
  /// Opens `interface` and starts recording into `log_path`. Throws
  /// hil::can::CanBusError when the interface cannot be opened and
  /// std::runtime_error when the file cannot be written.
  BusRecorder(const std::string& interface, const std::string& log_path);
  /// Records from `bus` instead (e.g. an endpoint of an in-process
  /// LoopbackNetwork), naming it `interface` in the log. Throws
  /// std::runtime_error when the file cannot be written.
  BusRecorder(std::unique_ptr<hil::can::CanBus> bus, const std::string& interface, const std::string& log_path);
  ~BusRecorder();

  /// Stops recording after draining what the socket holds; idempotent.
  void stop();

  /// How long the thread sleeps after draining what had arrived.
  static constexpr std::chrono::milliseconds kPollPeriod{2};
  /// SO_RCVBUF asked for on a SocketCAN socket.
  static constexpr int kSocketBufferBytes = 4 << 20;

  std::size_t frame_count() const { return count_.load(); }
  /// Frames the socket's receive queue dropped (SO_RXQ_OVFL; 0 in process).
  std::size_t dropped_frames() const { return dropped_.load(); }
  std::size_t sync_count() const { return syncs_.load(); }
  std::size_t error_events() const { return errors_.load(); }
  /// CANopen boot-up messages seen (0x700 + node, one byte 0x00).
  std::size_t boot_ups() const { return boot_ups_.load(); }
  /// Copy of every recorded frame (after stop(), for the bus-load metric).
  std::vector<hil::can::CanFrame> frames() const;
  /// The recorded frames, moved out (after stop(); no copy of a long run's
  /// frames at its peak memory). frames() is empty afterwards.
  std::vector<hil::can::CanFrame> take_frames();

 private:
  void run();
  void record(const hil::can::BusEvent& event);

  std::string interface_;
  std::unique_ptr<hil::can::CanBus> bus_;
  std::ofstream log_;
  std::atomic<bool> stop_{false};
  std::atomic<std::size_t> count_{0}, syncs_{0}, errors_{0}, boot_ups_{0}, dropped_{0};
  mutable std::mutex mutex_;
  std::vector<hil::can::CanFrame> frames_;
  std::thread thread_;
};

}  // namespace hil::runner
