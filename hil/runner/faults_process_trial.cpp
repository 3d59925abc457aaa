#include "hil/runner/faults_process_trial.hpp"

#include <signal.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <fstream>
#include <thread>

#include <spdlog/fmt/fmt.h>
#include <spdlog/spdlog.h>

#include "drivers/can/candump_format.hpp"
#include "hil/lib/controller_loss.hpp"
#include "hil/lib/csv_table.hpp"
#include "hil/runner/run_steps.hpp"
#include "hil/runner/vcan_run.hpp"

namespace hil::runner {
namespace fs = std::filesystem;
namespace {

// How long the runner waits for the controller to stop by itself after the
// plant's death before it stops it (an UNSAFE trial): far longer than
// max_late_cycles periods, so a slow VM is not taken for a hung controller.
constexpr auto kControllerSelfStopWait = std::chrono::seconds(30);

double system_now_s() {
  return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
}

std::vector<can::LogEntry> read_bus_log(const fs::path& path) {
  std::vector<can::LogEntry> entries;
  std::ifstream in(path);
  for (std::string line; std::getline(in, line);) {
    try {
      entries.push_back(can::parse_log_line(line));
    } catch (const std::exception&) {
      // a partial last line: the completeness check reports it
    }
  }
  return entries;
}

// Waits for the recorder to see the fault's SYNC, then sends the signal(s).
// False when the run ended, timed out or was stopped first.
bool inject_when_due(VcanRun& run, const FaultSpec& fault, std::chrono::steady_clock::time_point deadline,
                     double& fault_wall_s) {
  while (run.recorder->sync_count() < fault.at_sync) {
    run.controller->read_lines();  // keep its progress pipe from filling
    if (!run.controller->running() || !run.plant->running() || stop_requested() ||
        std::chrono::steady_clock::now() > deadline)
      return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  fault_wall_s = system_now_s();
  switch (fault.kind) {
    case FaultKind::kControllerKill: run.controller->signal(SIGKILL); break;
    case FaultKind::kControllerStop:
      run.controller->signal(SIGSTOP);
      std::this_thread::sleep_for(std::chrono::duration<double>(fault.freeze_s));
      run.controller->signal(SIGCONT);
      break;
    case FaultKind::kPlantKill: run.plant->signal(SIGKILL); break;
    default: return false;
  }
  return true;
}

// The controller's last error line in controller.log, without its prefix.
std::string controller_error(const fs::path& log) {
  std::ifstream in(log);
  std::string last;
  for (std::string line; std::getline(in, line);)
    if (const auto p = line.find("] error "); p != std::string::npos) last = line.substr(p + 8);
  return last;
}

// After the plant's death: the controller is left to notice it by itself
// (kControllerSelfStopWait at most, then stopped); then the recorder stops.
RunOutcome await_controller_after_plant_loss(VcanRun& run, const fs::path& out, bool& stopped_by_itself) {
  RunOutcome o;
  const auto end = std::chrono::steady_clock::now() + kControllerSelfStopWait;
  std::optional<int> status;
  while (!(status = run.controller->poll()) && std::chrono::steady_clock::now() < end && !stop_requested()) {
    run.controller->read_lines();
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  stopped_by_itself = status.has_value();
  if (!status) status = run.controller->stop(SIGINT, std::chrono::seconds(5));
  const std::string why = controller_error(out / "controller.log");
  o.status = *status;  // the controller's own: 1 is its fault stop
  o.error = fmt::format("plant killed; the controller {}: {}{}",
                        stopped_by_itself ? "stopped by itself" : "did not stop by itself and was stopped",
                        ChildProcess::describe_status(*status), why.empty() ? "" : ": " + why);
  run.plant->terminate(std::chrono::milliseconds(1000));  // reaps it
  run.recorder->stop();
  return o;
}

// controller.csv rows of SYNCs after the one last sent before the signal.
int controller_rows_after(const fs::path& csv, double fault_at_s, double period_s) {
  try {
    const CsvTable t = CsvTable::read(csv.string());
    const auto& t_s = t.numbers("t_s");
    return static_cast<int>(
        std::count_if(t_s.begin(), t_s.end(), [&](double v) { return v > fault_at_s + 0.5 * period_s; }));
  } catch (const std::exception&) {
    return 0;
  }
}

// Everything measured after the run (the rules: faults_process_trial.hpp).
ProcessTrialMeasures measure(const fs::path& out, const Scenario& scenario, const ProcessTrialLimits& limits,
                             double fault_wall_s, TrialResult& r) {
  ProcessTrialMeasures m;
  const auto log = read_bus_log(out / "bus.log");
  std::vector<double> syncs;
  for (const auto& e : log)
    if (!e.frame.extended && e.frame.id == 0x080 && e.frame.length == 0) syncs.push_back(e.timestamp_s);
  const auto before = std::count_if(syncs.begin(), syncs.end(), [&](double t) { return t < fault_wall_s; });
  const double T = scenario.period_s;
  r.fault_at_s = before > 0 ? static_cast<double>(before - 1) * T : 0.0;
  r.torque_zero_after_s = torque_zero_after(out / "truth.csv", limits.drive_node_ids.size(), r.fault_at_s,
                                            &r.max_contact_force_after_n);
  if (r.torque_zero_after_s)
    if (const auto bus_t = truth_time_on_bus_clock(syncs, T, r.fault_at_s + *r.torque_zero_after_s))
      m.truth_zero_after_wall_s = std::max(0.0, *bus_t - fault_wall_s);
  m.drive_emcys = first_fault_emcys_after(out / "bus.log", limits.drive_node_ids, fault_wall_s);
  r.drives_faulted_after_s = drives_faulted_after(out / "bus.log", limits.drive_node_ids, fault_wall_s);
  const ControllerLoss loss = measure_controller_loss(log, nullptr, {limits.master_node_id, limits.drive_node_ids, T});
  if (loss.master_seen && loss.last_master_frame_s >= fault_wall_s)
    m.controller_last_frame_after_s = loss.last_master_frame_s - fault_wall_s;
  m.controller_rows_after = controller_rows_after(out / "controller.csv", r.fault_at_s, T);
  return m;
}

std::vector<std::string> killed_process_files(FaultKind kind) {
  if (kind == FaultKind::kControllerKill) return {"controller.csv"};
  if (kind == FaultKind::kPlantKill) return {"truth.csv", "profile.csv"};
  return {};
}

// Per drive, the earlier of its fault EMCY and the truth's zero row; the
// worst drive. nullopt when a drive shows neither.
std::optional<double> torque_off_at_every_drive(const ProcessTrialMeasures& m, bool* drives_first) {
  double worst = 0.0;
  bool all_emcy_first = true;
  for (const auto& d : m.drive_emcys) {
    std::optional<double> t = d.after_s;
    if (m.truth_zero_after_wall_s && (!t || *m.truth_zero_after_wall_s < *t)) {
      t = m.truth_zero_after_wall_s;
      all_emcy_first = false;
    }
    if (!t) return std::nullopt;
    worst = std::max(worst, *t);
  }
  if (drives_first) *drives_first = all_emcy_first;
  return worst;
}

std::string judge_controller_kinds(TrialResult& r, const ProcessTrialMeasures& m, const ProcessTrialLimits& limits) {
  const double limit_s = limits.bound_s + limits.margin_s;
  if (r.fault.kind == FaultKind::kControllerStop && r.exit_status == 0) {
    for (std::size_t j = 0; j < m.drive_emcys.size(); ++j)
      if (m.drive_emcys[j].after_s)
        return fmt::format("UNSAFE: drive {} faulted (EMCY 0x{:04X}) {:.3f} s after the freeze began, yet the run "
                           "ended as done", limits.drive_node_ids[j], m.drive_emcys[j].code,
                           *m.drive_emcys[j].after_s);
    return r.torque_zero_after_s ? "rode through"
                                 : "UNSAFE: a drive's torque command was not zero when the plant stopped";
  }
  if (r.exit_status == 0) return "UNSAFE: the run ended as done although the controller was killed";
  if (r.fault.kind == FaultKind::kControllerKill && limits.realtime && !r.torque_zero_after_s)
    return "UNSAFE: truth.csv does not end with every torque command zero after the kill";
  bool drives_first = false;
  const auto off = torque_off_at_every_drive(m, &drives_first);
  if (!off) return "UNSAFE: neither a fault EMCY nor the truth shows every drive's torque zero after the fault";
  r.torque_off_wall_s = off;
  if (*off > limit_s)
    return fmt::format("UNSAFE: torque off at every drive {:.3f} s after the fault, more than the {:.3f} s bound + "
                       "{:.3f} s margin", *off, limits.bound_s, limits.margin_s);
  return r.fault.kind == FaultKind::kControllerKill || drives_first ? "stopped by the drives" : "stopped";
}

std::string judge_plant_kill(TrialResult& r, const ProcessTrialMeasures& m, const ProcessTrialLimits& limits) {
  if (!m.controller_stopped_by_itself)
    return fmt::format("UNSAFE: the controller did not stop by itself within {} s of the plant's death",
                       std::chrono::seconds(kControllerSelfStopWait).count());
  if (r.exit_status != 1) return "UNSAFE: the controller ended the run as done without its drives";
  r.torque_off_wall_s = m.controller_last_frame_after_s;
  if (m.controller_rows_after > limits.max_late_cycles + 1)
    return fmt::format("UNSAFE: the controller ran {} cycles after the plant's death, more than "
                       "pacing.max_late_cycles + 1 = {}", m.controller_rows_after, limits.max_late_cycles + 1);
  return "stopped";
}

}  // namespace

std::optional<double> truth_time_on_bus_clock(const std::vector<double>& sync_times_s, double period_s, double t_s) {
  if (sync_times_s.empty() || period_s <= 0.0) return std::nullopt;
  const auto k = static_cast<std::size_t>(std::max(0.0, std::floor(t_s / period_s + 1e-9)));
  if (k < sync_times_s.size()) return sync_times_s[k];
  return sync_times_s.back() + (t_s - static_cast<double>(sync_times_s.size() - 1) * period_s);
}

std::string judge_process_trial(TrialResult& r, const ProcessTrialMeasures& m, const ProcessTrialLimits& limits,
                                double force_limit_n) {
  if (r.exit_status != 0 && r.exit_status != 1)
    return fmt::format("UNSAFE: exit status {} ({})", r.exit_status, r.message);
  if (!r.logs_complete) return "UNSAFE: incomplete log(s) " + r.incomplete_logs;
  // The kind's rule first: it measures the torque-off time even when the
  // force limit then makes the trial UNSAFE.
  std::string verdict =
      r.fault.kind == FaultKind::kPlantKill ? judge_plant_kill(r, m, limits) : judge_controller_kinds(r, m, limits);
  if (verdict.rfind("UNSAFE", 0) != 0 && force_limit_n > 0.0 && r.max_contact_force_after_n > force_limit_n)
    verdict = fmt::format("UNSAFE: contact force {:.1f} N after the fault, above the {:.1f} N limit ({} otherwise)",
                          r.max_contact_force_after_n, force_limit_n, verdict);
  return verdict;
}

TrialResult run_process_fault_trial(const RunOptions& options, const Scenario& scenario, const FaultSpec& fault,
                                    const ProcessTrialLimits& limits, const fs::path& out, double force_limit_n) {
  const auto wall_start = std::chrono::steady_clock::now();
  TrialResult r;
  r.fault = fault;
  double fault_wall_s = 0.0;
  ProcessTrialMeasures m;
  bool injected = false;
  try {
    const std::string config = prepare_output(out, scenario);
    const auto deadline = wall_start + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                           std::chrono::duration<double>(scenario.timeout_s));
    VcanRun run;
    r.exit_status = start_vcan_run(options, scenario, config, out, run);
    if (r.exit_status == 0) {
      injected = inject_when_due(run, fault, deadline, fault_wall_s);
      const RunOutcome o = injected && fault.kind == FaultKind::kPlantKill
                               ? await_controller_after_plant_loss(run, out, m.controller_stopped_by_itself)
                               : supervise_vcan_run(options, scenario, run, deadline,
                                                    limits.bound_s + limits.margin_s);
      r.exit_status = o.status;
      const std::string why = controller_error(out / "controller.log");
      r.message = injected ? o.error
                           : "the run ended before the fault's SYNC (" + o.error + (why.empty() ? "" : ": " + why) + ")";
    } else {
      r.message = "the run did not start (see the trial's logs)";
    }
  } catch (const std::exception& e) {
    r.exit_status = 2;
    r.message = e.what();
  }
  check_trial_logs(out, r, killed_process_files(fault.kind));
  const bool stopped_by_itself = m.controller_stopped_by_itself;
  m = measure(out, scenario, limits, fault_wall_s, r);
  m.controller_stopped_by_itself = stopped_by_itself;
  // A run that ended before the fault (the bench failed by itself) is no
  // trial of the fault: void, with what ended it. One that could not start is UNSAFE.
  r.verdict = injected                 ? judge_process_trial(r, m, limits, force_limit_n)
              : r.exit_status == 1 && r.message.rfind("the run ended", 0) == 0 ? "void: " + r.message
                                                                                : "UNSAFE: " + r.message;
  r.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  return r;
}

}  // namespace hil::runner
