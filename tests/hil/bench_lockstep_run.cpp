// How many times faster than real time a lockstep run goes (issue 6), on
// tests/hil/short_following.toml (6.1 s task, surface following at 45 N):
//
//   BM_LockstepRunInProcess  the plant (PlantHost: ODE arm, contact, emulated
//       drives and F/T sensor) in one thread and the controller's master
//       stack (Cia402Group, FtSensorMaster, SurfaceFinishingController) in
//       another, every frame through the in-process LoopbackBus with the real
//       CANopen/ATI encoding. Runs anywhere (no kernel CAN).
//   BM_LockstepRunOverVcan   `hil run` of the same scenario: plant and
//       controller processes on vcan0 plus the runner's bus recorder, the
//       way a user runs it. Needs vcan0 (tools/vcan-vm -- build/bin/bench_lockstep_run);
//       reports an error naming that command where there is none.
//
// Counter x_real_time = simulated seconds / wall seconds of the cyclic part
// (bring-up excluded in process; the whole `hil run` over vcan).
#include <benchmark/benchmark.h>
#include <spdlog/spdlog.h>
#include <net/if.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>
#include <thread>

#include "control/surface_finishing_controller.hpp"
#include "drivers/ati/ft_sensor_master.hpp"
#include "drivers/can/loopback_bus.hpp"
#include "drivers/canopen/wall_clock.hpp"
#include "drivers/cia402/cia402_group.hpp"
#include "hil/controller/bus_setup.hpp"
#include "hil/controller/controller_config.hpp"
#include "hil/controller/sensor_frame.hpp"
#include "plant/plant_config.hpp"
#include "plant/plant_host.hpp"

