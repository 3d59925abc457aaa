// Test bench: one or more Cia402Drive on a loopback bus and a raw "master"
// endpoint. Time is the test's simulated clock (`now_us`); frames reach a
// drive only when pump() is called, so tests are deterministic. For
// blocking SDO clients, PumpThread pumps the drives in the background.
#pragma once

#include <atomic>
#include <chrono>
#include <memory>
#include <thread>
#include <vector>

#include "drivers/can/loopback_bus.hpp"
#include "drivers/canopen/common.hpp"
#include "drivers/canopen/emcy.hpp"
#include "drivers/canopen/wall_clock.hpp"
#include "drivers/cia402/cia402_drive.hpp"

namespace hil::cia402::testing {

struct DriveBench {
  std::shared_ptr<can::LoopbackNetwork> net = can::LoopbackNetwork::create("cia402-test");
  std::unique_ptr<can::LoopbackBus> master_bus = net->endpoint();
  std::vector<std::unique_ptr<can::LoopbackBus>> drive_buses;
  std::vector<std::unique_ptr<Cia402Drive>> drives;
  std::atomic<std::uint64_t> now_us{1'000'000};

  Cia402Drive& add_drive(DriveParameters p = {}) {
    drive_buses.push_back(net->endpoint());
    drives.push_back(std::make_unique<Cia402Drive>(*drive_buses.back(), p));
    return *drives.back();
  }
  Cia402Drive& drive(std::size_t i = 0) { return *drives.at(i); }

  void start_all() {
    for (auto& d : drives) d->start(now_us);
  }
  /// Delivers every pending frame to the drives, then runs process().
  void pump() {
    for (std::size_t i = 0; i < drives.size(); ++i) {
      while (auto f = drive_buses[i]->receive_frame(std::chrono::microseconds(0))) {
        drives[i]->handle(f->frame, now_us);
      }
      drives[i]->process(now_us);
    }
  }
  /// Frames the drives sent since the last call.
  std::vector<can::CanFrame> drain() {
    std::vector<can::CanFrame> out;
    while (auto f = master_bus->receive_frame(std::chrono::microseconds(0))) out.push_back(f->frame);
    return out;
  }
  void advance_us(std::uint64_t dt) { now_us += dt; }

  // ---- raw master frames ----
  void send(const can::CanFrame& f) { master_bus->send(f); }
  void nmt(std::uint8_t cs, std::uint8_t node) { send(can::CanFrame::classic(0x000, {cs, node})); }
  void rpdo1(std::uint8_t node, std::uint16_t cw, std::int16_t torque_permille) {
    send(can::CanFrame::classic(0x200 + node, {std::uint8_t(cw), std::uint8_t(cw >> 8),
                                               std::uint8_t(torque_permille),
                                               std::uint8_t(std::uint16_t(torque_permille) >> 8)}));
  }
  void master_heartbeat(std::uint8_t state = 0x05) { send(can::CanFrame::classic(0x77F, {state})); }
  /// SYNC k: advance one period first, then send and pump.
  std::vector<can::CanFrame> sync(std::uint64_t period_us = 4000) {
    advance_us(period_us);
    send(can::CanFrame::classic(0x080, std::initializer_list<std::uint8_t>{}));
    pump();
    return drain();
  }
  /// One cycle as the controller does it: RPDO (applied at the next SYNC), SYNC.
  std::vector<can::CanFrame> cycle(std::uint8_t node, std::uint16_t cw, std::int16_t torque) {
    rpdo1(node, cw, torque);
    pump();
    return sync();
  }
};

/// Runs `drives` (pumping their buses with the bench clock) in a thread
/// for the lifetime of the object.
class PumpThread {
 public:
  explicit PumpThread(DriveBench& bench) : bench_(bench), thread_([this] { run(); }) {}
  ~PumpThread() {
    stop_ = true;
    thread_.join();
  }

 private:
  void run() {
    while (!stop_) {
      for (std::size_t i = 0; i < bench_.drives.size(); ++i) {
        if (auto f = bench_.drive_buses[i]->receive_frame(std::chrono::microseconds(200))) {
          bench_.drives[i]->handle(f->frame, bench_.now_us);
        }
      }
    }
  }
  DriveBench& bench_;
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

/// Runs every drive of the bench as a real device would: frames handled
/// as they arrive and process() at least every 0.5 ms, both on the wall
/// clock (canopen::WallClock). For master-side tests.
class RealtimeDrives {
 public:
  explicit RealtimeDrives(DriveBench& bench) : bench_(bench) {
    for (auto& d : bench_.drives) d->start(clock_.now_us());
    thread_ = std::thread([this] { run(); });
  }
  ~RealtimeDrives() {
    stop_ = true;
    thread_.join();
  }
  std::uint64_t now_us() const { return clock_.now_us(); }

 private:
  void run() {
    while (!stop_) {
      bool idle = true;
      for (std::size_t i = 0; i < bench_.drives.size(); ++i) {
        while (auto f = bench_.drive_buses[i]->receive_frame(std::chrono::microseconds(0))) {
          bench_.drives[i]->handle(f->frame, clock_.now_us());
          idle = false;
        }
        bench_.drives[i]->process(clock_.now_us());
      }
      if (idle) std::this_thread::sleep_for(std::chrono::microseconds(200));
    }
  }
  DriveBench& bench_;
  canopen::WallClock clock_;
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

inline const can::CanFrame* find_frame(const std::vector<can::CanFrame>& frames, std::uint32_t id) {
  for (const auto& f : frames) {
    if (f.id == id) return &f;
  }
  return nullptr;
}
inline std::uint16_t u16_at(const can::CanFrame& f, std::size_t i) {
  return canopen::get_le<std::uint16_t>(f.data.data() + i);
}
inline std::int16_t i16_at(const can::CanFrame& f, std::size_t i) {
  return canopen::get_le<std::int16_t>(f.data.data() + i);
}
inline std::int32_t i32_at(const can::CanFrame& f, std::size_t i) {
  return canopen::get_le<std::int32_t>(f.data.data() + i);
}

}  // namespace hil::cia402::testing
