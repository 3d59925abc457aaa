#include "hil/runner/loopback_run.hpp"

#include <atomic>
#include <memory>
#include <mutex>
#include <thread>

#include <spdlog/sinks/basic_file_sink.h>
#include <spdlog/spdlog.h>

#include "drivers/can/loopback_bus.hpp"
#include "hil/controller/controller_config.hpp"
#include "hil/controller/controller_session.hpp"
#include "hil/lib/bus_recorder.hpp"
#include "hil/runner/progress_display.hpp"
#include "plant/plant_config.hpp"
#include "plant/plant_session.hpp"

namespace hil::runner {
namespace fs = std::filesystem;
namespace {

std::shared_ptr<spdlog::logger> file_logger(const std::string& name, spdlog::sink_ptr sink) {
  auto log = std::make_shared<spdlog::logger>(name, std::move(sink));
  log->set_pattern("[%H:%M:%S.%e] [%n] [%l] %v");
  log->set_level(spdlog::default_logger_raw()->level());
  log->flush_on(spdlog::level::warn);
  return log;
}

// For the run, spdlog's default logger (what the libraries log) writes to
// the controller's log file; restored on destruction.
class DefaultLoggerSwap {
 public:
  explicit DefaultLoggerSwap(std::shared_ptr<spdlog::logger> replacement) : saved_(spdlog::default_logger()) {
    spdlog::set_default_logger(std::move(replacement));
  }
  ~DefaultLoggerSwap() { spdlog::set_default_logger(saved_); }
  spdlog::logger& runner() { return *saved_; }

 private:
  std::shared_ptr<spdlog::logger> saved_;
};

// The two stacks, their threads and the recorder; the destructor stops and
// joins whatever still runs (controller first, then the plant).
struct InProcessCell {
  std::shared_ptr<can::LoopbackNetwork> net = can::LoopbackNetwork::create(kLoopbackBusName);
  std::unique_ptr<BusRecorder> recorder;
  std::unique_ptr<can::CanBus> plant_bus = net->endpoint(), controller_bus = net->endpoint();
  std::atomic<bool> plant_stop{false}, controller_stop{false}, plant_done{false}, controller_done{false};
  plant::PlantSessionResult plant_result;
  controller::ControllerSessionResult controller_result;
  std::thread plant_thread, controller_thread;
  std::mutex progress_mutex;
  std::string progress;

