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

// The run's end in the log: the law's events, the fault or the figures.
void report(const hil::controller::LoopResult& res, const hil::controller::ControllerProgramConfig& cfg) {
  for (const auto& e : res.events) spdlog::info("t = {:.3f} s: {}", e.t_s, e.c_str());
  if (!res.fault.empty()) {
    spdlog::error("{}; torque set to zero, drives disabled", res.fault);
    return;
  }
  const double T = cfg.pacing.period_s;
  spdlog::info("task done: {} cycles in {:.2f} s wall ({:.1f}x real time), {} overruns ({} with late feedback, "
               "at most {} in a row of the {} allowed)",
               res.cycles, res.wall_s, static_cast<double>(res.cycles) * T / res.wall_s, res.overruns,
               res.late_cycles, res.longest_late_run, cfg.pacing.max_late_cycles);
  if (cfg.pacing.realtime) std::printf("overruns %ld of %ld cycles\n", res.overruns, res.cycles);
}

std::string drive_list(const hil::cell::DeviceList& devices) {
  std::string s;
  for (const auto& d : devices.drives) s += (s.empty() ? "" : ", ") + std::to_string(d.node_id) + " (" + d.name + ")";
  return s;
}

int run(const Options& opt) {
  hil::controller::ControllerProgramConfig cfg;
  try {
    cfg = hil::controller::load_controller_config(opt.config_path);  // the law's own checks included
    if (!opt.pacing.empty()) cfg.pacing.realtime = opt.pacing == "realtime";
    if (opt.period_s > 0) cfg.pacing.period_s = opt.period_s;
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
    return 2;
  }
  const double task_duration_s = hil::controller::make_law(cfg)->task_duration_s();
  if (opt.check) {
    std::printf("controller: %s is valid (%s cell, %zu drives, task %.2f s, period %.4f s, %s pacing)\n",
                opt.config_path.c_str(), cfg.robot_model.c_str(), cfg.devices.list.drives.size(), task_duration_s,
                cfg.pacing.period_s, cfg.pacing.realtime ? "realtime" : "lockstep");
    return 0;
  }
  const double T = cfg.pacing.period_s;
  std::unique_ptr<hil::can::CanBus> bus;
  std::unique_ptr<hil::controller::ControlLoop> loop;
  std::unique_ptr<hil::controller::CycleLog> log;
  try {
    bus = hil::can::open_bus(opt.interface);
    loop = std::make_unique<hil::controller::ControlLoop>(*bus, cfg, opt.interface);
    log = std::make_unique<hil::controller::CycleLog>(opt.log_path, loop->log_layout());
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
    return 2;
  }

  // ---- bring-up (nothing is enabled before it succeeds) ------------------
  try {
    loop->bring_up();
  } catch (const std::exception& e) {
    spdlog::error("bring-up failed: {}", e.what());
    return 1;
  }
  spdlog::info("{}", loop->sensor_identity());
  spdlog::info("{} cell: drives {} in Operation enabled (CST), SYNC period {:.1f} ms, {} pacing", cfg.robot_model,
               drive_list(cfg.devices.list), T * 1e3, cfg.pacing.realtime ? "realtime" : "lockstep");

  // ---- cyclic operation ----------------------------------------------------
  const double task_s = loop->run_duration_s();
  double next_progress_s = 0.0;
  // The progress line shows the normal force where the law logs one.
  const auto layout = loop->log_layout();
  std::size_t f_n_index = layout.signals.size();
  for (std::size_t i = 0; i < layout.signals.size(); ++i)
    if (std::strcmp(layout.signals[i].name, "f_n_n") == 0) f_n_index = i;
  hil::controller::ControlLoop::CycleObserver progress;
  if (opt.progress)
    progress = [&](const hil::controller::CycleRecord& r, double task_t_s) {
      if (task_t_s < next_progress_s) return;
      if (f_n_index < r.signal_count)
        std::printf("progress t=%.2f/%.2f s phase=%s f_n=%.1f N\n", task_t_s, task_s, r.phase, r.signals[f_n_index]);
      else
        std::printf("progress t=%.2f/%.2f s phase=%s\n", task_t_s, task_s, r.phase);
      std::fflush(stdout);
      next_progress_s += 0.25;
    };
  const auto res = loop->run(g_stop, log.get(), progress);
  report(res, cfg);
  return hil::controller::exit_code(res);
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