namespace {

using Clock = std::chrono::steady_clock;
const std::string kScenario = std::string(HIL_SOURCE_DIR) + "/tests/hil/short_following.toml";

// The plant's loop as in plant/app/main.cpp.
void plant_loop(hil::plant::PlantHost& host, hil::can::CanBus& bus, const std::atomic<bool>& stop) {
  hil::canopen::WallClock clock;
  host.start(clock.now_us());
  while (!stop) {
    host.integrate_if_due(clock.now_us());
    const std::chrono::microseconds timeout(std::min<std::uint64_t>(1000, host.us_until_due(clock.now_us())));
    if (const auto rf = bus.receive_frame(timeout)) host.handle(rf->frame, clock.now_us());
    host.process(clock.now_us());
  }
}

void BM_LockstepRunInProcess(benchmark::State& state) {
  using hil::control::Vector2;
  double simulated_s = 0.0, wall_s = 0.0;
  for (auto _ : state) {
    const auto plant_cfg = hil::plant::load_plant_config(kScenario);
    auto cfg = hil::controller::load_controller_config(kScenario);
    cfg.pacing.realtime = false;
    auto net = hil::can::LoopbackNetwork::create("bench");
    auto plant_bus = net->endpoint();
    auto ctl_bus = net->endpoint();
    hil::plant::PlantHost host(*plant_bus, plant_cfg);
    std::atomic<bool> stop{false};
    std::thread plant([&] { plant_loop(host, *plant_bus, stop); });

    const auto setup = hil::controller::bus_setup(cfg);
    hil::ati::FtSensorMaster sensor(*ctl_bus, setup.sensor);
    hil::cia402::Cia402Group group(*ctl_bus, setup.drives, setup.group);
    group.set_frame_sink([&](const hil::can::ReceivedFrame& f) { sensor.handle(f.frame); });
    std::string error;
    try {
      group.start_heartbeat();
      sensor.start();
      group.bring_up();
    } catch (const std::exception& e) {
      error = std::string("bring-up failed: ") + e.what();
    }
    hil::control::SurfaceFinishingController law(cfg.control);
    const double T = cfg.pacing.period_s;
    const long tare = cfg.devices.tare_samples;
    const long cycles = tare + static_cast<long>(std::ceil(law.trajectory().total_duration_s() / T));
    sensor.tare_average(static_cast<int>(tare));
    const auto t0 = Clock::now();
    std::array<hil::cia402::DriveCommand, 2> command{};
    double f_n_sum = 0.0;  // the run must do the task: f_n regulated at 45 N
    long f_n_count = 0;
    for (long k = 0; k < cycles && error.empty(); ++k) {
      group.send_sync();
      sensor.request();
      std::optional<hil::ati::FtSample> sample;
      const auto st = group.wait_for_cycle(Clock::now() + std::chrono::milliseconds(500), [&] {
        if (!sample) sample = sensor.poll_result();
        return sample.has_value();
      });
      if (!st.complete || !sample || !sample->usable() || st.any_fault) {
        error = "cycle " + std::to_string(k) + ": feedback missing or a fault";
        break;
      }
      hil::control::Measurement m;
      m.period_s = T;
      m.t_s = k < tare ? 0.0 : static_cast<double>(k - tare) * T;
      m.q_rad = Vector2(group.state(0).position_rad, group.state(1).position_rad);
      m.qdot_rad_s = Vector2(group.state(0).velocity_rad_s, group.state(1).velocity_rad_s);
      const Vector2 f_world =
          hil::controller::wrench_to_world(sample->wrench, m.q_rad, cfg.devices.sensor_mount_angle_rad);
      m.f_n_n = law.constraint().n().dot(f_world);
      m.f_t_n = law.constraint().t().dot(f_world);
      const auto out = law.step(m);
      if (out.phase == hil::control::Phase::kConstrained && m.t_s > 3.5 && m.t_s < 4.8) {
        f_n_sum += m.f_n_n;
        ++f_n_count;
      }
      command[0].torque_nm = k < tare ? 0.0 : out.tau_nm[0];
      command[1].torque_nm = k < tare ? 0.0 : out.tau_nm[1];
      group.send_commands(command);
    }
    const double dt = std::chrono::duration<double>(Clock::now() - t0).count();
    group.shutdown();
    group.stop_heartbeat();
    stop = true;
    plant.join();
    if (error.empty() && !(f_n_count > 0 && std::abs(f_n_sum / f_n_count - cfg.control.constrained.f_nd_n) < 5.0))
      error = "the run did not regulate f_n near f_nd in the constrained phase";
    if (!error.empty()) {
      state.SkipWithError(error.c_str());
      break;
    }
    state.SetIterationTime(dt);
    simulated_s += static_cast<double>(cycles) * T;
    wall_s += dt;
  }
  if (wall_s > 0) state.counters["x_real_time"] = simulated_s / wall_s;
}
BENCHMARK(BM_LockstepRunInProcess)->UseManualTime()->Unit(benchmark::kSecond)->Iterations(3);

double json_number(const std::string& json, const std::string& key) {
  std::smatch m;
  if (!std::regex_search(json, m, std::regex("\"" + key + "\": (-?[0-9.eE+-]+)"))) return std::nan("");
  return std::stod(m[1]);
}

void BM_LockstepRunOverVcan(benchmark::State& state) {
  if (::if_nametoindex("vcan0") == 0) {
    state.SkipWithError("no vcan0 on this machine: run `tools/vcan-vm -- build/bin/bench_lockstep_run` "
                        "(or create it with tools/vcan-up)");
    return;
  }
  const std::string bin = std::string(HIL_BIN_DIR);
  char dir_template[] = "/tmp/bench_lockstep_XXXXXX";
  const char* dir = ::mkdtemp(dir_template);
  if (!dir) {
    state.SkipWithError("mkdtemp failed");
    return;
  }
  double simulated_s = 0.0, wall_s = 0.0;
  for (auto _ : state) {
    const std::string out = std::string(dir) + "/run";
    const std::string cmd = bin + "/hil run " + kScenario + " --can vcan0 --out " + out +
                            " --no-progress --no-report > " + dir + "/hil.log 2>&1";
    const int rc = std::system(cmd.c_str());
    if (rc != 0) {
      const std::string msg = "hil run failed (see " + std::string(dir) + "/hil.log)";
      state.SkipWithError(msg.c_str());
      break;
    }
    std::ifstream in(out + "/summary.json");
    std::stringstream ss;
    ss << in.rdbuf();
    const double sim = json_number(ss.str(), "sim_s"), wall = json_number(ss.str(), "wall_s");
    state.SetIterationTime(wall);
    simulated_s += sim;
    wall_s += wall;
  }
  if (wall_s > 0) state.counters["x_real_time"] = simulated_s / wall_s;
}
BENCHMARK(BM_LockstepRunOverVcan)->UseManualTime()->Unit(benchmark::kSecond)->Iterations(2);

}  // namespace

int main(int argc, char** argv) {
  spdlog::set_level(spdlog::level::warn);
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
