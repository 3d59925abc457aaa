#include "hil/runner/run_steps.hpp"

#include <fstream>
#include <iterator>
#include <optional>

#include <spdlog/spdlog.h>

#include "hil/lib/bus_load.hpp"
#include "drivers/process/child_process.hpp"
#include "hil/controller/elastic_law_config.hpp"
#include "hil/lib/csv_table.hpp"
#include "hil/runner/cycle_timing.hpp"
#include "hil/runner/elastic_gain_tools.hpp"

namespace hil::runner {
namespace fs = std::filesystem;

namespace {

// The whole file, or "" when it cannot be read (a run without plant.log).
std::string file_text(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

}  // namespace

std::pair<std::string, std::string> parse_override(const std::string& text) {
  const auto eq = text.find('=');
  if (eq == std::string::npos) throw ScenarioError("--set " + text + ": expected section.key=value");
  return {text.substr(0, eq), text.substr(eq + 1)};
}

Scenario prepare_scenario(const RunOptions& opt) {
  Scenario scenario = Scenario::load(opt.scenario_path);
  for (const auto& o : opt.overrides) {
    const auto [key, value] = parse_override(o);
    scenario.set(key, value);
  }
  if (!opt.pacing.empty()) scenario.set("pacing.mode", "\"" + opt.pacing + "\"");
  return scenario;
}

std::string gain_precondition_refusal(const RunOptions& opt, const Scenario& scenario) {
  if (!hil::controller::is_elastic_scenario(scenario.table)) return "";
  const auto cfg = hil::controller::read_elastic_cell_config(scenario.table, scenario.path);
  std::string refusal = gain_refusal(cfg, scenario.path);
  if (refusal.empty() || !opt.force) return refusal;
  spdlog::warn("--force: running anyway. {}", refusal);
  return "";
}

fs::path output_folder(const RunOptions& opt, const Scenario& scenario) {
  return opt.out_dir.empty() ? fs::path("out") / scenario.name : fs::path(opt.out_dir);
}

std::string prepare_output(const fs::path& out, const Scenario& scenario) {
  std::error_code ec;
  fs::create_directories(out, ec);
  if (ec) throw std::runtime_error("cannot create output folder " + out.string() + ": " + ec.message());
  const std::string config = (out / "scenario.toml").string();
  scenario.write(config);
  return config;
}

std::vector<std::string> vcan_rerun_argv(const RunOptions& opt) {
  std::vector<std::string> again = {"build/bin/hil", "run", opt.scenario_path, "--can", opt.interface};
  if (!opt.out_dir.empty()) {
    again.push_back("--out");
    again.push_back(opt.out_dir);
  }
  if (!opt.pacing.empty()) {
    again.push_back("--pacing");
    again.push_back(opt.pacing);
  }
  for (const auto& o : opt.overrides) {
    again.push_back("--set");
    again.push_back(o);
  }
  return again;
}

Summary collect_metrics(const fs::path& out, const Scenario& scenario, double wall_s,
                        const std::vector<can::CanFrame>& frames) {
  const auto ctl = CsvTable::read((out / "controller.csv").string());
  const auto truth = CsvTable::read((out / "truth.csv").string());
  std::optional<CsvTable> profile;
  if (fs::exists(out / "profile.csv")) profile = CsvTable::read((out / "profile.csv").string());
  Summary summary = compute_summary(ctl, truth, profile, scenario.measure);
  summary.scenario = scenario.name;
  summary.pacing = scenario.pacing;
  summary.wall_s = wall_s;
  summary.bus_load = compute_bus_load(frames, scenario.period_s, scenario.measure.bitrate_bps);
  std::ofstream(out / "summary.json") << with_cycle_timing(summary.to_json(), cycle_timing(ctl, file_text(out / "plant.log")));
  spdlog::info("{} cycles, {:.2f} s simulated in {:.2f} s wall ({:.1f}x real time), {} frames, {} overruns",
               summary.cycles, summary.sim_s, wall_s, summary.sim_s / wall_s, frames.size(), summary.overruns);
  spdlog::info("peak f_n {:.1f} N, bounces {}, steady f_n {:.2f} N (RMS error {:.2f} N), xi_hat {:.3f}",
               summary.peak_normal_force_n, summary.bounces, summary.force_mean_n, summary.force_rms_error_n,
               summary.xi_estimate);
  return summary;
}

std::vector<std::string> report_argv(const std::string& source_dir, const fs::path& out) {
  return {"/usr/bin/python3", (fs::path(source_dir) / "tools" / "report.py").string(), out.string()};
}

bool write_report(const std::string& source_dir, const fs::path& out) {
  const std::string log = (out / "report.log").string();
  try {
    ChildProcess report("report", report_argv(source_dir, out), log, log);
    const auto status = report.wait_for(std::chrono::minutes(5));
    if (!status) report.terminate();
    return status && *status == 0;
  } catch (const std::exception& e) {
    spdlog::warn("cannot start the report: {}", e.what());
    return false;
  }
}

}  // namespace hil::runner
