#include "hil/runner/run_command.hpp"

#include <time.h>

#include <atomic>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <optional>

#include <spdlog/spdlog.h>

#include "hil/runner/drive_supervision.hpp"
#include "hil/runner/incomplete_run.hpp"
#include "hil/runner/loopback_run.hpp"
#include "hil/runner/run_steps.hpp"
#include "hil/runner/vcan_run.hpp"

namespace hil::runner {
namespace fs = std::filesystem;
namespace {
std::atomic<bool> g_stop{false};
std::atomic<int> g_stop_signal{0};
std::atomic<long long> g_stop_ns{0};  // CLOCK_MONOTONIC, as steady_clock

// Checks the configurations, starts and supervises the run on the chosen bus.
RunOutcome run_on_bus(const RunOptions& opt, const Scenario& scenario, const std::string& config,
                      const fs::path& out, std::chrono::steady_clock::time_point deadline,
                      DriveSupervision& supervision) {
  const bool loopback = opt.bus == "loopback";
  RunOutcome outcome;
  outcome.status = loopback ? check_configs_in_process(opt, config) : check_configs_with_programs(opt, config, out);
  if (outcome.status != 0) return outcome;
  try {
    supervision = drive_supervision_of(config);  // what the controller will write to the drives
  } catch (const std::exception& e) {
    spdlog::error("the controller refuses scenario {}:\n{}", opt.scenario_path, e.what());
    outcome.status = 2;
    return outcome;
  }
  spdlog::info("run {} on {} ({} pacing, period {} ms) -> {}", scenario.name,
               loopback ? std::string("the in-process bus") : opt.interface, scenario.pacing,
               scenario.period_s * 1e3, out.string());
  if (loopback) return run_in_process(opt, scenario, config, out, deadline);
  VcanRun run;
  outcome.status = start_vcan_run(opt, scenario, config, out, run);
  if (outcome.status != 0) return outcome;
  return supervise_vcan_run(opt, scenario, run, deadline, plant_grace_s(supervision, scenario.plant_grace_margin_s));
}

// The stop a signal asked for, in seconds from `wall_start`; nullopt without one.
std::optional<RunInterruption> interruption_since(std::chrono::steady_clock::time_point wall_start) {
  if (!stop_requested()) return std::nullopt;
  return RunInterruption{stop_signal(), std::chrono::duration<double>(stop_requested_at() - wall_start).count()};
}

// summary.json of a failed or interrupted run (incomplete_run.hpp); a
// failure to write it is logged, it does not change the exit status.
void write_incomplete_summary(const fs::path& out, const Scenario& scenario, const RunOutcome& outcome,
                              std::chrono::steady_clock::time_point wall_start, const DriveSupervision& supervision) {
  try {
    const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
    const auto summary = summarize_incomplete_run(out, scenario, outcome, interruption_since(wall_start), wall_s,
                                                  supervision);
    std::ofstream(out / "summary.json") << summary.to_json();
    if (summary.loss && summary.loss->torque_zero_after_s)
      spdlog::warn("the drives' torque was zero {:.3f} s after the controller's last frame (supervision bound "
                   "{:.3f} s)", *summary.loss->torque_zero_after_s, supervision.bound_s());
    else if (summary.loss)
      spdlog::error("a drive sent no fault EMCY within the {:.3f} s grace period after the controller died",
                    outcome.plant_grace_s);
  } catch (const std::exception& e) {
    spdlog::error("cannot write {}: {}", (out / "summary.json").string(), e.what());
  }
}

}  // namespace

void request_stop(int signal_number) {
  if (g_stop.exchange(true)) return;  // the first signal is the one reported
  timespec now{};
  ::clock_gettime(CLOCK_MONOTONIC, &now);  // async-signal-safe
  g_stop_ns = static_cast<long long>(now.tv_sec) * 1'000'000'000LL + now.tv_nsec;
  g_stop_signal = signal_number;
}
bool stop_requested() { return g_stop.load(); }
int stop_signal() { return g_stop_signal.load(); }
std::chrono::steady_clock::time_point stop_requested_at() {
  return std::chrono::steady_clock::time_point(
      std::chrono::duration_cast<std::chrono::steady_clock::duration>(std::chrono::nanoseconds(g_stop_ns.load())));
}

int run_scenario(const RunOptions& opt) {
  const auto wall_start = std::chrono::steady_clock::now();
  if (opt.bus != "vcan" && opt.bus != "loopback") {
    spdlog::error("--bus {}: expected vcan or loopback", opt.bus);
    return 2;
  }
  Scenario scenario;
  fs::path out;
  std::string config;
  try {
    scenario = prepare_scenario(opt);
    // The elastic cell's gains against Eq. 37-38, before any process starts.
    if (const std::string refusal = gain_precondition_refusal(opt, scenario); !refusal.empty()) {
      spdlog::error("{}", refusal);
      return 2;
    }
  } catch (const std::exception& e) {
    spdlog::error("bad scenario: {}", e.what());
    return 2;
  }
  if (opt.bus == "vcan" && !check_vcan_interface(opt)) return 2;
  try {
    out = output_folder(opt, scenario);
    config = prepare_output(out, scenario);
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
    return 2;
  }
  const auto deadline = wall_start + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                         std::chrono::duration<double>(scenario.timeout_s));
  DriveSupervision supervision;
  const RunOutcome outcome = run_on_bus(opt, scenario, config, out, deadline, supervision);
  const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  if (outcome.status == 2) return 2;  // a configuration refused
  if (outcome.status != 0) {
    write_incomplete_summary(out, scenario, outcome, wall_start, supervision);
    spdlog::error("run {}; logs and summary.json in {}", outcome.status == 130 ? "interrupted" : "failed",
                  out.string());
    return outcome.status;
  }
  try {
    collect_metrics(out, scenario, wall_s, outcome.frames);
  } catch (const std::exception& e) {
    spdlog::error("cannot compute the metrics: {}", e.what());
    return 1;
  }
  if (opt.report) {
    if (write_report(opt.source_dir, out)) spdlog::info("report: {}", (out / "index.html").string());
    else
      spdlog::warn("plots not made (see {}); install python3-matplotlib (tools/install-deps)",
                   (out / "report.log").string());
  }
  spdlog::info("summary: {}", (out / "summary.json").string());
  return 0;
}

}  // namespace hil::runner
