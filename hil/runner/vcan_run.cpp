#include "hil/runner/vcan_run.hpp"

#include <net/if.h>
#include <signal.h>

#include <thread>
#include <vector>

#include <spdlog/spdlog.h>

#include "drivers/cell/cell_bus.hpp"
#include "drivers/process/shell_quote.hpp"
#include "hil/runner/progress_display.hpp"

namespace hil::runner {
namespace fs = std::filesystem;
namespace {

bool interface_exists(const std::string& name) { return ::if_nametoindex(name.c_str()) != 0; }

bool kernel_has_can() { return fs::exists("/proc/net/can") || fs::exists("/sys/module/can"); }

// Runs `program --config FILE --check`, returns its stderr on failure.
bool check_config(const std::string& name, const std::string& program, const std::string& config,
                  const std::string& out_dir, std::string& error) {
  const std::string log = (fs::path(out_dir) / (name + "-check.log")).string();
  ChildProcess child(name + "-check", {program, "--config", config, "--check"}, log, log);
  const auto status = child.wait_for(std::chrono::seconds(30));
  if (status && *status == 0) return true;
  error = child.stderr_tail(10);
  if (!status) child.terminate();
  return false;
}

std::string bin(const RunOptions& opt, const char* program) { return (fs::path(opt.bin_dir) / program).string(); }

void stop_controller(ChildProcess& controller) {
  controller.signal(SIGINT);
  controller.wait_for(std::chrono::seconds(5));
}

// The controller's own exit statuses (ControlLoop exit_code(): 0 done, 1
// fault, 2 bad input, 130 interrupted) all follow its stop sequence; any
// other (128 + a signal: SIGKILL, SIGSEGV, SIGABRT) is a death without it.
bool died_without_stop_sequence(int status) { return status != 0 && status != 1 && status != 2 && status != 130; }

// One look at the run: -1 while it goes on, else the status to end with
// (and outcome.error, outcome.controller_lost).
int poll_vcan_run(const Scenario& scenario, VcanRun& run, ProgressDisplay& progress,
                  std::chrono::steady_clock::time_point deadline, RunOutcome& outcome) {
  if (auto s = run.controller->poll()) {
    progress.finish();
    if (*s == 0) return 0;
    outcome.error = "controller failed (" + ChildProcess::describe_status(*s) + ")";
    outcome.controller_lost = died_without_stop_sequence(*s);
    spdlog::error("{}:\n{}", outcome.error, run.controller->stderr_tail());
    return 1;
  }
  if (auto s = run.plant->poll()) {
    progress.finish();
    outcome.error = "plant ended during the run (" + ChildProcess::describe_status(*s) + ")";
    spdlog::error("{}:\n{}", outcome.error, run.plant->stderr_tail());
    stop_controller(*run.controller);
    return 1;
  }
  if (stop_requested()) {
    progress.finish();
    outcome.error = "interrupted";
    spdlog::warn("interrupted: stopping the controller (drives to zero torque, disabled)");
    stop_controller(*run.controller);
    return 130;
  }
  if (std::chrono::steady_clock::now() > deadline) {
    progress.finish();
    outcome.error = fmt::format("run exceeded scenario.timeout_s = {} s", scenario.timeout_s);
    spdlog::error("{}; stopping it", outcome.error);
    stop_controller(*run.controller);
    return 1;
  }
  return -1;
}

// The controller died without its stop sequence: the plant serves on for
// the grace period, so the drives' own supervision (heartbeat consumer, SYNC
// loss) is seen on the bus and, under realtime pacing (SIGUSR1: the cell
// keeps time on the wall clock), in the truth. Ends early if the plant dies
// or a stop is requested.
void serve_grace(const Scenario& scenario, VcanRun& run, RunOutcome& outcome, double grace_s) {
  const bool realtime = scenario.pacing == "realtime";
  spdlog::warn("the controller died without its stop sequence: the plant serves on for {:.3f} s so the drives' "
               "own reaction is recorded ({}; docs/safety.md)", grace_s,
               realtime ? "its cell keeps time on the wall clock" : "lockstep: its cell's time stops with the SYNCs");
  if (realtime) run.plant->signal(SIGUSR1);
  outcome.plant_grace_s = grace_s;
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                                           std::chrono::duration<double>(grace_s));
  while (std::chrono::steady_clock::now() < end) {
    if (run.plant->poll() || stop_requested()) break;  // reported by the shutdown that follows
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
}

}  // namespace

bool check_vcan_interface(const RunOptions& opt) {
  if (interface_exists(opt.interface)) return true;
  if (!kernel_has_can())
    spdlog::error(
        "CAN interface {} does not exist and this kernel has no SocketCAN support.\n"
        "Run the same thing inside the vcan VM:\n  tools/vcan-vm --ifaces {} -- {}\n"
        "or in this process over the in-process bus: add --bus loopback",
        opt.interface, hil::process::shell_quote(opt.interface), hil::process::shell_command(vcan_rerun_argv(opt)));
  else
    spdlog::error("CAN interface {} does not exist. Create it with:\n  sudo tools/vcan-up {}\n"
                  "or, for a real bus: sudo ip link set can0 type can bitrate 1000000 && "
                  "sudo ip link set can0 up (then --can can0)",
                  opt.interface, hil::process::shell_quote(opt.interface));
  return false;
}

int check_configs_with_programs(const RunOptions& opt, const std::string& config, const fs::path& out) {
  try {
    std::string err;
    if (!check_config("plant", bin(opt, "plant"), config, out.string(), err)) {
      spdlog::error("the plant refuses scenario {}:\n{}", opt.scenario_path, err);
      return 2;
    }
    if (!check_config("controller", bin(opt, "controller"), config, out.string(), err)) {
      spdlog::error("the controller refuses scenario {}:\n{}", opt.scenario_path, err);
      return 2;
    }
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
    return 2;
  }
  return 0;
}

int start_vcan_run(const RunOptions& opt, const Scenario& scenario, const std::string& config, const fs::path& out,
                   VcanRun& run) {
  try {
    run.recorder = std::make_unique<BusRecorder>(hil::cell::open_cell_bus(opt.interface, scenario.can_fd),
                                                 opt.interface, (out / "bus.log").string());
    run.plant = std::make_unique<ChildProcess>(
        "plant",
        std::vector<std::string>{bin(opt, "plant"), "--can", opt.interface, "--config", config, "--truth",
                                 (out / "truth.csv").string(), "--profile", (out / "profile.csv").string()},
        (out / "plant.log").string(), (out / "plant.log").string());
    // Start the controller once the plant is up: its two drives send their
    // CANopen boot-up messages when the process has started (as a powered
    // cell would be before the controller starts).
    const auto boot_deadline = std::chrono::steady_clock::now() + std::chrono::seconds(30);
    while (run.recorder->boot_ups() < 2 && std::chrono::steady_clock::now() < boot_deadline) {
      if (auto st = run.plant->poll()) {
        spdlog::error("plant ended at start-up ({}):\n{}", ChildProcess::describe_status(*st),
                      run.plant->stderr_tail());
        return 1;
      }
      if (stop_requested()) return 130;
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    if (run.recorder->boot_ups() < 2) {
      spdlog::error("the plant sent no boot-up messages on {} within 30 s:\n{}", opt.interface,
                    run.plant->stderr_tail());
      return 1;
    }
    run.controller = std::make_unique<ChildProcess>(
        "controller",
        std::vector<std::string>{bin(opt, "controller"), "--can", opt.interface, "--config", config, "--log",
                                 (out / "controller.csv").string(), "--progress"},
        (out / "controller.log").string());
  } catch (const std::exception& e) {
    spdlog::error("cannot start the run: {}", e.what());
    return 1;
  }
  return 0;
}

RunOutcome supervise_vcan_run(const RunOptions& opt, const Scenario& scenario, VcanRun& run,
                              std::chrono::steady_clock::time_point deadline, double plant_grace_s) {
  ProgressDisplay progress(opt.progress);
  std::string last_progress;
  RunOutcome outcome;
  for (;;) {
    for (auto& line : run.controller->read_lines())
      if (line.rfind("progress", 0) == 0) last_progress = line.substr(9);
    progress.show(last_progress);
    outcome.status = poll_vcan_run(scenario, run, progress, deadline, outcome);
    if (outcome.status >= 0) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  run.controller->terminate();
  if (outcome.controller_lost) serve_grace(scenario, run, outcome, plant_grace_s);
  // Give the plant a moment to see the controller's NMT stop, then end it;
  // SIGTERM makes it flush its ground truth and profile. After a grace
  // period it first integrates the periods it fell behind (a physics slower
  // than real time): up to 10x the grace more.
  const auto plant_wait = std::chrono::milliseconds(5000) +
                          std::chrono::milliseconds(static_cast<long>(outcome.plant_grace_s * 10'000.0));
  const int plant_status = run.plant->terminate(plant_wait);
  if (plant_status != 0 && plant_status != 128 + SIGTERM && outcome.status == 0) {
    outcome.error = "plant exited with " + ChildProcess::describe_status(plant_status);
    spdlog::error("{}:\n{}", outcome.error, run.plant->stderr_tail());
    outcome.status = 1;
  }
  run.recorder->stop();
  outcome.frames = run.recorder->take_frames();
  return outcome;
}

}  // namespace hil::runner
