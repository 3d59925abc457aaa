#include "hil/runner/run_command.hpp"

#include <atomic>
#include <chrono>
#include <filesystem>

#include <spdlog/spdlog.h>

#include "hil/runner/loopback_run.hpp"
#include "hil/runner/run_steps.hpp"
#include "hil/runner/vcan_run.hpp"

namespace hil::runner {
namespace fs = std::filesystem;
namespace {
std::atomic<bool> g_stop{false};

// Checks the configurations, starts and supervises the run on the chosen bus.
RunOutcome run_on_bus(const RunOptions& opt, const Scenario& scenario, const std::string& config,
                      const fs::path& out, std::chrono::steady_clock::time_point deadline) {
  const bool loopback = opt.bus == "loopback";
  RunOutcome outcome;
  outcome.status = loopback ? check_configs_in_process(opt, config) : check_configs_with_programs(opt, config, out);
  if (outcome.status != 0) return outcome;
  spdlog::info("run {} on {} ({} pacing, period {} ms) -> {}", scenario.name,
               loopback ? std::string("the in-process bus") : opt.interface, scenario.pacing,
               scenario.period_s * 1e3, out.string());
  if (loopback) return run_in_process(opt, scenario, config, out, deadline);
  VcanRun run;
  outcome.status = start_vcan_run(opt, scenario, config, out, run);
  if (outcome.status != 0) return outcome;
  return supervise_vcan_run(opt, scenario, run, deadline);
}

}  // namespace

void request_stop() { g_stop = true; }
bool stop_requested() { return g_stop.load(); }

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
  const RunOutcome outcome = run_on_bus(opt, scenario, config, out, deadline);
  const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  if (outcome.status == 2) return 2;  // a configuration refused
  if (outcome.status != 0) {
    spdlog::error("run failed; logs in {}", out.string());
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
