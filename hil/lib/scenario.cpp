#include "hil/lib/scenario.hpp"

#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

namespace hil::runner {
namespace {

const std::set<std::string> kSections = {"scenario", "robot",      "tool",   "workpiece",
                                         "process",  "trajectory", "controller", "pacing",
                                         "devices",  "plant",      "measure"};

double number(const toml::table& t, const std::string& section, const std::string& key,
              double fallback, const std::string& file) {
  const auto* s = t[section].as_table();
  if (!s) return fallback;
  const auto node = (*s)[key];
  if (!node) return fallback;
  if (auto v = node.value<double>()) return *v;
  throw ScenarioError(file + ": " + section + "." + key + " must be a number");
}

std::string text(const toml::table& t, const std::string& section, const std::string& key,
                 const std::string& fallback, const std::string& file) {
  const auto* s = t[section].as_table();
  if (!s) return fallback;
  const auto node = (*s)[key];
  if (!node) return fallback;
  if (auto v = node.value<std::string>()) return *v;
  throw ScenarioError(file + ": " + section + "." + key + " must be a string");
}

void check_keys(const toml::table& t, const std::string& section,
                const std::set<std::string>& known, const std::string& file) {
  const auto* s = t[section].as_table();
  if (!s) return;
  for (const auto& [k, v] : *s) {
    if (!known.count(std::string(k.str()))) {
      std::string list;
      for (const auto& n : known) list += (list.empty() ? "" : ", ") + n;
      throw ScenarioError(file + ": unknown key " + section + "." + std::string(k.str()) +
                          " (known: " + list + ")");
    }
  }
}

}  // namespace

Scenario Scenario::load(const std::string& path) {
  Scenario s;
  s.path = path;
  try {
    s.table = toml::parse_file(path);
  } catch (const toml::parse_error& e) {
    std::ostringstream o;
    o << path << ":" << e.source().begin.line << ":" << e.source().begin.column << ": "
      << e.description();
    throw ScenarioError(o.str());
  }
  s.check_and_extract();
  return s;
}

void Scenario::check_and_extract() {
  for (const auto& [k, v] : table) {
    const std::string key(k.str());
    if (!kSections.count(key)) {
      std::string list;
      for (const auto& n : kSections) list += (list.empty() ? "" : ", ") + n;
      throw ScenarioError(path + ": unknown section [" + key + "] (known: " + list + ")");
    }
    if (!v.is_table()) throw ScenarioError(path + ": '" + key + "' must be a [section]");
  }
  check_keys(table, "scenario", {"name", "description", "timeout_s"}, path);
  check_keys(table, "measure",
             {"impact_window_s", "steady_after_s", "steady_end_margin_s", "contact_on_n",
              "contact_off_n", "bounce_gap_m", "bitrate_bps"},
             path);
  name = text(table, "scenario", "name", std::filesystem::path(path).stem().string(), path);
  timeout_s = number(table, "scenario", "timeout_s", 600.0, path);
  pacing = text(table, "pacing", "mode", "lockstep", path);
  if (pacing != "lockstep" && pacing != "realtime")
    throw ScenarioError(path + ": pacing.mode = \"" + pacing +
                        "\" (expected \"lockstep\" or \"realtime\")");
  period_s = number(table, "pacing", "period_s", 0.004, path);
  if (!(period_s > 0.0)) throw ScenarioError(path + ": pacing.period_s must be > 0");
  measure.period_s = period_s;
  measure.impact_window_s = number(table, "measure", "impact_window_s", 1.0, path);
  measure.steady_after_s = number(table, "measure", "steady_after_s", 1.0, path);
  measure.steady_end_margin_s = number(table, "measure", "steady_end_margin_s", 0.2, path);
  measure.contact_on_n = number(table, "measure", "contact_on_n", 2.0, path);
  measure.contact_off_n = number(table, "measure", "contact_off_n", 0.5, path);
  measure.bounce_gap_m = number(table, "measure", "bounce_gap_m", 1e-5, path);
  if (!(measure.bounce_gap_m >= 0.0)) throw ScenarioError(path + ": measure.bounce_gap_m must be >= 0");
  measure.bitrate_bps = number(table, "measure", "bitrate_bps", 1e6, path);
  if (measure.contact_off_n >= measure.contact_on_n)
    throw ScenarioError(path + ": measure.contact_off_n must be below measure.contact_on_n");
  measure.f_nd_n = number(table, "controller", "f_nd_n", 45.0, path);
}

void Scenario::set(const std::string& dotted, const std::string& value) {
  const auto dot = dotted.find('.');
  if (dot == std::string::npos || dot == 0 || dot + 1 == dotted.size())
    throw ScenarioError("override '" + dotted + "': expected section.key");
  const std::string section = dotted.substr(0, dot), key = dotted.substr(dot + 1);
  if (!kSections.count(section))
    throw ScenarioError("override '" + dotted + "': unknown section [" + section + "]");
  toml::table parsed;
  try {
    parsed = toml::parse("v = " + value);
  } catch (const toml::parse_error& e) {
    throw ScenarioError("override " + dotted + " = " + value + ": not a TOML value (" +
                        std::string(e.description()) + "); strings need quotes");
  }
  if (!table[section]) table.insert(section, toml::table{});
  table[section].as_table()->insert_or_assign(key, *parsed["v"].node());
  check_and_extract();
}

void Scenario::write(const std::string& out) const {
  std::ofstream f(out);
  if (!f) throw ScenarioError("cannot write " + out);
  f << "# effective scenario (after overrides) of " << path << "\n" << table << "\n";
}

}  // namespace hil::runner
