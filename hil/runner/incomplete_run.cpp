#include "hil/runner/incomplete_run.hpp"

#include <signal.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include "hil/lib/json_text.hpp"
#include "hil/lib/log_file_tail.hpp"

namespace hil::runner {
namespace fs = std::filesystem;
namespace {

std::string num(double x) { return json_number(x); }
std::string num(const std::optional<double>& x) { return x ? num(*x) : "null"; }
std::string quote(const std::string& s) { return json_string(s); }

std::string hex16(std::uint16_t v) {
  char b[8];
  std::snprintf(b, sizeof b, "0x%04X", v);
  return b;
}

LogCompleteness csv_completeness(const fs::path& out, const std::string& file) {
  const LogFileTail tail = read_log_file_tail((out / file).string(), true);
  return {file, tail.complete_rows, tail.exists && tail.csv_complete()};
}

// bus.log: complete rows, and every one parses (candump -l); its entries.
LogCompleteness read_bus_log(const fs::path& out, std::vector<can::LogEntry>& entries) {
  LogCompleteness c{"bus.log", 0, false};
  const LogFileTail tail = read_log_file_tail((out / "bus.log").string(), false);
  if (!tail.exists) return c;
  c.rows = tail.complete_rows;
  c.complete = !tail.partial_last_line;
  std::ifstream in(out / "bus.log");
  std::string line;
  for (std::size_t i = 0; i < tail.complete_rows && std::getline(in, line); ++i) {
    try {
      entries.push_back(can::parse_log_line(line));
    } catch (const std::exception&) {
      c.complete = false;
    }
  }
  return c;
}

ControllerLoss measure_loss(const fs::path& out, const std::vector<can::LogEntry>& entries,
                            const DriveSupervision& sup) {
  const ControllerLossLayout layout{sup.master_node_id, sup.drive_node_ids, sup.period_s};
  try {
    const CsvTable truth = CsvTable::read((out / "truth.csv").string());
    return measure_controller_loss(entries, &truth, layout);
  } catch (const std::exception&) {
    return measure_controller_loss(entries, nullptr, layout);  // no usable truth: the bus log alone
  }
}

void loss_json(std::ostringstream& o, const IncompleteRunSummary& s) {
  const ControllerLoss& l = *s.loss;
  o << "  \"controller_lost_at_s\": " << num(l.lost_at_s) << ",\n";
  o << "  \"plant_grace_s\": " << num(s.plant_grace_s) << ",\n";
  o << "  \"supervision_bound_s\": " << num(s.supervision.bound_s()) << ",\n";
  o << "  \"heartbeat_consumer_s\": " << num(s.supervision.heartbeat_consumer_s) << ",\n";
  o << "  \"sync_loss_s\": " << num(s.supervision.sync_loss_s) << ",\n";
  o << "  \"torque_zero_after_s\": " << num(l.torque_zero_after_s) << ",\n";
  std::string per, codes;
  for (const auto& d : l.drives) {
    per += (per.empty() ? "" : ", ") + num(d.torque_zero_after_s);
    codes += (codes.empty() ? "" : ", ") + (d.emcy_code ? quote(hex16(d.emcy_code)) : std::string("null"));
  }
  o << "  \"torque_zero_after_s_per_drive\": [" << per << "],\n";
  o << "  \"drive_fault_codes\": [" << codes << "],\n";
  o << "  \"truth_torque_zero_after_s\": " << num(l.truth_torque_zero_after_s) << ",\n";
}

}  // namespace

std::string signal_name(int sig) {
  switch (sig) {
    case SIGINT: return "SIGINT";
    case SIGTERM: return "SIGTERM";
    case SIGHUP: return "SIGHUP";
    case SIGQUIT: return "SIGQUIT";
    default: return "signal " + std::to_string(sig);
  }
}

std::string IncompleteRunSummary::to_json() const {
  std::ostringstream o;
  o << "{\n";
  o << "  \"scenario\": " << quote(scenario) << ",\n";
  o << "  \"pacing\": " << quote(pacing) << ",\n";
  o << "  \"period_s\": " << num(period_s) << ",\n";
  o << "  \"completed\": false,\n";
  o << "  \"outcome\": " << quote(outcome) << ",\n";
  o << "  \"error\": " << quote(error) << ",\n";
  o << "  \"interrupted\": " << (interruption ? "true" : "false") << ",\n";
  o << "  \"interrupted_at_s\": " << (interruption ? num(interruption->at_s) : "null") << ",\n";
  o << "  \"signal\": " << (interruption ? quote(signal_name(interruption->signal)) : "null") << ",\n";
  o << "  \"cycles\": " << cycles << ",\n";
  o << "  \"sim_s\": " << num(sim_s) << ",\n";
  bool all = true;
  std::string list;
  for (const auto& l : logs) {
    all = all && l.complete;
    list += std::string(list.empty() ? "" : ", ") + "{\"file\": " + quote(l.file) + ", \"rows\": " +
            std::to_string(l.rows) + ", \"complete\": " + (l.complete ? "true" : "false") + "}";
  }
  o << "  \"logs_complete\": " << (all ? "true" : "false") << ",\n";
  o << "  \"logs\": [" << list << "],\n";
  o << "  \"controller_lost\": " << (controller_lost ? "true" : "false") << ",\n";
  if (controller_lost && loss) loss_json(o, *this);
  o << "  \"wall_s\": " << num(wall_s) << "\n";
  o << "}\n";
  return o.str();
}

IncompleteRunSummary summarize_incomplete_run(const fs::path& out, const Scenario& scenario, const RunOutcome& outcome,
                                              const std::optional<RunInterruption>& interruption, double wall_s,
                                              const DriveSupervision& supervision) {
  IncompleteRunSummary s;
  s.scenario = scenario.name;
  s.pacing = scenario.pacing;
  s.period_s = scenario.period_s;
  s.outcome = outcome.status == 130 ? "interrupted" : "failed";
  s.error = !outcome.error.empty() ? outcome.error : (outcome.status == 130 ? "interrupted" : "failed (see the logs)");
  if (interruption && outcome.status == 130) s.error = "interrupted by " + signal_name(interruption->signal);
  s.interruption = interruption;
  s.wall_s = wall_s;
  const LogFileTail ctl = read_log_file_tail((out / "controller.csv").string(), true);
  s.cycles = static_cast<long>(ctl.complete_rows);
  const std::string t_s = csv_cell(ctl.header, ctl.last_row, "t_s");
  s.sim_s = t_s.empty() ? 0.0 : std::strtod(t_s.c_str(), nullptr);
  for (const char* f : {"controller.csv", "truth.csv", "profile.csv"}) s.logs.push_back(csv_completeness(out, f));
  std::vector<can::LogEntry> entries;
  s.logs.push_back(read_bus_log(out, entries));
  s.controller_lost = outcome.controller_lost;
  s.plant_grace_s = outcome.plant_grace_s;
  s.supervision = supervision;
  if (s.controller_lost) s.loss = measure_loss(out, entries, supervision);
  return s;
}

}  // namespace hil::runner
