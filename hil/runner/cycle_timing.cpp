#include "hil/runner/cycle_timing.hpp"

#include <cmath>
#include <regex>
#include <stdexcept>

#include "hil/lib/json_text.hpp"

namespace hil::runner {
namespace {

double mean(const std::vector<double>& x) {
  if (x.empty()) return std::nan("");
  double sum = 0.0;
  for (double v : x) sum += v;
  return sum / static_cast<double>(x.size());
}

}  // namespace

std::optional<double> plant_physics_per_period_s(const std::string& plant_log) {
  static const std::regex line(R"(physics per period: mean ([0-9]+(\.[0-9]*)?) ms)");
  std::smatch m;
  if (!std::regex_search(plant_log, m, line)) return std::nullopt;
  return std::stod(m[1].str()) * 1e-3;
}

CycleTiming cycle_timing(const CsvTable& ctl, const std::string& plant_log) {
  const auto& wall_s = ctl.numbers("wall_s");
  CycleTiming t;
  t.cycles = static_cast<long>(wall_s.size());
  // wall_s is taken after each cycle's RPDOs; in lockstep the next SYNC
  // follows at once, so its mean step is the SYNC-to-SYNC time.
  t.wall_per_cycle_us = wall_s.size() >= 2
                            ? (wall_s.back() - wall_s.front()) * 1e6 / static_cast<double>(wall_s.size() - 1)
                            : std::nan("");
  t.law_per_cycle_us = mean(ctl.numbers("compute_us"));
  t.sync_to_rpdo_us = mean(ctl.numbers("cycle_us"));
  const auto physics_s = plant_physics_per_period_s(plant_log);
  t.plant_physics_per_cycle_us = physics_s ? *physics_s * 1e6 : std::nan("");
  return t;
}

std::string cycle_timing_json(const CycleTiming& t) {
  return "\"cycle_timing\": {\"cycles_timed\": " + std::to_string(t.cycles) +
         ", \"wall_per_cycle_us\": " + json_number(t.wall_per_cycle_us) +
         ", \"plant_physics_per_cycle_us\": " + json_number(t.plant_physics_per_cycle_us) +
         ", \"law_per_cycle_us\": " + json_number(t.law_per_cycle_us) +
         ", \"communication_per_cycle_us\": " + json_number(t.communication_per_cycle_us()) +
         ", \"sync_to_rpdo_us\": " + json_number(t.sync_to_rpdo_us) + "}";
}

std::string with_cycle_timing(const std::string& summary_json, const CycleTiming& t) {
  const auto close = summary_json.find_last_of('}');
  const auto last = summary_json.find_last_not_of(" \n\r\t", close == std::string::npos ? 0 : close - 1);
  if (close == std::string::npos || last == std::string::npos)
    throw std::runtime_error("summary.json: no closing brace to add cycle_timing before");
  const char* separator = summary_json[last] == '{' ? "\n  " : ",\n  ";
  return summary_json.substr(0, last + 1) + separator + cycle_timing_json(t) + "\n" + summary_json.substr(close);
}

}  // namespace hil::runner
