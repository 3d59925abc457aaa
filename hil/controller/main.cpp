// build/bin/controller: Pagilla & Yu's three-phase surface-finishing control
// driving two CiA 402 drives (CST) and an ATI Net CAN OEM F/T sensor.
//
// The same binary drives the emulated cell (build/bin/plant) or a real bus.
// The cycle itself is hil/controller/control_loop.hpp (ControlLoop), run by
// controller_session.hpp; this file is the command line and the signals.
#include <signal.h>

#include <atomic>
#include <cstdio>
#include <memory>

#include <CLI/CLI.hpp>
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include "drivers/cell/cell_bus.hpp"
#include "hil/controller/controller_config.hpp"
#include "hil/controller/controller_session.hpp"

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
  // bus; the session builds the law it runs from the same configuration.
  double task_duration_s = 0.0;
  try {
    task_duration_s = hil::controller::validate_controller_law(cfg);
  } catch (const std::exception& e) {
    spdlog::error("{}: {}", opt.config_path, e.what());
    return 2;
  }
  if (opt.check) {
    std::printf("controller: %s is valid (%s cell, %zu drives, task %.2f s, period %.4f s, %s pacing)\n",
                opt.config_path.c_str(), cfg.robot_model.c_str(), cfg.devices.list.drives.size(), task_duration_s,
                cfg.pacing.period_s, cfg.pacing.realtime ? "realtime" : "lockstep");
    return 0;
  }
  std::unique_ptr<hil::can::CanBus> bus;
  try {
    bus = hil::cell::open_cell_bus(opt.interface, cfg.devices.list.can_fd);
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
    return 2;
  }
  hil::controller::ControllerSessionOptions session{opt.interface, opt.log_path, {}, nullptr};
  if (opt.progress)
    session.on_progress = [](const std::string& line) {
      std::printf("progress %s\n", line.c_str());
      std::fflush(stdout);
    };
  const auto result = hil::controller::run_controller_session(*bus, cfg, session, g_stop);
  if (result.exit_status == 0 && cfg.pacing.realtime)
    std::printf("overruns %ld of %ld cycles\n", result.loop.overruns, result.loop.cycles);
  return result.exit_status;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Surface-finishing controller: brings up the devices of the scenario's cell (robot.model; "
               "the Pagilla & Yu cell: two CiA 402 drives in cyclic synchronous torque mode and an ATI Net CAN "
               "OEM F/T sensor) and runs the cell's law as the SYNC producer."};
  Options opt;
  app.add_option("--can", opt.interface, "CAN interface (vcan0, can0) or bus spec (see drivers/can/bus_factory.hpp)")
      ->capture_default_str();
  app.add_option("--config", opt.config_path, "Scenario file (TOML); the controller reads [trajectory] "
                 "[controller] [pacing] [control_model] (its own model of the cell), robot.model, the nominal "
                 "workpiece.surface_y_m and the device list of [devices] (docs/scenarios.md)")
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
