#include "tools/can-decode/cell_bus.hpp"

#include <cmath>
#include <cstdlib>
#include <set>
#include <sstream>

namespace hil::tools {

namespace {

std::vector<std::string> split_csv(const std::string& text) {
  std::vector<std::string> out;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) {
    const auto b = item.find_first_not_of(" \t");
    const auto e = item.find_last_not_of(" \t");
    out.push_back(b == std::string::npos ? std::string{} : item.substr(b, e - b + 1));
  }
  if (!text.empty() && text.back() == ',') out.emplace_back();
  return out;
}

}  // namespace

void CellBus::validate() const {
  if (drives.empty()) throw DecodeConfigError("--nodes: at least one drive node ID is needed (e.g. 1,2)");
  std::set<unsigned> seen;
  for (const auto& d : drives) {
    if (d.node_id < 1 || d.node_id > 127)
      throw DecodeConfigError("--nodes: node ID " + std::to_string(d.node_id) + " is outside 1..127");
    if (!seen.insert(d.node_id).second)
      throw DecodeConfigError("--nodes: node ID " + std::to_string(d.node_id) + " is listed twice");
    if (!std::isfinite(d.rated_torque_nm) || d.rated_torque_nm <= 0.0)
      throw DecodeConfigError("--rated-torque-nm: rated torque " + std::to_string(d.rated_torque_nm) +
                              " N·m of node " + std::to_string(d.node_id) + " must be finite and > 0");
  }
  if (counts_per_rev == 0) throw DecodeConfigError("--counts-per-rev: must be > 0 (docs/cells/pagilla.md: 156400)");
  if (master_node_id < 1 || master_node_id > 127)
    throw DecodeConfigError("master node ID " + std::to_string(master_node_id) + " is outside 1..127");
  if (sensor_base > 0x7F)
    throw DecodeConfigError("--base: ATI base " + std::to_string(sensor_base) + " is above 0x7F");
  if (cia401_node) {
    const unsigned n = *cia401_node;
    if (n < 1 || n > 127)
      throw DecodeConfigError("--cia401-node: node ID " + std::to_string(n) + " is outside 1..127");
    if (seen.count(n) || n == master_node_id)
      throw DecodeConfigError("--cia401-node: node ID " + std::to_string(n) + " is already used by " +
                              (n == master_node_id ? std::string("the master") : "a drive (--nodes)"));
  }
}

const DriveNode* CellBus::drive(std::uint8_t node_id) const noexcept {
  for (const auto& d : drives)
    if (d.node_id == node_id) return &d;
  return nullptr;
}

cia402::DriveScaling CellBus::scaling(const DriveNode& d) const {
  cia402::DriveScaling s;
  s.rated_torque_mnm = static_cast<std::uint32_t>(std::lround(d.rated_torque_nm * 1000.0));
  s.encoder_increments = counts_per_rev;
  s.motor_revolutions = 1;
  return s;
}

unsigned parse_unsigned(const std::string& text, unsigned max, const char* what) {
  if (text.empty()) throw DecodeConfigError(std::string(what) + ": empty value");
  char* end = nullptr;
  const unsigned long v = std::strtoul(text.c_str(), &end, 0);
  if (end == text.c_str() || *end != '\0' || text.front() == '-')
    throw DecodeConfigError(std::string(what) + ": '" + text + "' is not a number (use e.g. 1 or 0x01)");
  if (v > max)
    throw DecodeConfigError(std::string(what) + ": " + text + " is above the maximum " + std::to_string(max));
  return static_cast<unsigned>(v);
}

CellBus make_cell_bus(const std::string& nodes_csv, const std::string& rated_torques_csv,
                      std::uint32_t counts_per_rev, std::uint8_t sensor_base) {
  CellBus bus;
  bus.drives.clear();
  for (const auto& n : split_csv(nodes_csv))
    bus.drives.push_back({static_cast<std::uint8_t>(parse_unsigned(n, 127, "--nodes")), 0.0});
  const auto torques = split_csv(rated_torques_csv);
  if (torques.size() != 1 && torques.size() != bus.drives.size())
    throw DecodeConfigError("--rated-torque-nm: " + std::to_string(torques.size()) +
                            " values for " + std::to_string(bus.drives.size()) +
                            " nodes; give one per node (e.g. 245,40) or one for all");
  for (std::size_t i = 0; i < bus.drives.size(); ++i) {
    const std::string& t = torques.size() == 1 ? torques[0] : torques[i];
    char* end = nullptr;
    const double v = std::strtod(t.c_str(), &end);
    if (t.empty() || end == t.c_str() || *end != '\0')
      throw DecodeConfigError("--rated-torque-nm: '" + t + "' is not a number in N·m");
    bus.drives[i].rated_torque_nm = v;
  }
  bus.counts_per_rev = counts_per_rev;
  bus.sensor_base = sensor_base;
  bus.validate();
  return bus;
}

}  // namespace hil::tools
