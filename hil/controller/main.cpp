// build/bin/controller: Pagilla & Yu's three-phase surface-finishing control
// driving two CiA 402 drives (CST) and an ATI Net CAN OEM F/T sensor.
//
// The same binary drives the emulated cell (build/bin/plant) or a real bus.
// The cycle itself is hil/controller/control_loop.hpp (ControlLoop); this
// file is the command line, the signals and the messages.
#include <signal.h>

#include <atomic>
#include <cstdio>
#include <cstring>
#include <memory>

#include <CLI/CLI.hpp>
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include "control/surface_finishing_controller.hpp"
#include "drivers/can/bus_factory.hpp"
#include "hil/controller/control_loop.hpp"
#include "hil/controller/controller_config.hpp"
#include "hil/controller/cycle_log.hpp"

namespace {

std::atomic<bool> g_stop{false};
void on_signal(int) { g_stop = true; }

struct Options {
  std::string interface = "vcan0";
  std::string config_path;
  std::string log_path;
  std::string pacing;
  double period_s = 0.0;
  bool progress = false;
  bool check = false;
  std::string log_level = "info";
};

int run(const Options& opt) {
  hil::controller::ControllerProgramConfig cfg;
  try {
    cfg = hil::controller::load_controller_config(opt.config_path);
    if (!opt.pacing.empty()) cfg.pacing.realtime = opt.pacing == "realtime";
    if (opt.period_s > 0) cfg.pacing.period_s = opt.period_s;
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
    return 2;
  }
  // The law's own checks (gains, trajectory), before anything touches the
  // bus; the loop below builds the law it runs from the same configuration.
  double task_duration_s = 0.0;
  try {
    task_duration_s = hil::control::SurfaceFinishingController(cfg.control).trajectory().total_duration_s();
  } catch (const std::exception& e) {
    spdlog::error("{}: {}", opt.config_path, e.what());
    return 2;
  }
  if (opt.check) {
    std::printf("controller: %s is valid (task %.2f s, period %.4f s, %s pacing)\n",
                opt.config_path.c_str(), task_duration_s, cfg.pacing.period_s,
                cfg.pacing.realtime ? "realtime" : "lockstep");
    return 0;
  }
  const double T = cfg.pacing.period_s;
  std::unique_ptr<hil::can::CanBus> bus;
  try {
    bus = hil::can::open_bus(opt.interface);
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
    return 2;
  }
  std::unique_ptr<hil::controller::CycleLog> log;
  try {
    log = std::make_unique<hil::controller::CycleLog>(opt.log_path);
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
    return 2;
  }

  // ---- bring-up (nothing is enabled before it succeeds) ------------------
  hil::controller::ControlLoop loop(*bus, cfg, opt.interface);
  try {
    loop.bring_up();
  } catch (const std::exception& e) {
    spdlog::error("bring-up failed: {}", e.what());
    return 1;
  }
  const auto& info = loop.sensor_info();
  spdlog::info("F/T sensor base 0x{:02X}: serial '{}', firmware {}.{}.{}, calibration {}", cfg.devices.sensor_base,
               info.serial, info.firmware.major, info.firmware.minor, info.firmware.build, info.calibration_index);
  spdlog::info("drives {} and {} in Operation enabled (CST), SYNC period {:.1f} ms, {} pacing",
               cfg.devices.drive_node_ids[0], cfg.devices.drive_node_ids[1], T * 1e3,
               cfg.pacing.realtime ? "realtime" : "lockstep");

  // ---- cyclic operation ----------------------------------------------------
  const double task_s = loop.law().trajectory().total_duration_s() + cfg.pacing.extra_time_s;
  double next_progress_s = 0.0;
  hil::controller::ControlLoop::CycleObserver progress;
  if (opt.progress)
    progress = [&](const hil::controller::CycleRecord& r, double task_t_s) {
      if (task_t_s < next_progress_s) return;
      std::printf("progress t=%.2f/%.2f s phase=%s f_n=%.1f N\n", task_t_s, task_s, r.phase, r.f_n_n);
      std::fflush(stdout);
      next_progress_s += 0.25;
    };
  const auto res = loop.run(g_stop, log.get(), progress);
  if (!res.fault.empty()) {
    spdlog::error("{}; torque set to zero, drives disabled", res.fault);
    return res.exit_code;
  }
  spdlog::info("task done: {} cycles in {:.2f} s wall ({:.1f}x real time), {} overruns ({} with late feedback, "
               "at most {} in a row of the {} allowed)",
               res.cycles, res.wall_s, static_cast<double>(res.cycles) * T / res.wall_s, res.overruns,
               res.late_cycles, res.longest_late_run, cfg.pacing.max_late_cycles);
  if (cfg.pacing.realtime) std::printf("overruns %ld of %ld cycles\n", res.overruns, res.cycles);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Surface-finishing controller (Pagilla & Yu 2001): brings up two CiA 402 drives in "
               "cyclic synchronous torque mode and an ATI Net CAN OEM F/T sensor, then runs the "
               "three-phase task as the SYNC producer."};
  Options opt;
  app.add_option("--can", opt.interface, "CAN interface (vcan0, can0) or bus spec (see drivers/can/bus_factory.hpp)")
      ->capture_default_str();
  app.add_option("--config", opt.config_path, "Scenario file (TOML); the controller reads [trajectory] "
                 "[controller] [pacing] and the geometry/node IDs from [robot] [workpiece] [devices]")
      ->required()->check(CLI::ExistingFile);
  app.add_option("--log", opt.log_path, "Per-cycle CSV log (time, phase, q, desired, errors, f_n, f_t, "
                 "estimates, torques, timing)");
  app.add_option("--pacing", opt.pacing, "Override [pacing] mode: realtime (SYNC every period on the "
                 "monotonic clock) or lockstep (next SYNC as soon as the torques are out)")
      ->check(CLI::IsMember({"lockstep", "realtime"}));
  app.add_option("--period-s", opt.period_s, "Override [pacing] period_s, the control period [s]");
  app.add_flag("--progress", opt.progress, "Print 'progress t=... phase=...' lines on stdout (for hil run)");
  app.add_flag("--check", opt.check, "Only check the configuration and exit");
  app.add_option("--log-level", opt.log_level, "trace, debug, info, warn, error")->capture_default_str();
  CLI11_PARSE(app, argc, argv);
  // Logs on stderr; stdout carries only the --progress lines and results.
  spdlog::set_default_logger(spdlog::stderr_color_mt("controller"));
  spdlog::set_level(spdlog::level::from_str(opt.log_level));
  spdlog::set_pattern("[controller] %^%l%$ %v");
  struct sigaction sa {};
  sa.sa_handler = on_signal;
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
  return run(opt);
}
