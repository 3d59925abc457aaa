#include "hil/controller/controller_session.hpp"

#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <memory>
#include <thread>

#include <spdlog/spdlog.h>

#include "drivers/cell/can_id_layout.hpp"
#include "hil/controller/cycle_log.hpp"

namespace hil::controller {
namespace {

ControllerSessionResult failed(int status, std::string error) {
  ControllerSessionResult r;
  r.exit_status = status;
  r.error = std::move(error);
  return r;
}

// What the cycle publishes for the progress thread: plain atomics, so the
// cycle never formats, prints or waits.
struct ProgressSnapshot {
  std::atomic<double> task_t_s{-1.0};
  std::atomic<const char*> phase{""};
  std::atomic<double> f_n_n{0.0};
  std::atomic<bool> has_f_n{false};
};

ControlLoop::CycleObserver publish_to(ProgressSnapshot& snap, const ControlLoop& loop) {
  const auto layout = loop.log_layout();
  std::size_t f_n_index = layout.signals.size();
  for (std::size_t i = 0; i < layout.signals.size(); ++i)
    if (std::strcmp(layout.signals[i].name, "f_n_n") == 0) f_n_index = i;
  return [&snap, f_n_index](const CycleRecord& r, double task_t_s) {
    snap.phase.store(r.phase, std::memory_order_relaxed);
    if (f_n_index < r.signal_count) {
      snap.f_n_n.store(r.signals[f_n_index], std::memory_order_relaxed);
      snap.has_f_n.store(true, std::memory_order_relaxed);
    }
    snap.task_t_s.store(task_t_s, std::memory_order_release);
  };
}

// Prints a progress line every 0.25 s until `done`.
void report_progress(const ProgressSnapshot& snap, const std::atomic<bool>& done, double task_s,
                     const std::function<void(const std::string&)>& on_progress) {
  double last_t_s = -1.0;
  while (!done.load()) {
    std::this_thread::sleep_for(std::chrono::milliseconds(250));
    const double t_s = snap.task_t_s.load(std::memory_order_acquire);
    if (t_s < 0.0 || t_s == last_t_s) continue;
    last_t_s = t_s;
    char line[160];
    if (snap.has_f_n.load())
      std::snprintf(line, sizeof line, "t=%.2f/%.2f s phase=%s f_n=%.1f N", t_s, task_s, snap.phase.load(),
                    snap.f_n_n.load());
    else
      std::snprintf(line, sizeof line, "t=%.2f/%.2f s phase=%s", t_s, task_s, snap.phase.load());
    on_progress(line);
  }
}

std::string drive_list(const hil::cell::DeviceList& devices) {
  std::string s;
  for (const auto& d : devices.drives) s += (s.empty() ? "" : ", ") + std::to_string(d.node_id) + " (" + d.name + ")";
  return s;
}

}  // namespace

double validate_controller_law(const ControllerProgramConfig& cfg) { return make_law(cfg)->task_duration_s(); }

void log_bring_up(spdlog::logger& log, const ControlLoop& loop, const ControllerProgramConfig& cfg) {
  log.info("{}", loop.sensor_identity());
  log.info("{} cell: drives {} in Operation enabled (CST), SYNC period {:.1f} ms, {} pacing", cfg.robot_model,
           drive_list(cfg.devices.list), cfg.pacing.period_s * 1e3, cfg.pacing.realtime ? "realtime" : "lockstep");
}

void log_result(spdlog::logger& log, const LoopResult& res, const ControllerProgramConfig& cfg) {
  for (const auto& e : res.events) log.info("t = {:.3f} s: {}", e.t_s, e.c_str());
  if (!res.fault.empty()) {
    log.error("{}; torque set to zero, drives disabled", res.fault);
    return;
  }
  log.info("task done: {} cycles in {:.2f} s wall ({:.1f}x real time), {} overruns ({} with late feedback, "
           "at most {} in a row of the {} allowed)",
           res.cycles, res.wall_s, static_cast<double>(res.cycles) * cfg.pacing.period_s / res.wall_s, res.overruns,
           res.late_cycles, res.longest_late_run, cfg.pacing.max_late_cycles);
}

ControllerSessionResult run_controller_session(can::CanBus& bus, const ControllerProgramConfig& cfg,
                                               const ControllerSessionOptions& options,
                                               const std::atomic<bool>& stop) {
  spdlog::logger& log = options.log ? *options.log : *spdlog::default_logger_raw();
  // ---- configure + bring-up (nothing is enabled before it succeeds) -----
  std::unique_ptr<ControlLoop> loop;
  std::unique_ptr<CycleLog> cycle_log;
  try {
    hil::cell::require_free_can_id_layout(cfg.devices.list);  // no shared CAN ID, before anything is sent
    loop = std::make_unique<ControlLoop>(bus, cfg, options.interface_name);
  } catch (const std::exception& e) {
    log.error("{}", e.what());
    return failed(2, e.what());
  }
  try {
    cycle_log = std::make_unique<CycleLog>(options.log_path, loop->log_layout());
  } catch (const std::exception& e) {
    log.error("{}", e.what());
    return failed(2, e.what());
  }
  try {
    loop->bring_up();
  } catch (const std::exception& e) {
    log.error("bring-up failed: {}", e.what());
    return failed(1, std::string("bring-up failed: ") + e.what());
  }
  log_bring_up(log, *loop, cfg);

  // ---- cyclic operation (progress printed from its own thread) ------------
  ProgressSnapshot snap;
  std::atomic<bool> done{false};
  std::thread progress;
  if (options.on_progress)
    progress = std::thread(report_progress, std::cref(snap), std::cref(done), loop->run_duration_s(),
                           std::cref(options.on_progress));
  ControllerSessionResult result;
  result.loop = loop->run(stop, cycle_log.get(), options.on_progress ? publish_to(snap, *loop) : ControlLoop::CycleObserver{});
  done = true;
  if (progress.joinable()) progress.join();
  result.exit_status = exit_code(result.loop);
  result.error = result.loop.fault;
  log_result(log, result.loop, cfg);
  return result;
}

}  // namespace hil::controller
