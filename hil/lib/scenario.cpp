#include "hil/lib/scenario.hpp"

#include "drivers/cell/device_list_reader.hpp"

#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "drivers/config/toml_file.hpp"
#include "drivers/config/toml_section.hpp"

namespace hil::runner {
namespace {

const std::set<std::string> kSections = {"scenario", "robot",      "tool",       "workpiece",     "process",
                                         "trajectory", "controller", "control_model", "pacing", "devices",
                                         "plant",    "measure"};

// The strict section reader the plant and the controller use.
using Section = hil::config::TomlSection<ScenarioError>;

}  // namespace

Scenario Scenario::load(const std::string& path) {
  Scenario s;
  s.path = path;
  s.table = hil::config::load_toml<ScenarioError>(path);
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
  // [scenario] and [measure] are the runner's (every key checked); of the
  // controller's [pacing] and [controller] it reads only what it needs.
  const Section sc(table, "scenario", path, {"name", "description", "timeout_s", "plant_grace_margin_s"});
  const Section ms(table, "measure", path,
                   {"impact_window_s", "steady_after_s", "steady_end_margin_s", "contact_on_n", "contact_off_n",
                    "bounce_gap_m", "bitrate_bps"});
  const Section pc(table, "pacing", path, false);
  const Section ctl(table, "controller", path, false);
  name = sc.text("name", std::filesystem::path(path).stem().string(), {});
  sc.text("description", "", {});  // free text, but it must be a string
  timeout_s = sc.number("timeout_s", timeout_s);
  plant_grace_margin_s = sc.non_negative("plant_grace_margin_s", plant_grace_margin_s);
  pacing = pc.text("mode", pacing, {"lockstep", "realtime"});
  period_s = pc.positive("period_s", period_s);
  measure.period_s = period_s;
  measure.impact_window_s = ms.number("impact_window_s", measure.impact_window_s);
  measure.steady_after_s = ms.number("steady_after_s", measure.steady_after_s);
  measure.steady_end_margin_s = ms.number("steady_end_margin_s", measure.steady_end_margin_s);
  measure.contact_on_n = ms.number("contact_on_n", measure.contact_on_n);
  measure.contact_off_n = ms.number("contact_off_n", measure.contact_off_n);
  measure.bounce_gap_m = ms.non_negative("bounce_gap_m", measure.bounce_gap_m);
  measure.bitrate_bps = ms.number("bitrate_bps", measure.bitrate_bps);
  if (measure.contact_off_n >= measure.contact_on_n) ms.fail("contact_off_n", "must be below measure.contact_on_n");
  // The desired normal force: Pagilla's key f_nd_n, the five-bar's f_d_n.
  measure.f_nd_n = ctl.has("f_d_n") ? ctl.number("f_d_n", measure.f_nd_n) : ctl.number("f_nd_n", measure.f_nd_n);
  read_torque_limits(table, path);
}

// The motors' limits for the summary and whether the bus is CAN FD, from
// the cell's device list (the same reader as the plant's and the controller's).
void Scenario::read_torque_limits(const toml::table& table, const std::string& path) {
  const Section robot(table, "robot", path, false);
  try {
    const auto devices = hil::cell::read_device_list(table, path, robot.text("model", hil::cell::kDefaultRobotModel, {}));
    can_fd = devices.can_fd;
    measure.torque_limit_nm.clear();
    // Joint side, as controller.csv logs the torques: the motor's limit
    // times the reduction.
    for (const auto& d : devices.drives) measure.torque_limit_nm.push_back(d.torque_limit_nm * d.gear_ratio);
  } catch (const hil::cell::DeviceListError& e) {
    throw ScenarioError(e.what());
  }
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
