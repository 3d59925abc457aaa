// Cia401ForceSensorPort against the emulated CiA 401 analogue input module
// (drivers/cia401/analog_input_module.hpp) on a loopback bus: bring-up, the
// TPDO1 of each SYNC through the configured scaling to N, the tare, the
// over range, and the factory's refusal of a cell without its scaling.
#include "hil/controller/cia401_force_sensor_port.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <thread>

#include "drivers/can/loopback_bus.hpp"
#include "drivers/canopen/common.hpp"
#include "drivers/canopen/wall_clock.hpp"
#include "drivers/cia401/analog_input_module.hpp"

namespace hil::controller {
namespace {

constexpr std::uint8_t kNode = 3;

// The module as a device: its own endpoint, frames as they come, timers
// every 0.2 ms, on the wall clock, in a thread.
struct ModuleBench {
  std::shared_ptr<can::LoopbackNetwork> net = can::LoopbackNetwork::create("cia401_port_test");
  std::unique_ptr<can::LoopbackBus> ctl_bus = net->endpoint();
  std::unique_ptr<can::LoopbackBus> module_bus = net->endpoint();
  hil::cia401::AnalogInputModule module{*module_bus, [] {
                                          hil::cia401::AnalogInputParameters p;
                                          p.node_id = kNode;
                                          return p;
                                        }()};
  canopen::WallClock clock;
  std::atomic<bool> stop{false};
  std::thread thread{[this] {
    module.start(clock.now_us());
    while (!stop) {
      if (auto f = module_bus->receive_frame(std::chrono::microseconds(200))) module.handle(f->frame, clock.now_us());
      module.process(clock.now_us());
    }
  }};
  ~ModuleBench() {
    stop = true;
    thread.join();
  }
};

hil::cia401::ForceScaling scaling() {
  hil::cia401::ForceScaling s;
  s.newton_per_count = {0.01, -0.02, 0.005};
  s.offset_counts = {10.0, -5.0, 0.0};
  return s;
}

// One cycle as CellHardware runs it: request, SYNC, frames to the port until
// it has the sample (or 1 s).
std::optional<ForceSample> cycle(ModuleBench& b, ForceSensorPort& port) {
  EXPECT_TRUE(port.request());
  b.ctl_bus->send(can::CanFrame::classic(canopen::cob::kSync, std::initializer_list<std::uint8_t>{}));
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(1);
  while (std::chrono::steady_clock::now() < deadline) {
    if (auto f = b.ctl_bus->receive_frame(std::chrono::milliseconds(5))) port.handle(f->frame);
    if (auto s = port.poll()) return s;
  }
  return std::nullopt;
}

std::unique_ptr<ForceSensorPort> make_port(ModuleBench& b) {
  hil::cell::ForceSensorSpec spec;
  spec.kind = hil::cell::ForceSensorKind::kCia401AnalogInput;
  spec.node_id = kNode;
  ForceSensorPortConfig c;
  c.cia401_scaling = scaling();
  return make_force_sensor_port(*b.ctl_bus, spec, c);
}

TEST(Cia401ForceSensorPort, BringsTheModuleUpAndScalesEachSyncsCountsToNewtons) {
  ModuleBench b;
  b.module.set_input_codes({0, 0, 0});
  auto port = make_port(b);
  port->start();
  // NMT start: the module goes Operational (its TPDO1 follows SYNC).
  const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(1);
  while (b.module.nmt_state() != canopen::NmtState::kOperational && std::chrono::steady_clock::now() < until)
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  ASSERT_EQ(b.module.nmt_state(), canopen::NmtState::kOperational);
  EXPECT_NE(port->identity().find("node 3"), std::string::npos) << port->identity();

  b.module.set_input_codes({510, -1005, 2000});
  const auto s = cycle(b, *port);
  ASSERT_TRUE(s);
  EXPECT_TRUE(s->usable);
  // F_i = k_i (code_i − o_i): 0.01·500, −0.02·(−1000), 0.005·2000.
  EXPECT_NEAR(s->force_S_n[0], 5.0, 1e-12);
  EXPECT_NEAR(s->force_S_n[1], 20.0, 1e-12);
  EXPECT_NEAR(s->force_S_n[2], 10.0, 1e-12);
  EXPECT_EQ(s->torque_S_nm, hil::control::Vector3::Zero());
  // Nothing before the next request: the sample was this cycle's.
  EXPECT_FALSE(port->poll());

  // Tare over two samples: their mean becomes the bias.
  port->tare(2);
  b.module.set_input_codes({110, -5, 0});  // (1, 0, 0) N
  ASSERT_TRUE(cycle(b, *port));
  b.module.set_input_codes({310, -5, 0});  // (3, 0, 0) N
  ASSERT_TRUE(cycle(b, *port));
  b.module.set_input_codes({510, 95, 400});  // (5, −2, 2) N raw
  const auto t = cycle(b, *port);
  ASSERT_TRUE(t);
  EXPECT_NEAR(t->force_S_n[0], 5.0 - 2.0, 1e-12);
  EXPECT_NEAR(t->force_S_n[1], -2.0, 1e-12);
  EXPECT_NEAR(t->force_S_n[2], 2.0, 1e-12);

  // A saturated converter (code 2047 = the upper rail): EMCY 0x3000, unusable.
  b.module.set_input_codes({2047, 0, 0});
  const auto o = cycle(b, *port);
  ASSERT_TRUE(o);
  EXPECT_FALSE(o->usable);
  EXPECT_NE(port->describe_last_sample().find("over range"), std::string::npos) << port->describe_last_sample();
  EXPECT_NE(port->describe_last_sample().find("0x01"), std::string::npos) << port->describe_last_sample();
}

TEST(Cia401ForceSensorPort, ALateSampleIsNotTakenForTheNextCyclesOne) {
  ModuleBench b;
  auto port = make_port(b);
  port->start();
  EXPECT_NE(port->describe().find("COB-ID 0x183"), std::string::npos) << port->describe();
  // Cycle k: the sample (1 N on x) comes after the deadline (declared missing).
  b.module.set_input_codes({110, -5, 0});
  ASSERT_TRUE(port->request());
  b.ctl_bus->send(can::CanFrame::classic(canopen::cob::kSync, std::initializer_list<std::uint8_t>{}));
  std::this_thread::sleep_for(std::chrono::milliseconds(50));  // the module has answered; not read yet
  port->missing();
  // Cycle k+1 (7 N on x): its frames follow the late one; the port takes its own.
  b.module.set_input_codes({710, -5, 0});
  const auto s = cycle(b, *port);
  ASSERT_TRUE(s);
  EXPECT_NEAR(s->force_S_n[0], 7.0, 1e-12);
}

TEST(Cia401ForceSensorPort, ACia401SensorWithoutItsScalingIsRefusedNamingTheKeys) {
  auto net = can::LoopbackNetwork::create("cia401_port_refuse");
  auto bus = net->endpoint();
  hil::cell::ForceSensorSpec spec;
  spec.kind = hil::cell::ForceSensorKind::kCia401AnalogInput;
  try {
    make_force_sensor_port(*bus, spec, {});
    FAIL() << "no error";
  } catch (const hil::cell::DeviceListError& e) {
    EXPECT_NE(std::string(e.what()).find("devices.sensor_n_per_count"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("devices.sensor_offset_counts"), std::string::npos) << e.what();
  }
  ForceSensorPortConfig zero;
  zero.cia401_scaling = hil::cia401::ForceScaling{};  // 0 N per count
  EXPECT_THROW(make_force_sensor_port(*bus, spec, zero), hil::cia401::ForceScalingError);
}

}  // namespace
}  // namespace hil::controller
