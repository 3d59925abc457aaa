// How many times faster than real time a lockstep run goes (issue 6), on
// tests/hil/short_following.toml (6.1 s task, surface following at 45 N):
//
//   BM_LockstepRunInProcess  the plant (PlantHost: ODE arm, contact, emulated
//       drives and F/T sensor) in one thread and the controller's master
//       stack (hil::controller::ControlLoop, the controller program's own
//       cycle) in another, every frame through the in-process LoopbackBus with the real
//       CANopen/ATI encoding. Runs anywhere (no kernel CAN).
//   BM_LockstepRunOverVcan   `hil run` of the same scenario: plant and
//       controller processes on vcan0 plus the runner's bus recorder, the
//       way a user runs it. Needs vcan0 (tools/vcan-vm -- build/bin/bench_lockstep_run);
//       reports an error naming that command where there is none.
//
// Counter x_real_time = simulated seconds / wall seconds of the cyclic part
// (bring-up excluded in process, tare and shut-down included; the whole
// `hil run` over vcan).
#include <benchmark/benchmark.h>
#include <spdlog/spdlog.h>
#include <net/if.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>
#include <thread>

#include "drivers/can/loopback_bus.hpp"
#include "drivers/process/child_process.hpp"
#include "hil/controller/control_loop.hpp"
#include "hil/controller/controller_config.hpp"
#include "plant/plant_config.hpp"
#include "plant/plant_host.hpp"
#include "plant/plant_loop.hpp"

namespace {

using Clock = std::chrono::steady_clock;
const std::string kScenario = std::string(HIL_SOURCE_DIR) + "/tests/hil/short_following.toml";

void BM_LockstepRunInProcess(benchmark::State& state) {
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
    std::thread plant([&] { hil::plant::serve_bus(host, *plant_bus, stop); });

    // The controller's own cycle (hil/controller/control_loop.hpp), no log.
    hil::controller::ControlLoop loop(*ctl_bus, cfg, "loopback");
    std::string error;
    try {
      loop.bring_up();
    } catch (const std::exception& e) {
      error = std::string("bring-up failed: ") + e.what();
    }
    double f_n_sum = 0.0;  // the run must do the task: f_n regulated at 45 N
    const auto layout = loop.log_layout();
    std::size_t f_n_index = 0;
    while (std::strcmp(layout.signals[f_n_index].name, "f_n_n") != 0) ++f_n_index;
    long f_n_count = 0;
    hil::controller::LoopResult res;
    if (error.empty()) {
      const std::atomic<bool> never{false};
      res = loop.run(never, nullptr, [&](const hil::controller::CycleRecord& r, double task_t_s) {
        if (std::strcmp(r.phase, "constrained") == 0 && task_t_s > 3.5 && task_t_s < 4.8) {
          f_n_sum += r.signals[f_n_index];
          ++f_n_count;
        }
      });
      if (!res.fault.empty()) error = res.fault;
    }
    const double dt = res.wall_s;
    const double T = cfg.pacing.period_s;
    const long cycles = res.cycles;
    stop = true;
    plant.join();
    if (error.empty() && !(f_n_count > 0 && std::abs(f_n_sum / f_n_count - cfg.pagilla.controller.constrained.f_nd_n) < 5.0))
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
    // No shell: the arguments go to the program as they are.
    const auto r = hil::process::run({bin + "/hil", "run", kScenario, "--can", "vcan0", "--out", out, "--no-progress",
                                      "--no-report"},
                                     std::chrono::minutes(15));
    std::ofstream(std::string(dir) + "/hil.log") << r.output;
    if (r.status != 0) {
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
