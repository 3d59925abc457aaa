#include "drivers/cell/can_id_layout.hpp"

#include <algorithm>
#include <map>
#include <set>
#include <utility>

#include "drivers/ati/protocol.hpp"

namespace hil::cell {
namespace {

using ati::hex;

std::string node_device(const NodeUser& n) {
  std::string d = n.role + " node " + std::to_string(n.node_id) + " (";
  if (!n.detail.empty()) d += n.detail + ", ";
  return d + n.key + ")";
}

// CiA 301, 7.3.5: the predefined connection set of node n.
void add_node(std::vector<CanIdUser>& out, const NodeUser& n) {
  const std::string device = node_device(n);
  const std::string fd = n.fd_pdos ? " (CAN FD)" : "";
  out.push_back({0x080u + n.node_id, "EMCY", device, n.key});
  for (unsigned k = 1; k <= 4; ++k) {
    const std::string pdo = std::to_string(k) + fd;
    out.push_back({0x080u + 0x100u * k + n.node_id, "TPDO" + pdo, device, n.key});  // 0x180, 0x280, ...
    out.push_back({0x100u + 0x100u * k + n.node_id, "RPDO" + pdo, device, n.key});  // 0x200, 0x300, ...
  }
  out.push_back({0x580u + n.node_id, "SDO server->client", device, n.key});
  out.push_back({0x600u + n.node_id, "SDO client->server", device, n.key});
  out.push_back({0x700u + n.node_id, "heartbeat", device, n.key});
}

// What the board (or its master) sends on (base << 4) | opcode
// (drivers/ati/protocol.hpp; a request and its replies share the ID).
std::string ati_service(std::uint8_t opcode) {
  switch (opcode) {
    case 0x0: return "READ_SG request and reply 1";
    case 0x1: return "READ_SG reply 2";
    case 0x2: return "MATRIX_ROW request and reply 1";
    case 0x3: return "MATRIX_ROW reply 2";
    case 0x4: return "MATRIX_ROW reply 3";
    case 0xA:
    case 0xB: return "opcode " + hex(opcode, 1) + " (reserved)";
    default: return ati::opcode_name(opcode);
  }
}

void add_ati(std::vector<CanIdUser>& out, const AtiUser& a) {
  const std::string device = "the ATI sensor (base " + hex(a.base) + ", " + a.key + ")";
  for (std::uint8_t op = 0; op < 16; ++op)
    out.push_back({(std::uint32_t{a.base} << 4) | op, ati_service(op), device, a.key, true});
}

void require_valid_ids(const CanIdLayout& layout) {
  for (const auto& n : layout.nodes)
    if (n.node_id < 1 || n.node_id > 127)
      throw DeviceListError(n.key + ": " + std::to_string(n.node_id) + " is not a CANopen node ID (1..127)");
  if (layout.ati && layout.ati->base > ati::kMaxBase)
    throw DeviceListError(layout.ati->key + ": ATI base " + hex(layout.ati->base) +
                          " does not fit in 7 bits (0x00..0x7F; the cell's is 0x01)");
}

bool has_node(const CanIdLayout& layout, std::uint8_t node_id, std::size_t except) {
  for (std::size_t i = 0; i < layout.nodes.size(); ++i)
    if (i != except && layout.nodes[i].node_id == node_id) return true;
  return false;
}

// The lowest node ID for nodes[i] that no other node has and whose COB-IDs
// the ATI board does not use (distinct node IDs never share a COB-ID); 0
// if none.
unsigned free_node_for(const CanIdLayout& layout, std::size_t i) {
  for (unsigned n = 1; n <= 127; ++n) {
    if (has_node(layout, static_cast<std::uint8_t>(n), i)) continue;
    CanIdLayout alone{{layout.nodes[i]}, layout.ati};
    alone.nodes[0].node_id = static_cast<std::uint8_t>(n);
    if (find_can_id_collisions(alone).empty()) return n;
  }
  return 0;
}

// The lowest base 0x01..0x7F whose 16 IDs nothing else uses; 0 if none.
unsigned free_ati_base(CanIdLayout layout) {
  for (unsigned b = 1; b <= ati::kMaxBase; ++b) {
    layout.ati->base = static_cast<std::uint8_t>(b);
    if (find_can_id_collisions(layout).empty()) return b;
  }
  return 0;
}

// "KEY = VALUE" ("--opt VALUE" for an option); empty for no value.
std::string assignment(const std::string& key, unsigned value, bool as_hex) {
  if (value == 0) return "";
  return key + (key.rfind("--", 0) == 0 ? " " : " = ") + (as_hex ? hex(value) : std::to_string(value));
}

std::string choose(const std::string& key, unsigned value, bool as_hex) {
  const std::string a = assignment(key, value, as_hex);
  return a.empty() ? "no free value exists for " + key : "choose " + a;
}

std::string describe(const NodeUser& n) { return n.detail.empty() ? n.role : n.role + " (" + n.detail + ")"; }

// Two nodes with one node ID share their whole predefined set.
void require_unique_node_ids(const CanIdLayout& layout) {
  std::map<unsigned, std::size_t> first_user;
  for (std::size_t i = 0; i < layout.nodes.size(); ++i) {
    const NodeUser& b = layout.nodes[i];
    const auto [it, fresh] = first_user.emplace(b.node_id, i);
    if (fresh) continue;
    const NodeUser& a = layout.nodes[it->second];
    const unsigned n = b.node_id;
    const std::string other = assignment(a.key, free_node_for(layout, it->second), false);
    const std::string shared = "EMCY " + hex(0x080 + n, 3) + ", TPDO1 " + hex(0x180 + n, 3) + ", RPDO1 " +
                               hex(0x200 + n, 3) + ", SDO " + hex(0x580 + n, 3) + "/" + hex(0x600 + n, 3) +
                               ", heartbeat " + hex(0x700 + n, 3);
    throw DeviceListError(b.key + ": node " + std::to_string(n) + " is already used by " + a.key + ": the " +
                          describe(b) + " and the " + describe(a) + " would share every COB-ID of node " +
                          std::to_string(n) + " (" + shared + "); " + choose(b.key, free_node_for(layout, i), false) +
                          (other.empty() ? "" : " (or " + other + ")"));
  }
}

std::string more_ids(const std::vector<CanIdCollision>& all) {
  std::set<std::uint32_t> ids;
  for (const auto& c : all) ids.insert(c.can_id);
  ids.erase(all.front().can_id);
  if (ids.empty()) return "";
  std::string list;
  std::size_t shown = 0;
  for (const auto id : ids) {
    if (shown++ == 4) {
      list += ", ...";
      break;
    }
    list += (list.empty() ? "" : ", ") + hex(id, 3);
  }
  return " (and " + std::to_string(ids.size()) + " more shared ID" + (ids.size() > 1 ? "s" : "") + ": " + list + ")";
}

}  // namespace

CanIdLayout can_id_layout(const DeviceList& devices) {
  CanIdLayout layout;
  layout.nodes.push_back({devices.master_node_id, "master", "the controller", "devices.master_node_id"});
  for (std::size_t j = 0; j < devices.drives.size(); ++j) {
    const auto& d = devices.drives[j];
    layout.nodes.push_back({d.node_id, "drive", "joint " + std::to_string(j + 1) + " \"" + d.name + "\"",
                            "devices.drive[" + std::to_string(j + 1) + "].node_id", devices.can_fd});
  }
  if (devices.sensor.kind == ForceSensorKind::kCia401AnalogInput)
    layout.nodes.push_back(
        {devices.sensor.node_id, "CiA 401 analog module", "the force sensor", "devices.sensor_node_id"});
  if (devices.sensor.kind == ForceSensorKind::kAtiNetCanOem)
    layout.ati = AtiUser{devices.sensor.base, "devices.sensor_base"};
  return layout;
}

std::vector<CanIdUser> can_id_users(const CanIdLayout& layout) {
  std::vector<CanIdUser> out{{0x000, "NMT", "the master (CiA 301, fixed)", ""},
                             {0x080, "SYNC", "the master (CiA 301 default, fixed)", ""},
                             {0x100, "TIME", "CiA 301 (reserved)", ""}};
  for (const auto& n : layout.nodes) add_node(out, n);
  if (layout.ati) add_ati(out, *layout.ati);
  return out;
}

std::vector<CanIdCollision> find_can_id_collisions(const CanIdLayout& layout) {
  auto users = can_id_users(layout);
  std::stable_sort(users.begin(), users.end(),
                   [](const CanIdUser& a, const CanIdUser& b) { return a.can_id < b.can_id; });
  std::vector<CanIdCollision> out;
  for (std::size_t i = 0; i < users.size(); ++i)
    for (std::size_t j = i + 1; j < users.size() && users[j].can_id == users[i].can_id; ++j)
      out.push_back({users[i].can_id, users[i], users[j]});
  return out;
}

void require_free_can_id_layout(const CanIdLayout& layout) {
  require_valid_ids(layout);
  require_unique_node_ids(layout);
  const auto all = find_can_id_collisions(layout);
  if (all.empty()) return;
  CanIdCollision c = all.front();
  const bool ati = c.first.ati || c.second.ati;
  if (c.second.ati) std::swap(c.first, c.second);  // the board first: its base is the fix
  const std::string key = ati ? layout.ati->key : (c.second.key.empty() ? c.first.key : c.second.key);
  const std::string fix = ati ? choose(key, free_ati_base(layout), true) : "give one of them another identifier";
  throw DeviceListError(key + ": CAN ID " + hex(c.can_id, 3) + ": " + c.first.service + " of " + c.first.device +
                        " and " + c.second.service + " of " + c.second.device + more_ids(all) + "; " + fix);
}

void require_free_can_id_layout(const DeviceList& devices) { require_free_can_id_layout(can_id_layout(devices)); }

}  // namespace hil::cell
