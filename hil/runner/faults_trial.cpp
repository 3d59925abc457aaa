#include "hil/runner/faults_trial.hpp"

#include <algorithm>
#include <chrono>
#include <fstream>

#include <spdlog/fmt/fmt.h>

#include "drivers/can/candump_format.hpp"
#include "drivers/can/fault_injecting_bus.hpp"
#include "drivers/canopen/emcy.hpp"
#include "hil/lib/csv_table.hpp"
#include "hil/lib/log_file_tail.hpp"
#include "hil/runner/loopback_run.hpp"
#include "hil/runner/run_steps.hpp"

namespace hil::runner {
namespace fs = std::filesystem;
namespace {

std::string judge(const TrialResult& r, double bound_s, double margin_s, double truth_end_s, double force_limit_n) {
  if (r.exit_status != 0 && r.exit_status != 1)
    return fmt::format("UNSAFE: exit status {} ({})", r.exit_status, r.message);
  if (force_limit_n > 0.0 && r.max_contact_force_after_n > force_limit_n)
    return fmt::format("UNSAFE: contact force {:.1f} N after the fault, above the {:.1f} N limit",
                       r.max_contact_force_after_n, force_limit_n);
  if (!r.logs_complete) return "UNSAFE: incomplete log(s) " + r.incomplete_logs;
  const bool truth_shows = r.torque_zero_after_s && truth_end_s >= r.fault_at_s;
  if (r.exit_status == 0)
    return truth_shows ? "rode through" : "UNSAFE: a drive's torque command was not zero when the plant stopped";
  if (truth_shows && *r.torque_zero_after_s <= bound_s) return "stopped";
  if (truth_shows)
    return fmt::format("UNSAFE: torque zero {:.3f} s after the fault, more than the {:.3f} s bound",
                       *r.torque_zero_after_s, bound_s);
  if (r.drives_faulted_after_s && *r.drives_faulted_after_s <= bound_s + margin_s) return "stopped by the drives";
  if (r.drives_faulted_after_s)
    return fmt::format("UNSAFE: the drives' fault EMCYs came {:.3f} s after the fault, more than the {:.3f} s bound "
                       "+ {:.3f} s margin", *r.drives_faulted_after_s, bound_s, margin_s);
  return "UNSAFE: neither the truth nor the bus log shows every drive's torque zero after the fault";
}

}  // namespace

void check_trial_logs(const fs::path& out, TrialResult& r, const std::vector<std::string>& exempt) {
  const auto skip = [&exempt](const std::string& f) { return std::find(exempt.begin(), exempt.end(), f) != exempt.end(); };
  const auto mark = [&r](const std::string& f) {
    r.logs_complete = false;
    r.incomplete_logs += std::string(r.incomplete_logs.empty() ? "" : " ") + f;
  };
  for (const std::string csv : {"controller.csv", "truth.csv", "profile.csv"}) {
    if (skip(csv)) continue;
    const LogFileTail tail = read_log_file_tail((out / csv).string(), true);
    const bool optional_missing = !tail.exists && csv == "profile.csv";
    if (!optional_missing && !(tail.exists && tail.csv_complete())) mark(csv);
  }
  const LogFileTail bus = read_log_file_tail((out / "bus.log").string(), false);
  if (!skip("bus.log") && (!bus.exists || bus.partial_last_line || bus.complete_rows == 0)) mark("bus.log");
}

std::vector<std::optional<double>> torque_zero_after_per_drive(const fs::path& truth_path, std::size_t joints,
                                                               double fault_at_s, double* max_contact_force_after_n) {
  std::vector<std::optional<double>> off(joints);
  try {
    const CsvTable truth = CsvTable::read(truth_path.string());
    const auto& t = truth.numbers("t_s");
    std::vector<const std::vector<double>*> tau;
    for (std::size_t j = 1; j <= joints; ++j) tau.push_back(&truth.numbers(fmt::format("tau{}_command_nm", j)));
    const auto& f_n = truth.numbers("contact_normal_force_n");
    double f_max = 0.0;
    std::vector<std::size_t> zero_from(joints, 0);  // each joint's first row of its final zero stretch
    for (std::size_t i = 0; i < t.size(); ++i) {
      if (t[i] >= fault_at_s) f_max = std::max(f_max, f_n[i]);
      for (std::size_t j = 0; j < joints; ++j)
        if ((*tau[j])[i] != 0.0) zero_from[j] = i + 1;
    }
    if (max_contact_force_after_n) *max_contact_force_after_n = f_max;
    for (std::size_t j = 0; j < joints; ++j)
      if (zero_from[j] < t.size()) off[j] = std::max(0.0, t[zero_from[j]] - fault_at_s);
  } catch (const std::exception&) {
    return std::vector<std::optional<double>>(joints);
  }
  return off;
}

std::optional<double> torque_zero_after(const fs::path& truth_path, std::size_t joints, double fault_at_s,
                                        double* max_contact_force_after_n) {
  const auto off = torque_zero_after_per_drive(truth_path, joints, fault_at_s, max_contact_force_after_n);
  double worst = 0.0;
  for (const auto& o : off) {
    if (!o) return std::nullopt;
    worst = std::max(worst, *o);
  }
  return off.empty() ? std::nullopt : std::optional<double>(worst);
}

std::vector<DriveFaultEmcy> first_fault_emcys_after(const fs::path& bus_log_path,
                                                    const std::vector<std::uint8_t>& drive_node_ids,
                                                    double fault_wall_s) {
  std::vector<DriveFaultEmcy> first(drive_node_ids.size());
  std::ifstream in(bus_log_path);
  if (!in || fault_wall_s <= 0.0) return first;
  std::string line;
  while (std::getline(in, line)) {
    can::LogEntry e;
    try {
      e = can::parse_log_line(line);
    } catch (const std::exception&) {
      continue;  // the completeness check counts it
    }
    if (e.timestamp_s < fault_wall_s) continue;
    const auto emcy = canopen::decode_emcy(e.frame);
    if (!emcy || emcy->is_reset()) continue;
    for (std::size_t j = 0; j < drive_node_ids.size(); ++j)
      if (emcy->node == drive_node_ids[j] && !first[j].after_s) first[j] = {e.timestamp_s - fault_wall_s, emcy->error_code};
  }
  return first;
}

std::optional<double> drives_faulted_after(const fs::path& bus_log_path, const std::vector<std::uint8_t>& drive_node_ids,
                                           double fault_wall_s, const std::vector<std::optional<double>>& truth_off_s) {
  if (!fs::exists(bus_log_path) || fault_wall_s <= 0.0) return std::nullopt;
  const auto emcys = first_fault_emcys_after(bus_log_path, drive_node_ids, fault_wall_s);
  double worst = 0.0;
  for (std::size_t j = 0; j < emcys.size(); ++j) {
    const std::optional<double> truth = j < truth_off_s.size() ? truth_off_s[j] : std::nullopt;
    const std::optional<double> off = emcys[j].after_s ? emcys[j].after_s : truth;
    if (!off) return std::nullopt;
    worst = std::max(worst, *off);
  }
  return worst;
}

TrialResult run_fault_trial(const RunOptions& options, const Scenario& scenario, const FaultSpec& fault,
                            const std::vector<std::uint8_t>& drive_node_ids, double torque_off_bound_s,
                            const fs::path& out, double force_limit_n) {
  const std::size_t joints = drive_node_ids.size();
  double fault_wall_s = 0.0;
  const auto wall_start = std::chrono::steady_clock::now();
  TrialResult r;
  r.fault = fault;
  r.fault_at_s = fault.at_s(scenario.period_s);
  try {
    const std::string config = prepare_output(out, scenario);
    const auto plan = fault.make_plan();
    plan->mark_sync(fault.at_sync);
    InProcessBusHooks hooks;
    hooks.wrap = [plan](std::unique_ptr<can::CanBus> endpoint, bool controller) -> std::unique_ptr<can::CanBus> {
      return std::make_unique<can::FaultInjectingBus>(std::move(endpoint), plan, controller, controller);
    };
    hooks.attach = [plan](can::LoopbackNetwork& net) {
      auto injector = net.endpoint();
      injector->set_filters({});  // a sender only: it keeps nothing it would never read
      plan->set_injector(std::move(injector));
    };
    const auto deadline = wall_start + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                           std::chrono::duration<double>(scenario.timeout_s));
    const RunOutcome outcome = run_in_process(options, scenario, config, out, deadline, hooks);
    r.exit_status = outcome.status;
    r.message = outcome.error;
    fault_wall_s = plan->marked_sync_wall_s();
  } catch (const std::exception& e) {
    r.exit_status = 2;
    r.message = e.what();
  }
  check_trial_logs(out, r);
  r.torque_zero_after_s = torque_zero_after(out / "truth.csv", joints, r.fault_at_s, &r.max_contact_force_after_n);
  const LogFileTail truth = read_log_file_tail((out / "truth.csv").string(), true);
  const std::string t_end = csv_cell(truth.header, truth.last_row, "t_s");
  double truth_end_s = -1.0;
  try {
    truth_end_s = t_end.empty() ? -1.0 : std::stod(t_end);
  } catch (const std::exception&) {
  }
  // A drive whose command the truth shows at zero needs no EMCY: the truth
  // can end (lockstep: the last SYNC) before another drive's fault EMCY.
  r.drives_faulted_after_s = drives_faulted_after(out / "bus.log", drive_node_ids, fault_wall_s,
                                                  torque_zero_after_per_drive(out / "truth.csv", joints, r.fault_at_s,
                                                                              nullptr));
  r.verdict = judge(r, torque_off_bound_s, scenario.plant_grace_margin_s, truth_end_s, force_limit_n);
  r.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  return r;
}

}  // namespace hil::runner
