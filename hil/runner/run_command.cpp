#include "hil/runner/run_command.hpp"

#include <net/if.h>
#include <signal.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <thread>

#include <spdlog/spdlog.h>

#include "hil/lib/bus_load.hpp"
#include "hil/lib/bus_recorder.hpp"
#include "drivers/process/child_process.hpp"
#include "hil/lib/scenario.hpp"

namespace hil::runner {
namespace fs = std::filesystem;
namespace {
std::atomic<bool> g_stop{false};

bool interface_exists(const std::string& name) { return ::if_nametoindex(name.c_str()) != 0; }

bool kernel_has_can() {
  return fs::exists("/proc/net/can") || fs::exists("/sys/module/can");
}

std::string shell_join(const std::vector<std::string>& args) {
  std::string s;
  for (const auto& a : args) {
    const bool plain = a.find_first_of(" \t'\"$\\;&|<>()*?") == std::string::npos && !a.empty();
    s += (s.empty() ? "" : " ") + (plain ? a : "'" + a + "'");
  }
  return s;
}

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
}  // namespace

void request_stop() { g_stop = true; }
bool stop_requested() { return g_stop.load(); }

int run_scenario(const RunOptions& opt) {
  const auto wall_start = std::chrono::steady_clock::now();
  Scenario scenario;
  try {
    scenario = Scenario::load(opt.scenario_path);
    for (const auto& o : opt.overrides) {
      const auto eq = o.find('=');
      if (eq == std::string::npos)
        throw ScenarioError("--set " + o + ": expected section.key=value");
      scenario.set(o.substr(0, eq), o.substr(eq + 1));
    }
    if (!opt.pacing.empty()) scenario.set("pacing.mode", "\"" + opt.pacing + "\"");
  } catch (const std::exception& e) {
    spdlog::error("bad scenario: {}", e.what());
    return 2;
  }

  if (!interface_exists(opt.interface)) {
    std::vector<std::string> again = {"build/bin/hil", "run", opt.scenario_path, "--can",
                                      opt.interface};
    if (!opt.out_dir.empty()) { again.push_back("--out"); again.push_back(opt.out_dir); }
    for (const auto& o : opt.overrides) { again.push_back("--set"); again.push_back(o); }
    if (!kernel_has_can())
      spdlog::error(
          "CAN interface {} does not exist and this kernel has no SocketCAN support.\n"
          "Run the same thing inside the vcan VM:\n  tools/vcan-vm --ifaces {} -- {}",
          opt.interface, opt.interface, shell_join(again));
    else
      spdlog::error("CAN interface {} does not exist. Create it with:\n  sudo tools/vcan-up {}\n"
                    "or, for a real bus: sudo ip link set can0 type can bitrate 1000000 && "
                    "sudo ip link set can0 up (then --can can0)",
                    opt.interface, opt.interface);
    return 2;
  }

  const fs::path out = opt.out_dir.empty() ? fs::path("out") / scenario.name : fs::path(opt.out_dir);
  std::error_code ec;
  fs::create_directories(out, ec);
  if (ec) {
    spdlog::error("cannot create output folder {}: {}", out.string(), ec.message());
    return 2;
  }
  const std::string config = (out / "scenario.toml").string();
  const std::string plant_bin = (fs::path(opt.bin_dir) / "plant").string();
  const std::string controller_bin = (fs::path(opt.bin_dir) / "controller").string();
  try {
    scenario.write(config);
    std::string err;
    if (!check_config("plant", plant_bin, config, out.string(), err)) {
      spdlog::error("the plant refuses scenario {}:\n{}", opt.scenario_path, err);
      return 2;
    }
    if (!check_config("controller", controller_bin, config, out.string(), err)) {
      spdlog::error("the controller refuses scenario {}:\n{}", opt.scenario_path, err);
      return 2;
    }
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
    return 2;
  }

  spdlog::info("run {} on {} ({} pacing, period {} ms) -> {}", scenario.name, opt.interface,
               scenario.pacing, scenario.period_s * 1e3, out.string());
  std::unique_ptr<BusRecorder> recorder;
  std::unique_ptr<ChildProcess> plant, controller;
  int result = 0;
  try {
    recorder = std::make_unique<BusRecorder>(opt.interface, (out / "bus.log").string());
    plant = std::make_unique<ChildProcess>(
        "plant",
        std::vector<std::string>{plant_bin, "--can", opt.interface, "--config", config, "--truth",
                                 (out / "truth.csv").string(), "--profile",
                                 (out / "profile.csv").string()},
        (out / "plant.log").string(), (out / "plant.log").string());
    // Start the controller once the plant is up: its two drives send their
    // CANopen boot-up messages when the process has started (as a powered
    // cell would be before the controller starts).
    const auto boot_deadline = std::chrono::steady_clock::now() + std::chrono::seconds(30);
    while (recorder->boot_ups() < 2 && std::chrono::steady_clock::now() < boot_deadline) {
      if (auto st = plant->poll()) {
        spdlog::error("plant ended at start-up ({}):\n{}", ChildProcess::describe_status(*st),
                      plant->stderr_tail());
        return 1;
      }
      if (stop_requested()) return 130;
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    if (recorder->boot_ups() < 2) {
      spdlog::error("the plant sent no boot-up messages on {} within 30 s:\n{}", opt.interface,
                    plant->stderr_tail());
      return 1;
    }
    controller = std::make_unique<ChildProcess>(
        "controller",
        std::vector<std::string>{controller_bin, "--can", opt.interface, "--config", config,
                                 "--log", (out / "controller.csv").string(), "--progress"},
        (out / "controller.log").string());
  } catch (const std::exception& e) {
    spdlog::error("cannot start the run: {}", e.what());
    return 1;
  }

  const bool tty = ::isatty(STDERR_FILENO);
  std::string last_progress;
  auto last_print = std::chrono::steady_clock::now();
  const auto deadline = wall_start + std::chrono::duration<double>(scenario.timeout_s);
  for (;;) {
    for (auto& line : controller->read_lines())
      if (line.rfind("progress", 0) == 0) last_progress = line.substr(9);
    const auto now = std::chrono::steady_clock::now();
    if (opt.progress && !last_progress.empty() &&
        (tty || now - last_print > std::chrono::seconds(5))) {
      if (tty) std::fprintf(stderr, "\r  %-70s", last_progress.c_str());
      else std::fprintf(stderr, "  %s\n", last_progress.c_str());
      last_print = now;
    }
    if (auto s = controller->poll()) {
      if (tty && opt.progress) std::fprintf(stderr, "\n");
      if (*s != 0) {
        spdlog::error("controller failed ({}):\n{}", ChildProcess::describe_status(*s),
                      controller->stderr_tail());
        result = 1;
      }
      break;
    }
    if (auto s = plant->poll()) {
      if (tty && opt.progress) std::fprintf(stderr, "\n");
      spdlog::error("plant ended during the run ({}):\n{}", ChildProcess::describe_status(*s),
                    plant->stderr_tail());
      controller->signal(SIGINT);
      controller->wait_for(std::chrono::seconds(5));
      result = 1;
      break;
    }
    if (stop_requested()) {
      if (tty && opt.progress) std::fprintf(stderr, "\n");
      spdlog::warn("interrupted: stopping the controller (drives to zero torque, disabled)");
      controller->signal(SIGINT);
      controller->wait_for(std::chrono::seconds(5));
      result = 130;
      break;
    }
    if (now > deadline) {
      spdlog::error("run exceeded scenario.timeout_s = {} s; stopping it", scenario.timeout_s);
      controller->signal(SIGINT);
      controller->wait_for(std::chrono::seconds(5));
      result = 1;
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  controller->terminate();
  // Give the plant a moment to see the controller's NMT stop, then end it;
  // SIGTERM makes it flush its ground truth and profile.
  const int plant_status = plant->terminate(std::chrono::milliseconds(5000));
  if (plant_status != 0 && plant_status != 128 + SIGTERM && result == 0) {
    spdlog::error("plant exited with {}:\n{}", ChildProcess::describe_status(plant_status),
                  plant->stderr_tail());
    result = 1;
  }
  recorder->stop();
  const double wall_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  if (result != 0) {
    spdlog::error("run failed; logs in {}", out.string());
    return result;
  }

  try {
    const auto ctl = CsvTable::read((out / "controller.csv").string());
    const auto truth = CsvTable::read((out / "truth.csv").string());
    std::optional<CsvTable> profile;
    if (fs::exists(out / "profile.csv")) profile = CsvTable::read((out / "profile.csv").string());
    Summary summary = compute_summary(ctl, truth, profile, scenario.measure);
    summary.scenario = scenario.name;
    summary.pacing = scenario.pacing;
    summary.wall_s = wall_s;
    const auto frames = recorder->frames();
    summary.bus_load = compute_bus_load(frames, scenario.period_s, scenario.measure.bitrate_bps);
    std::ofstream(out / "summary.json") << summary.to_json();
    spdlog::info("{} cycles, {:.2f} s simulated in {:.2f} s wall ({:.1f}x real time), {} frames, {} overruns",
                 summary.cycles, summary.sim_s, wall_s, summary.sim_s / wall_s, frames.size(), summary.overruns);
    spdlog::info("peak f_n {:.1f} N, bounces {}, steady f_n {:.2f} N (RMS error {:.2f} N), xi_hat {:.3f}",
                 summary.peak_normal_force_n, summary.bounces, summary.force_mean_n,
                 summary.force_rms_error_n, summary.xi_estimate);
  } catch (const std::exception& e) {
    spdlog::error("cannot compute the metrics: {}", e.what());
    return 1;
  }
  if (opt.report) {
    const std::string script = (fs::path(opt.source_dir) / "tools" / "report.py").string();
    const std::string cmd = "/usr/bin/python3 '" + script + "' '" + out.string() + "' >'" +
                            (out / "report.log").string() + "' 2>&1";
    if (std::system(cmd.c_str()) != 0)
      spdlog::warn("plots not made (see {}); install python3-matplotlib (tools/install-deps)",
                   (out / "report.log").string());
    else
      spdlog::info("report: {}", (out / "index.html").string());
  }
  spdlog::info("summary: {}", (out / "summary.json").string());
  return 0;
}

}  // namespace hil::runner
