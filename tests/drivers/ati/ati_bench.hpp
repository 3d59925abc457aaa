// Test bench: one emulated board and one master on a loopback network, plus
// a third endpoint that plays SYNC producer / fake board. The cyclic part is
// pumped by hand (single thread, deterministic); start() runs the board in
// a helper thread because the master's start-up blocks.
#pragma once

#include <atomic>
#include <memory>
#include <thread>

#include "drivers/ati/ft_sensor_device.hpp"
#include "drivers/ati/ft_sensor_master.hpp"
#include "drivers/can/loopback_bus.hpp"

namespace hil::ati::test {

struct Bench {
  explicit Bench(FtSensorDeviceConfig dev_cfg = {}, FtSensorMasterConfig master_cfg = {},
                 GaugeModel model = GaugeModel::mini45_like())
      : net(can::LoopbackNetwork::create("ati-bench")),
        dev_bus(net->endpoint()),
        master_bus(net->endpoint()),
        other(net->endpoint()),
        device(*dev_bus, std::move(model), dev_cfg),
        master(*master_bus, master_cfg) {}

  /// Run the master's start-up against the board (board in a thread).
  const SensorInfo& start() {
    std::atomic<bool> stop{false};
    std::thread board([&] {
      while (!stop) device.poll(std::chrono::microseconds(1000));
    });
    struct Join {
      std::atomic<bool>& s;
      std::thread& t;
      ~Join() { s = true; t.join(); }
    } join{stop, board};
    return master.start();
  }

  /// Deliver everything queued: board handles its frames, then the master.
  void pump() {
    for (int round = 0; round < 4; ++round) {
      while (device.poll(std::chrono::microseconds(0))) {
      }
      while (auto rx = master_bus->receive_frame(std::chrono::microseconds(0))) master.handle(rx->frame);
    }
  }

  void sync() { other->send(can::CanFrame::classic(kSyncCobId, {})); }

  /// SYNC, request, pump; the result (if any).
  std::optional<FtSample> cycle() {
    sync();
    pump();
    master.request();
    pump();
    return master.poll_result();
  }

  std::shared_ptr<can::LoopbackNetwork> net;
  std::unique_ptr<can::LoopbackBus> dev_bus, master_bus, other;
  FtSensorDevice device;
  FtSensorMaster master;
};

inline Wrench make_wrench(double fx, double fy, double fz, double tx, double ty, double tz) {
  return Wrench{Eigen::Vector3d(fx, fy, fz), Eigen::Vector3d(tx, ty, tz)};
}

}  // namespace hil::ati::test