  InProcessCell() { net->set_history_limit(0); }
  ~InProcessCell() {
    stop_controller();
    stop_plant();
  }
  void stop_controller() {
    controller_stop = true;
    if (controller_thread.joinable()) controller_thread.join();
  }
  void stop_plant() {
    plant_stop = true;
    if (plant_thread.joinable()) plant_thread.join();
  }
  std::string latest_progress() {
    std::lock_guard lock(progress_mutex);
    return progress;
  }
};

void start_plant(InProcessCell& cell, const std::string& config, const fs::path& out, spdlog::logger* log) {
  cell.plant_thread = std::thread([&cell, config, out, log] {
    plant::PlantSessionOptions options{(out / "truth.csv").string(), (out / "profile.csv").string(), 1, false, log};
    try {
      const plant::PlantConfig plant_config = plant::load_plant_config(config);  // the plant's own copy
      cell.plant_result = plant::run_plant_session(*cell.plant_bus, plant_config, options, cell.plant_stop);
    } catch (const std::exception& e) {
      cell.plant_result.exit_status = 2;
      cell.plant_result.error = e.what();
    }
    cell.plant_done = true;
  });
}

void start_controller(InProcessCell& cell, const std::string& config, const fs::path& out, spdlog::logger* log) {
  cell.controller_thread = std::thread([&cell, config, out, log] {
    controller::ControllerSessionOptions options{kLoopbackBusName, (out / "controller.csv").string(), {}, log};
    options.on_progress = [&cell](const std::string& line) {
      std::lock_guard lock(cell.progress_mutex);
      cell.progress = line;
    };
    try {
      const auto cfg = controller::load_controller_config(config);  // the controller's own copy
      cell.controller_result = controller::run_controller_session(*cell.controller_bus, cfg, options,
                                                                  cell.controller_stop);
    } catch (const std::exception& e) {
      cell.controller_result.exit_status = 2;
      cell.controller_result.error = e.what();
    }
    cell.controller_done = true;
  });
}

// Waits (30 s at most) for the drives' boot-up messages; 0 when seen.
int wait_for_boot_up(InProcessCell& cell, spdlog::logger& log) {
  const auto boot_deadline = std::chrono::steady_clock::now() + std::chrono::seconds(30);
  while (cell.recorder->boot_ups() < 2 && std::chrono::steady_clock::now() < boot_deadline) {
    if (cell.plant_done) {
      log.error("plant ended at start-up (exit {}): {}", cell.plant_result.exit_status, cell.plant_result.error);
      return 1;
    }
    if (stop_requested()) return 130;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  if (cell.recorder->boot_ups() >= 2) return 0;
  log.error("the plant sent no boot-up messages on the in-process bus within 30 s");
  return 1;
}

// One look at the run: -1 while it goes on, else the status to end with.
// (In process the controller cannot die without its stop sequence: a
// session that throws still deactivates, so no grace period is served.)
int poll_in_process(const Scenario& scenario, InProcessCell& cell, ProgressDisplay& progress, spdlog::logger& log,
                    std::chrono::steady_clock::time_point deadline, std::string& error) {
  if (cell.controller_done) {
    progress.finish();
    const auto& r = cell.controller_result;
    if (r.exit_status == 0) return 0;
    error = fmt::format("controller failed (exit {}): {}", r.exit_status, r.error);
    log.error("{}", error);
    return 1;
  }
  if (cell.plant_done) {
    progress.finish();
    error = fmt::format("plant ended during the run (exit {}): {}", cell.plant_result.exit_status,
                        cell.plant_result.error);
    log.error("{}", error);
    cell.stop_controller();
    return 1;
  }
  if (stop_requested()) {
    progress.finish();
    error = "interrupted";
    log.warn("interrupted: stopping the controller (drives to zero torque, disabled)");
    cell.stop_controller();
    return 130;
  }
  if (std::chrono::steady_clock::now() > deadline) {
    progress.finish();
    error = fmt::format("run exceeded scenario.timeout_s = {} s", scenario.timeout_s);
    log.error("{}; stopping it", error);
    cell.stop_controller();
    return 1;
  }
  return -1;
}

int supervise(const RunOptions& opt, const Scenario& scenario, InProcessCell& cell, spdlog::logger& log,
              std::chrono::steady_clock::time_point deadline, std::string& error) {
  ProgressDisplay progress(opt.progress);
  for (;;) {
    progress.show(cell.latest_progress());
    const int status = poll_in_process(scenario, cell, progress, log, deadline, error);
    if (status >= 0) return status;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
}

// Controller first (its stop sequence disables the drives), then the plant,
// which flushes its truth and profile; a plant that failed fails the run.
int stop_cell(InProcessCell& cell, int status, spdlog::logger& log, std::string& error) {
  cell.stop_controller();
  const bool plant_failed_before = cell.plant_done.load();
  cell.stop_plant();
  if (!plant_failed_before && cell.plant_result.exit_status != 0 && status == 0) {
    error = fmt::format("plant exited with {}: {}", cell.plant_result.exit_status, cell.plant_result.error);
    log.error("{}", error);
    status = 1;
  }
  cell.recorder->stop();
  return status;
}

}  // namespace

int check_configs_in_process(const RunOptions& opt, const std::string& config) {
  try {
    plant::load_plant_config(config);
  } catch (const std::exception& e) {
    spdlog::error("the plant refuses scenario {}:\nplant: {}", opt.scenario_path, e.what());
    return 2;
  }
  try {
    controller::validate_controller_law(controller::load_controller_config(config));
  } catch (const std::exception& e) {
    spdlog::error("the controller refuses scenario {}:\n{}", opt.scenario_path, e.what());
    return 2;
  }
  return 0;
}

RunOutcome run_in_process(const RunOptions& opt, const Scenario& scenario, const std::string& config,
                          const fs::path& out, std::chrono::steady_clock::time_point deadline,
                          const InProcessBusHooks& hooks) {
  RunOutcome outcome;
  try {
    using FileSink = spdlog::sinks::basic_file_sink_mt;
    auto plant_log = file_logger("plant", std::make_shared<FileSink>((out / "plant.log").string(), true));
    auto controller_sink = std::make_shared<FileSink>((out / "controller.log").string(), true);
    auto controller_log = file_logger("controller", controller_sink);
    DefaultLoggerSwap libraries(file_logger("stack", controller_sink));
    spdlog::logger& log = libraries.runner();
    InProcessCell cell;
    if (hooks.wrap) {
      cell.plant_bus = hooks.wrap(std::move(cell.plant_bus), false);
      cell.controller_bus = hooks.wrap(std::move(cell.controller_bus), true);
    }
    if (hooks.attach) hooks.attach(*cell.net);
    cell.recorder =
        std::make_unique<BusRecorder>(cell.net->endpoint(), kLoopbackBusName, (out / "bus.log").string());
    start_plant(cell, config, out, plant_log.get());
    outcome.status = wait_for_boot_up(cell, log);
    if (outcome.status == 130) outcome.error = "interrupted";
    else if (outcome.status != 0) outcome.error = "the plant did not start";
    if (outcome.status == 0) {
      start_controller(cell, config, out, controller_log.get());
      outcome.status = supervise(opt, scenario, cell, log, deadline, outcome.error);
    }
    outcome.status = stop_cell(cell, outcome.status, log, outcome.error);
    outcome.frames = cell.recorder->take_frames();
  } catch (const std::exception& e) {
    spdlog::error("cannot run in process: {}", e.what());
    outcome.status = 1;
    outcome.error = std::string("cannot run in process: ") + e.what();
  }
  return outcome;
}

}  // namespace hil::runner
