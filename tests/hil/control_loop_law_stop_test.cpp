// ControlLoop when the law reports LawStatus::kSaturationStop: the run ends
// as a fault naming the law's stop (not a hardware fault), the drives get
// zero torque and are disabled, exit code 1. A fake law (stop at its 10th
// step) drives the Pagilla plant over the loopback bus.
#include <gtest/gtest.h>
#include <spdlog/spdlog.h>

#include <atomic>
#include <thread>

#include "drivers/can/loopback_bus.hpp"
#include "hil/controller/control_loop.hpp"
#include "plant/plant_config.hpp"
#include "plant/plant_host.hpp"
#include "plant/plant_loop.hpp"

namespace hil::controller {
namespace {

using hil::control::CellCommand;
using hil::control::CellMeasurement;
using hil::control::LawSignal;
using hil::control::LawStatus;

const std::string kScenario = std::string(HIL_SOURCE_DIR) + "/tests/hil/short_following.toml";

// Holds small torques; from its `stop_at`-th step on: kSaturationStop with
// zero torque, as FivebarLaw does (sat_cycles logged).
class StoppingLaw final : public hil::control::CellLaw {
 public:
  explicit StoppingLaw(int stop_at) : stop_at_(stop_at) {}
  std::size_t joint_count() const noexcept override { return 2; }
  CellCommand step(const CellMeasurement&) noexcept override {
    CellCommand c;
    ++steps_;
    c.phase = "hold";
    c.signals[0] = steps_;
    if (steps_ >= stop_at_) {
      c.status = LawStatus::kSaturationStop;
      c.phase = "saturation_stop";
      return c;
    }
    c.torque_nm[0] = 0.5;
    c.torque_nm[1] = -0.2;
    return c;
  }
  std::span<const LawSignal> signals() const noexcept override { return kSignals; }
  double task_duration_s() const noexcept override { return 1.0; }
  std::string check_start(const CellMeasurement&) const override { return {}; }
  void reset() noexcept override { steps_ = 0; }

 private:
  static constexpr LawSignal kSignals[] = {{"sat_cycles", 6}};
  int stop_at_;
  int steps_ = 0;
};

TEST(ControlLoop, ALawsSaturationStopEndsTheRunAsAFaultWithTheDrivesDisabled) {
  spdlog::set_level(spdlog::level::warn);
  plant::PlantConfig plant_cfg = plant::load_plant_config(kScenario);
  auto net = can::LoopbackNetwork::create("control_loop_law_stop_test");
  auto plant_bus = net->endpoint();
  auto ctl_bus = net->endpoint();
  plant::PlantHost host{*plant_bus, plant_cfg};
  std::atomic<bool> plant_stop{false};
  std::thread plant_thread{[&] { plant::serve_bus(host, *plant_bus, plant_stop); }};

  auto cfg = load_controller_config(kScenario);
  cfg.pacing.realtime = false;
  cfg.devices.tare_samples = 0;  // the law's torques reach the drives from the first cycle
  ControlLoop loop(*ctl_bus, cfg, "loopback", std::make_unique<StoppingLaw>(10));
  loop.bring_up();
  std::vector<double> torque0;
  const std::atomic<bool> stop{false};
  const auto res = loop.run(stop, nullptr, [&](const CycleRecord& r, double) { torque0.push_back(r.torque_nm[0]); });
  plant_stop = true;
  plant_thread.join();

  EXPECT_EQ(res.outcome, LoopOutcome::kFault);
  EXPECT_EQ(exit_code(res), 1);
  EXPECT_EQ(res.law_status, LawStatus::kSaturationStop);
  EXPECT_EQ(res.cause.kind, HardwareFault::Kind::kNone);  // not the hardware's
  EXPECT_NE(res.fault.find("law stopped the task: sustained torque saturation (10 cycles at the limit); check the "
                           "balancer's lift"),
            std::string::npos)
      << res.fault;
  EXPECT_EQ(res.cycles, 10);  // the stop's cycle is logged, then the run ends
  ASSERT_EQ(torque0.size(), 10u);
  EXPECT_EQ(torque0[8], 0.5);
  EXPECT_EQ(torque0.back(), 0.0);  // zero torque in the stop's cycle
  EXPECT_TRUE(host.drives_stopped());
}

}  // namespace
}  // namespace hil::controller
