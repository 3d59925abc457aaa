#include "plant/plant_loop.hpp"

#include <algorithm>
#include <chrono>

#include "drivers/can/loopback_bus.hpp"
#include "drivers/canopen/wall_clock.hpp"

namespace hil::plant {

PhysicsTiming serve_bus(PlantHost& host, can::CanBus& bus, const std::atomic<bool>& stop,
                        const PlantLoopOptions& options) {
  canopen::WallClock clock;
  PhysicsTiming timing;
  auto* const loopback = dynamic_cast<can::LoopbackBus*>(&bus);  // in process: its sends in bursts
  host.start(clock.now_us());
  bool seen_operational = false;
  while (!stop.load(std::memory_order_relaxed)) {
    const auto t0 = std::chrono::steady_clock::now();
    if (host.integrate_if_due(clock.now_us())) {
      const double dt_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      timing.total_s += dt_s;
      if (timing.periods == 0) timing.first_s = dt_s;
      if (dt_s > timing.max_s) {
        timing.max_s = dt_s;
        timing.max_at_s = host.cell().time_s();
      }
      ++timing.periods;
    }
    if (options.master_lost && options.master_lost->load(std::memory_order_relaxed))
      host.advance_without_sync(clock.now_us());
    const std::chrono::microseconds timeout(std::min<std::uint64_t>(1000, host.us_until_due(clock.now_us())));
    can::BusErrorEvent error;
    const auto rf = bus.receive_frame(timeout, &error);
    {
      // The frames a SYNC or a READ_SG triggers wake the controller once.
      can::SendBurst burst(loopback);
      if (rf) host.handle(rf->frame, clock.now_us());
      host.process(clock.now_us());
    }
    if (!error.description.empty() && timing.bus_errors++ == 0) timing.first_bus_error = error.description;
    if (host.drive(0).nmt_state() == canopen::NmtState::kOperational) seen_operational = true;
    if (options.exit_on_nmt_stop && seen_operational && host.drives_stopped()) {
      timing.ended_on_nmt_stop = true;
      break;
    }
  }
  // What the master sent last (the disable, NMT stop) is applied, not lost,
  // then the last SYNC's period is integrated, as if the loop had run on.
  while (const auto rf = bus.receive_frame(std::chrono::microseconds(0))) host.handle(rf->frame, clock.now_us());
  const std::uint64_t stop_us = clock.now_us();
  host.process(stop_us);
  host.integrate_pending();
  // With the master lost, the periods due by the stop are integrated too,
  // where the physics is slower than real time: the truth then covers the
  // whole time the plant served (each period's torques follow from the
  // drives' fault times, already recorded, not from when it is integrated).
  if (options.master_lost && options.master_lost->load(std::memory_order_relaxed))
    while (host.advance_without_sync(stop_us)) {
    }
  return timing;
}

}  // namespace hil::plant
