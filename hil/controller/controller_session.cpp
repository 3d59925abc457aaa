#include "hil/controller/controller_session.hpp"

#include <cstdio>
#include <memory>

#include <spdlog/spdlog.h>

#include "control/surface_finishing_controller.hpp"
#include "hil/controller/cycle_log.hpp"

namespace hil::controller {
namespace {

ControllerSessionResult failed(int status, std::string error) {
  ControllerSessionResult r;
  r.exit_status = status;
  r.error = std::move(error);
  return r;
}

void log_bring_up(spdlog::logger& log, const ControlLoop& loop, const ControllerProgramConfig& cfg) {
  const auto& info = loop.sensor_info();
  log.info("F/T sensor base 0x{:02X}: serial '{}', firmware {}.{}.{}, calibration {}", cfg.devices.sensor_base,
           info.serial, info.firmware.major, info.firmware.minor, info.firmware.build, info.calibration_index);
  log.info("drives {} and {} in Operation enabled (CST), SYNC period {:.1f} ms, {} pacing",
           cfg.devices.drive_node_ids[0], cfg.devices.drive_node_ids[1], cfg.pacing.period_s * 1e3,
           cfg.pacing.realtime ? "realtime" : "lockstep");
}

// The progress observer: one line every 0.25 s of task time.
ControlLoop::CycleObserver progress_observer(const ControllerSessionOptions& options, double task_s) {
  if (!options.on_progress) return {};
  return [&on_progress = options.on_progress, task_s, next_progress_s = 0.0](const CycleRecord& r,
                                                                              double task_t_s) mutable {
    if (task_t_s < next_progress_s) return;
    char line[160];
    std::snprintf(line, sizeof line, "t=%.2f/%.2f s phase=%s f_n=%.1f N", task_t_s, task_s, r.phase, r.f_n_n);
    on_progress(line);
    next_progress_s += 0.25;
  };
}

}  // namespace

double validate_controller_law(const ControllerProgramConfig& cfg) {
  return control::SurfaceFinishingController(cfg.control).trajectory().total_duration_s();
}

ControllerSessionResult run_controller_session(can::CanBus& bus, const ControllerProgramConfig& cfg,
                                               const ControllerSessionOptions& options,
                                               const std::atomic<bool>& stop) {
  spdlog::logger& log = options.log ? *options.log : *spdlog::default_logger_raw();
  std::unique_ptr<CycleLog> cycle_log;
  try {
    cycle_log = std::make_unique<CycleLog>(options.log_path);
  } catch (const std::exception& e) {
    log.error("{}", e.what());
    return failed(2, e.what());
  }
  // ---- bring-up (nothing is enabled before it succeeds) ------------------
  std::unique_ptr<ControlLoop> loop;
  try {
    loop = std::make_unique<ControlLoop>(bus, cfg, options.interface_name);
    loop->bring_up();
  } catch (const std::exception& e) {
    log.error("bring-up failed: {}", e.what());
    return failed(1, std::string("bring-up failed: ") + e.what());
  }
  log_bring_up(log, *loop, cfg);

  // ---- cyclic operation ----------------------------------------------------
  const double T = cfg.pacing.period_s;
  const double task_s = loop->law().trajectory().total_duration_s() + cfg.pacing.extra_time_s;
  ControllerSessionResult result;
  result.loop = loop->run(stop, cycle_log.get(), progress_observer(options, task_s));
  const auto& res = result.loop;
  result.exit_status = res.exit_code;
  if (!res.fault.empty()) {
    log.error("{}; torque set to zero, drives disabled", res.fault);
    result.error = res.fault;
    return result;
  }
  log.info("task done: {} cycles in {:.2f} s wall ({:.1f}x real time), {} overruns ({} with late feedback, "
           "at most {} in a row of the {} allowed)",
           res.cycles, res.wall_s, static_cast<double>(res.cycles) * T / res.wall_s, res.overruns,
           res.late_cycles, res.longest_late_run, cfg.pacing.max_late_cycles);
  return result;
}

}  // namespace hil::controller
