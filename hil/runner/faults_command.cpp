#include "hil/runner/faults_command.hpp"

#include <algorithm>
#include <cmath>
#include <ctime>
#include <filesystem>
#include <fstream>

#include <spdlog/fmt/fmt.h>
#include <spdlog/spdlog.h>

#include "hil/controller/controller_config.hpp"
#include "hil/controller/controller_session.hpp"
#include "hil/runner/drive_supervision.hpp"
#include "hil/runner/faults_process_trial.hpp"
#include "hil/runner/loopback_run.hpp"
#include "hil/runner/run_steps.hpp"
#include "hil/runner/vcan_run.hpp"

namespace hil::runner {
namespace fs = std::filesystem;
namespace {

// What every trial of the campaign shares.
struct Campaign {
  RunOptions run;
  Scenario scenario;
  fs::path out;
  TaskSyncs task;
  hil::cell::DeviceList devices;
  double bound_s = 0.0;
  std::vector<FaultKind> kinds;
  bool processes = false;      ///< --bus vcan: the process kinds
  ProcessTrialLimits limits;   ///< what a process trial is judged against
};

std::string csv_field(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string q = "\"";
  for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

std::string seconds_or_dash(const std::optional<double>& s) { return s ? fmt::format("{:.3f}", *s) : "-"; }

std::string kind_names(const std::vector<FaultKind>& kinds) {
  std::string known;
  for (FaultKind f : kinds) known += std::string(known.empty() ? "" : ", ") + to_string(f);
  return known;
}

// The kinds asked for (every kind of the bus when none); throws naming a
// bad one, and a kind that needs the other bus with the option to give.
std::vector<FaultKind> parse_kinds(const std::vector<std::string>& names, bool processes) {
  if (names.empty()) return processes ? process_fault_kinds() : in_process_fault_kinds();
  std::vector<FaultKind> kinds;
  for (const auto& n : names) {
    const auto k = fault_kind(n);
    if (!k)
      throw std::invalid_argument("--kinds " + n + ": unknown fault kind; the kinds are " +
                                  kind_names(in_process_fault_kinds()) + " (in process, --bus loopback) and " +
                                  kind_names(process_fault_kinds()) + " (processes, --bus vcan)");
    if (is_process_kind(*k) && !processes)
      throw std::invalid_argument("--kinds " + n + ": a signal to the controller or plant process needs them as "
                                  "processes: add --bus vcan [--can IFACE] (in the VM: tools/vcan-vm --ifaces vcan0 "
                                  "-- build/bin/hil faults ... --bus vcan)");
    if (!is_process_kind(*k) && processes)
      throw std::invalid_argument("--kinds " + n + ": this kind is injected on the in-process bus: run it without "
                                  "--bus vcan (the process kinds are " + kind_names(process_fault_kinds()) + ")");
    kinds.push_back(*k);
  }
  return kinds;
}

// What a process trial is held to: the drives' supervision and the
// controller's tolerance of late feedback, as the controller configures them.
ProcessTrialLimits process_limits(const std::string& config, const Scenario& scenario,
                                  const controller::ControllerProgramConfig& cfg) {
  const DriveSupervision sup = drive_supervision_of(config);
  ProcessTrialLimits l;
  l.master_node_id = sup.master_node_id;
  l.drive_node_ids = sup.drive_node_ids;
  l.bound_s = sup.bound_s();
  l.margin_s = scenario.plant_grace_margin_s;
  l.max_late_cycles = cfg.pacing.max_late_cycles;
  l.realtime = cfg.pacing.realtime;
  return l;
}

// The scenario (lockstep), its output folder, the cell and the task's SYNCs.
int prepare_campaign(const FaultsOptions& opt, Campaign& c) {
  c.processes = opt.bus == "vcan";
  c.run.scenario_path = opt.scenario_path;
  c.run.bus = c.processes ? "vcan" : "loopback";
  c.run.interface = opt.interface;
  // In process: lockstep (the plant's time is the SYNC count: a fault's SYNC
  // is its plant time). Processes: realtime, the drives' own supervision
  // against the wall clock, as on the lab bus (docs/safety.md).
  c.run.pacing = c.processes ? (opt.pacing.empty() ? "realtime" : opt.pacing) : "lockstep";
  c.run.overrides = opt.overrides;
  c.run.report = c.run.progress = false;
  c.run.bin_dir = opt.bin_dir;
  c.run.source_dir = opt.source_dir;
  try {
    if (opt.trials < 1) throw std::invalid_argument(fmt::format("--trials {}: give at least 1", opt.trials));
    if (opt.bus != "loopback" && opt.bus != "vcan")
      throw std::invalid_argument("--bus " + opt.bus + ": expected loopback or vcan");
    if (!opt.pacing.empty() && !c.processes)
      throw std::invalid_argument("--pacing " + opt.pacing + ": the in-process kinds run in lockstep only (their "
                                  "fault windows are counted in SYNCs); --pacing is for --bus vcan");
    if (c.run.pacing != "realtime" && c.run.pacing != "lockstep")
      throw std::invalid_argument("--pacing " + c.run.pacing + ": expected realtime or lockstep");
    c.kinds = parse_kinds(opt.kinds, c.processes);
    c.scenario = prepare_scenario(c.run);
    if (c.processes && !check_vcan_interface(c.run)) return 2;
    c.out = opt.out_dir.empty() ? fs::path("out") / ("faults_" + c.scenario.name) : fs::path(opt.out_dir);
    const std::string config = prepare_output(c.out, c.scenario);
    if ((c.processes ? check_configs_with_programs(c.run, config, c.out) : check_configs_in_process(c.run, config)) != 0)
      return 2;
    const auto cfg = controller::load_controller_config(config);
    const double T = cfg.pacing.period_s;
    const auto task_cycles = static_cast<std::uint64_t>(
        std::ceil((controller::validate_controller_law(cfg) + cfg.pacing.extra_time_s) / T));
    c.task.period_s = T;
    c.task.first_sync = static_cast<std::uint64_t>(cfg.pacing.lockstep_start_sync + cfg.devices.tare_samples);
    c.task.last_sync = c.task.first_sync + task_cycles * 95 / 100;  // a fault late in the task still meets some of it
    c.devices = cfg.devices.list;
    c.bound_s = drive_supervision_of(config).bound_s();
    c.limits = process_limits(config, c.scenario, cfg);
    for (FaultKind k : c.kinds) draw_fault(k, 1, c.task, c.devices);  // refuses a kind the cell cannot have
  } catch (const std::exception& e) {
    spdlog::error("hil faults: {}", e.what());
    return 2;
  }
  return 0;
}

std::string md_row(const KindFigures& f) {
  const std::string trials = f.void_trials ? fmt::format("{} ({} void)", f.trials, f.void_trials)
                                           : std::to_string(f.trials);
  return fmt::format("| {} | {} | {} ({} by the drives) | {} | {} | {}/{} | {} | {} | {:.1f} | {}/{} |\n", f.kind,
                     trials, f.stopped, f.stopped_by_drives, f.rode_through, f.unsafe, f.torque_off_in_bound,
                     f.stopped, seconds_or_dash(f.median_s),
                     seconds_or_dash(f.worst_s), f.max_contact_force_after_n, f.logs_complete,
                     f.trials - f.void_trials);
}

std::string campaign_command(const FaultsOptions& opt) {
  std::string cmd = fmt::format("hil faults {} --trials {} --seed {}", opt.scenario_path, opt.trials, opt.seed);
  if (opt.bus == "vcan") cmd += " --bus vcan --can " + opt.interface;
  if (!opt.pacing.empty()) cmd += " --pacing " + opt.pacing;
  if (!opt.kinds.empty()) {
    cmd += " --kinds ";
    for (std::size_t i = 0; i < opt.kinds.size(); ++i) cmd += (i ? "," : "") + opt.kinds[i];
  }
  if (opt.force_limit_n > 0) cmd += fmt::format(" --force-limit-n {}", opt.force_limit_n);
  return cmd;
}

std::string force_limit_text(const FaultsOptions& opt) {
  return opt.force_limit_n > 0
             ? fmt::format("A contact force above {} N after the fault is UNSAFE whatever the controller did.",
                           opt.force_limit_n)
             : std::string("No contact-force limit (--force-limit-n): forces are reported only.");
}

// The first paragraph of a process campaign's faults.md: how it ran and how
// its columns differ from the in-process campaign's.
std::string process_campaign_intro(const FaultsOptions& opt, const Campaign& c, const std::string& date) {
  return fmt::format(
      "Written by `{}` on {}: {} trial(s) per kind, plant and controller as processes on {} (`hil run`'s vcan run), "
      "{} pacing, each signal sent when the bus recorder has seen a random SYNC of the task (SYNCs {}..{}, "
      "period {} ms); controller_stop freezes the controller for {:.0f}-{:.0f} ms (log-uniform). Limits: the drives' "
      "supervision bound {:.3f} s + {:.3f} s margin (docs/safety.md); pacing.max_late_cycles = {}. Every time is "
      "wall time on the bus log's clock from the signal. \"torque off\": per drive the earlier of its fault EMCY "
      "and the truth's zero-torque row (put on the bus clock by the SYNC of its period), the worst drive; for "
      "plant_kill (the drives die with the plant) it is the controller's last frame, the end of its stop sequence, "
      "after it stopped by itself. \"by the drives\": every drive's EMCY came first. A killed process's own files "
      "are exempt from \"logs complete\" (SIGKILL may cut them mid-row). Rules of the verdicts: "
      "hil/runner/faults_process_trial.hpp; the trials: faults.csv. {}\n\n",
      campaign_command(opt), date, opt.trials, opt.interface, c.run.pacing, c.task.first_sync, c.task.last_sync,
      c.task.period_s * 1e3, kMinFreezeS * 1e3, kMaxFreezeS * 1e3, c.limits.bound_s, c.limits.margin_s,
      c.limits.max_late_cycles, force_limit_text(opt));
}

std::string faults_markdown(const FaultsOptions& opt, const Campaign& c, const std::vector<TrialResult>& trials,
                            const std::vector<std::string>& replays) {
  const std::time_t now = std::time(nullptr);
  char date[32];
  std::strftime(date, sizeof date, "%Y-%m-%d %H:%M UTC", std::gmtime(&now));
  std::string md = fmt::format("# Fault-injection campaign: {}{}\n\n", c.scenario.name,
                               c.processes ? " (process kinds, over vcan)" : "");
  if (c.processes) md += process_campaign_intro(opt, c, date);
  else
    md += fmt::format(
      "Written by `hil faults {} --trials {} --seed {}{}` on {}: {} trial(s) per "
      "kind, each fault at a random SYNC of the task (SYNCs {}..{}, period {} ms), in process over the loopback "
      "bus, lockstep pacing. Torque-off bound: {:.3f} s (the drives' own supervision, max of the heartbeat "
      "consumer time and the SYNC-loss window; docs/safety.md), + {:.3f} s margin for the drives' own EMCYs. "
      "\"stopped\": the controller stopped and truth.csv shows every torque command zero (plant time from the "
      "fault); \"by the drives\": the truth cannot show it (no SYNC reached the plant) and every drive sent a fault "
      "EMCY (bus.log, wall time from the fault's SYNC); \"rode through\": the task ran to its end. Rules of the "
      "verdicts: hil/runner/faults_trial.hpp; the trials: faults.csv. {}\n\n",
      opt.scenario_path, opt.trials, opt.seed,
      opt.force_limit_n > 0 ? fmt::format(" --force-limit-n {}", opt.force_limit_n) : std::string(), date, opt.trials, c.task.first_sync, c.task.last_sync,
      c.task.period_s * 1e3, c.bound_s, c.scenario.plant_grace_margin_s, force_limit_text(opt));
  md += "| kind | trials | stopped | rode through | UNSAFE | torque off within bound (of stopped) | median torque-off "
        "[s] | worst [s] | max contact force after the fault [N] | logs complete |\n"
        "|---|---|---|---|---|---|---|---|---|---|\n";
  for (FaultKind k : c.kinds) md += md_row(kind_figures(to_string(k), trials));
  md += "\n## UNSAFE trials\n\n";
  bool any = false;
  for (std::size_t i = 0; i < trials.size(); ++i) {
    if (trials[i].safe()) continue;
    any = true;
    md += fmt::format("- {} seed {}: {} at t = {:.3f} s: {} (exit {}: {}); replay: `{}`\n", to_string(trials[i].fault.kind),
                      trials[i].fault.seed, trials[i].fault.detail, trials[i].fault_at_s, trials[i].verdict,
                      trials[i].exit_status, trials[i].message, replays[i]);
  }
  if (!any) md += "None.\n";
  std::string voids;
  for (std::size_t i = 0; i < trials.size(); ++i)
    if (trials[i].void_trial())
      voids += fmt::format("- {} seed {}: {}; replay: `{}`\n", to_string(trials[i].fault.kind), trials[i].fault.seed,
                           trials[i].verdict, replays[i]);
  if (!voids.empty()) md += "\n## Void trials (the run ended before the fault: in no figure above)\n\n" + voids;
  return md;
}

void log_trial(const TrialResult& r, int index, int of, const std::string& replay) {
  const auto level = r.safe() ? spdlog::level::info : spdlog::level::err;
  spdlog::log(level, "{} trial {}/{} seed {}: {} at t = {:.3f} s -> {} (torque off after {} s, max contact force {:.1f} N, "
              "exit {}{}{}); replay: {}", to_string(r.fault.kind), index + 1, of, r.fault.seed, r.fault.detail,
              r.fault_at_s, r.verdict, seconds_or_dash(r.torque_off_s()), r.max_contact_force_after_n,
              r.exit_status, r.message.empty() ? "" : ": ", r.message, replay);
}

}  // namespace

KindFigures kind_figures(const std::string& kind, const std::vector<TrialResult>& trials) {
  KindFigures f;
  f.kind = kind;
  std::vector<double> times;
  for (const auto& t : trials) {
    if (kind != to_string(t.fault.kind)) continue;
    ++f.trials;
    if (t.void_trial()) {
      ++f.void_trials;
      continue;
    }
    f.logs_complete += t.logs_complete ? 1 : 0;
    f.max_contact_force_after_n = std::max(f.max_contact_force_after_n, t.max_contact_force_after_n);
    if (!t.safe()) ++f.unsafe;
    if (t.verdict == "rode through") ++f.rode_through;
    if (t.exit_status != 1) continue;
    ++f.stopped;
    if (t.verdict == "stopped by the drives") ++f.stopped_by_drives;
    if (const auto s = t.torque_off_s()) {
      times.push_back(*s);
      if (t.safe()) ++f.torque_off_in_bound;
    }
  }
  if (!times.empty()) {
    std::sort(times.begin(), times.end());
    const std::size_t n = times.size();
    f.median_s = n % 2 ? times[n / 2] : 0.5 * (times[n / 2 - 1] + times[n / 2]);
    f.worst_s = times.back();
  }
  return f;
}

std::string faults_csv(const std::vector<TrialResult>& trials, const std::vector<std::string>& replays) {
  std::string csv = "kind,seed,at_sync,fault_at_s,duration_syncs,detail,exit_status,message,torque_zero_after_s,"
                    "drives_faulted_after_s,max_contact_force_after_n,logs_complete,verdict,wall_s,torque_off_s,replay\n";
  for (std::size_t i = 0; i < trials.size(); ++i) {
    const auto& t = trials[i];
    csv += fmt::format("{},{},{},{:.3f},{},{},{},{},{},{},{:.2f},{},{},{:.2f},{},{}\n", to_string(t.fault.kind),
                       t.fault.seed, t.fault.at_sync, t.fault_at_s, t.fault.duration_syncs, csv_field(t.fault.detail),
                       t.exit_status, csv_field(t.message),
                       t.torque_zero_after_s ? fmt::format("{:.3f}", *t.torque_zero_after_s) : "",
                       t.drives_faulted_after_s ? fmt::format("{:.3f}", *t.drives_faulted_after_s) : "",
                       t.max_contact_force_after_n, t.logs_complete ? 1 : 0, csv_field(t.verdict), t.wall_s,
                       t.torque_off_s() ? fmt::format("{:.3f}", *t.torque_off_s()) : "", csv_field(i < replays.size() ? replays[i] : ""));
  }
  return csv;
}

std::string replay_command(const FaultsOptions& opt, const TrialResult& trial) {
  std::string cmd = fmt::format("build/bin/hil faults {} --kinds {} --trial-seed {}", opt.scenario_path,
                                to_string(trial.fault.kind), trial.fault.seed);
  if (opt.force_limit_n > 0) cmd += fmt::format(" --force-limit-n {}", opt.force_limit_n);
  if (opt.bus == "vcan") cmd += " --bus vcan --can " + opt.interface;
  if (!opt.pacing.empty()) cmd += " --pacing " + opt.pacing;
  for (const auto& o : opt.overrides) cmd += " --set '" + o + "'";
  return cmd + " --keep";
}

int run_faults(const FaultsOptions& opt) {
  Campaign c;
  if (const int status = prepare_campaign(opt, c); status != 0) return status;
  const int per_kind = opt.trial_seed ? 1 : opt.trials;
  std::vector<TrialResult> trials;
  std::vector<std::string> replays;
  for (FaultKind kind : c.kinds) {
    for (int i = 0; i < per_kind && !stop_requested(); ++i) {
      const std::uint64_t seed = opt.trial_seed ? *opt.trial_seed : trial_seed(opt.seed, kind, i);
      const FaultSpec fault = draw_fault(kind, seed, c.task, c.devices);
      const fs::path dir = c.out / fmt::format("{}_{:03d}", to_string(kind), i);
      trials.push_back(c.processes ? run_process_fault_trial(c.run, c.scenario, fault, c.limits, dir, opt.force_limit_n)
                                   : run_fault_trial(c.run, c.scenario, fault, c.devices.drive_node_ids(), c.bound_s,
                                                     dir, opt.force_limit_n));
      replays.push_back(replay_command(opt, trials.back()));
      log_trial(trials.back(), i, per_kind, replays.back());
      std::error_code ec;
      if (trials.back().safe() && !trials.back().void_trial() && !opt.keep) fs::remove_all(dir, ec);
      // After every trial: a campaign cut short (the VM's timeout) keeps what it measured.
      std::ofstream(c.out / "faults.csv") << faults_csv(trials, replays);
      std::ofstream(c.out / "faults.md") << faults_markdown(opt, c, trials, replays);
    }
  }
  std::ofstream(c.out / "faults.csv") << faults_csv(trials, replays);
  std::ofstream(c.out / "faults.md") << faults_markdown(opt, c, trials, replays);
  spdlog::info("{} trials: {} and {}", trials.size(), (c.out / "faults.md").string(), (c.out / "faults.csv").string());
  if (stop_requested()) return 130;
  bool measured = true;  // a kind whose every trial was void measured nothing: the campaign fails
  for (FaultKind k : c.kinds) {
    const KindFigures f = kind_figures(to_string(k), trials);
    if (f.trials > 0 && f.void_trials == f.trials) {
      spdlog::error("every {} trial was void (the run ended before its fault): nothing was measured", to_string(k));
      measured = false;
    }
  }
  return measured && std::all_of(trials.begin(), trials.end(), [](const TrialResult& t) { return t.safe(); }) ? 0 : 1;
}

}  // namespace hil::runner
