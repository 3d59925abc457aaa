// Test bench: one AnalogInputModule on a loopback bus and a master
// endpoint. pump() delivers frames to the module deterministically on the
// bench clock; RealtimeModule runs it in a thread on the wall clock for
// the blocking SDO bring-up of the master.
#pragma once

#include <atomic>
#include <chrono>
#include <memory>
#include <thread>
#include <vector>

#include "drivers/can/loopback_bus.hpp"
#include "drivers/canopen/wall_clock.hpp"
#include "drivers/cia401/analog_input_module.hpp"

namespace hil::cia401::testing {

struct AnalogBench {
  std::shared_ptr<can::LoopbackNetwork> net = can::LoopbackNetwork::create("cia401-test");
  std::unique_ptr<can::LoopbackBus> master_bus = net->endpoint();
  std::unique_ptr<can::LoopbackBus> module_bus = net->endpoint();
  std::unique_ptr<AnalogInputModule> module;
  std::uint64_t now_us = 1'000'000;

  explicit AnalogBench(AnalogInputParameters p = {}, AdcConfig adc = {})
      : module(std::make_unique<AnalogInputModule>(*module_bus, p, adc)) {}

  void pump() {
    while (auto f = module_bus->receive_frame(std::chrono::microseconds(0))) {
      module->handle(f->frame, now_us);
    }
    module->process(now_us);
  }
  std::vector<can::CanFrame> drain() {
    std::vector<can::CanFrame> out;
    while (auto f = master_bus->receive_frame(std::chrono::microseconds(0))) out.push_back(f->frame);
    return out;
  }
  void send(const can::CanFrame& f) { master_bus->send(f); }
  void nmt(std::uint8_t cs, std::uint8_t node) { send(can::CanFrame::classic(0x000, {cs, node})); }
  std::vector<can::CanFrame> sync(std::uint64_t period_us = 4000) {
    now_us += period_us;
    send(can::CanFrame::classic(0x080, std::initializer_list<std::uint8_t>{}));
    pump();
    return drain();
  }
};

/// Runs the bench's module as a real device (frames as they arrive,
/// process() every 0.2 ms, wall clock) for the lifetime of the object.
class RealtimeModule {
 public:
  explicit RealtimeModule(AnalogBench& bench) : bench_(bench) {
    bench_.module->start(clock_.now_us());
    thread_ = std::thread([this] { run(); });
  }
  ~RealtimeModule() {
    stop_ = true;
    thread_.join();
  }

 private:
  void run() {
    while (!stop_) {
      if (auto f = bench_.module_bus->receive_frame(std::chrono::microseconds(200))) {
        bench_.module->handle(f->frame, clock_.now_us());
      }
      bench_.module->process(clock_.now_us());
    }
  }
  AnalogBench& bench_;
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
inline std::int16_t i16_at(const can::CanFrame& f, std::size_t i) {
  return static_cast<std::int16_t>(f.data[i] | (f.data[i + 1] << 8));
}

}  // namespace hil::cia401::testing
