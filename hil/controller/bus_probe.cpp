#include "hil/controller/bus_probe.hpp"

#include <algorithm>
#include <set>

#include "drivers/ati/protocol.hpp"
#include "drivers/canopen/common.hpp"
#include "drivers/canopen/communication_objects.hpp"
#include "drivers/canopen/sdo_abort.hpp"
#include "drivers/canopen/sdo_client.hpp"
#include "drivers/cia402/drive_object_dictionary.hpp"

namespace hil::controller {
namespace {

using Clock = std::chrono::steady_clock;

// Step 1's bookkeeping, also fed by the frames that arrive while an SDO
// client or a SERIAL request waits.
void note_frame(const can::CanFrame& f, ProbeResult& out) {
  if (f.extended || f.rtr) return;
  if (f.id == canopen::cob::kSync && f.length <= 1) out.sync_seen = true;
  const bool heartbeat = f.id > canopen::cob::kHeartbeatBase && f.id <= canopen::cob::heartbeat(canopen::kMaxNodeId);
  if (!heartbeat || f.length != 1) return;
  const auto state = static_cast<canopen::NmtState>(f.data[0] & 0x7F);
  // A boot-up message (0x00) means the node is now Pre-operational.
  out.heard_states[static_cast<std::uint8_t>(f.id - canopen::cob::kHeartbeatBase)] =
      state == canopen::NmtState::kInitialising ? canopen::NmtState::kPreOperational : state;
}

// Receives until `duration` has passed or `wanted` returns true for a frame;
// every other frame goes to note_frame(). Returns whether `wanted` matched.
template <typename Wanted>
bool receive_until(can::CanBus& bus, std::chrono::milliseconds duration, ProbeResult& out, Wanted wanted) {
  const auto end = Clock::now() + duration;
  for (auto now = Clock::now(); now < end; now = Clock::now()) {
    const auto rf = bus.receive_frame(std::chrono::duration_cast<std::chrono::microseconds>(end - now));
    if (!rf) continue;
    if (wanted(rf->frame)) return true;
    note_frame(rf->frame, out);
  }
  return false;
}

void listen(can::CanBus& bus, std::chrono::milliseconds duration, ProbeResult& out) {
  receive_until(bus, duration, out, [](const can::CanFrame&) { return false; });
}

bool is_listed_node(const cell::DeviceList& list, std::uint8_t id) {
  const auto drives = list.drive_node_ids();
  if (std::find(drives.begin(), drives.end(), id) != drives.end()) return true;
  return list.sensor.kind == cell::ForceSensorKind::kCia401AnalogInput && list.sensor.node_id == id;
}

// The SDO COB-IDs of `id` fall in the ATI board's 16 IDs: asking would send
// the board a request it may act on (SET_BASE is opcode 0xD).
bool sdo_ids_are_the_boards(const cell::DeviceList& list, std::uint8_t id) {
  if (list.sensor.kind != cell::ForceSensorKind::kAtiNetCanOem) return false;
  const std::uint32_t first = static_cast<std::uint32_t>(list.sensor.base) << 4;
  auto inside = [&](std::uint32_t cob) { return cob >= first && cob <= first + 0xF; };
  return inside(canopen::cob::sdo_rx(id)) || inside(canopen::cob::sdo_tx(id));
}

std::uint32_t read_u32_or_zero(canopen::SdoClient& sdo, std::uint16_t index, std::uint8_t sub) {
  try {
    return sdo.read<std::uint32_t>(index, sub);
  } catch (const canopen::SdoAbort& e) {
    if (e.abort_code() == canopen::SdoAbortCode::kTimeout) throw;
    return 0;  // an optional sub-index the device does not have
  }
}

DriveObjects read_drive_objects(canopen::SdoClient& sdo) {
  namespace obj = cia402::obj;
  DriveObjects d;
  d.supported_modes = sdo.read<std::uint32_t>(obj::kSupportedDriveModes, 0);
  d.max_torque_permille = sdo.read<std::uint16_t>(obj::kMaxTorque, 0);
  d.rated_torque_mnm = sdo.read<std::uint32_t>(obj::kRatedTorque, 0);
  d.encoder_increments = sdo.read<std::uint32_t>(obj::kEncoderResolution, 1);
  return d;
}

// Step 2 for one node ID: nullopt if it does not answer 0x1000.
std::optional<ProbedNode> ask_node(can::CanBus& bus, std::uint8_t id, std::chrono::milliseconds timeout,
                                   ProbeResult& out) {
  canopen::SdoClient sdo(bus, id, timeout, [&](const can::ReceivedFrame& rf) { note_frame(rf.frame, out); });
  ProbedNode node;
  node.node_id = id;
  try {
    node.device_type = sdo.read<std::uint32_t>(canopen::od::kDeviceType, 0);
  } catch (const canopen::SdoAbort& e) {
    if (e.abort_code() == canopen::SdoAbortCode::kTimeout) return std::nullopt;
    node.read_error = e.what();  // it answered, with an abort: a node, but a strange one
    return node;
  }
  try {
    node.identity = {read_u32_or_zero(sdo, canopen::od::kIdentity, 1), read_u32_or_zero(sdo, canopen::od::kIdentity, 2),
                     read_u32_or_zero(sdo, canopen::od::kIdentity, 3), read_u32_or_zero(sdo, canopen::od::kIdentity, 4)};
    if ((node.device_type & 0xFFFF) == cia402::kProfile402) node.drive = read_drive_objects(sdo);
  } catch (const canopen::SdoAbort& e) {
    node.read_error = e.what();
  }
  return node;
}

void scan_nodes(can::CanBus& bus, const cell::DeviceList& list, const ProbeOptions& o, ProbeResult& out) {
  for (unsigned id = canopen::kMinNodeId; id <= canopen::kMaxNodeId; ++id) {
    const auto n = static_cast<std::uint8_t>(id);
    if (n == list.master_node_id) continue;
    if (sdo_ids_are_the_boards(list, n)) {
      out.skipped_node_ids.push_back(n);
      continue;
    }
    const bool listed = is_listed_node(list, n) || out.heard_states.contains(n);
    if (auto node = ask_node(bus, n, listed ? o.listed_timeout : o.scan_timeout, out)) out.nodes.push_back(*node);
  }
}

// The COB-IDs a SERIAL request must not use: NMT, SYNC and every
// predefined-connection-set ID of the nodes found.
std::set<std::uint32_t> ids_in_use(const ProbeResult& r, std::uint8_t master) {
  std::set<std::uint32_t> ids{canopen::cob::kNmt, canopen::cob::kSync, canopen::cob::heartbeat(master)};
  auto add_node = [&](std::uint8_t n) {
    for (std::uint32_t fc = 0x080; fc <= 0x700; fc += 0x080) ids.insert(fc + n);
  };
  for (const auto& node : r.nodes) add_node(node.node_id);
  for (const auto& [n, state] : r.heard_states) add_node(n);
  return ids;
}

std::optional<std::string> ask_serial(can::CanBus& bus, std::uint8_t base, std::chrono::milliseconds timeout,
                                      ProbeResult& out) {
  bus.send(ati::encode_request(base, ati::Opcode::kSerial));
  const std::uint32_t reply_id = ati::make_id(base, ati::Opcode::kSerial);
  std::optional<std::string> printable;
  receive_until(bus, timeout, out, [&](const can::CanFrame& f) {
    if (f.id != reply_id) return false;
    if (const auto serial = ati::decode_serial(f)) printable = ati::printable_serial(*serial);
    return printable.has_value();
  });
  return printable;
}

void find_ati_board(can::CanBus& bus, const cell::DeviceList& list, const ProbeOptions& o, ProbeResult& out) {
  const std::uint8_t configured = list.sensor.base;
  if (auto serial = ask_serial(bus, configured, o.listed_timeout, out)) {
    out.ati = ProbedAtiBoard{configured, *serial};
    return;
  }
  const auto in_use = ids_in_use(out, list.master_node_id);
  for (unsigned b = 0; b <= ati::kMaxBase; ++b) {
    const auto base = static_cast<std::uint8_t>(b);
    if (base == configured) continue;
    if (in_use.contains(ati::make_id(base, ati::Opcode::kSerial))) {
      out.skipped_bases.push_back(base);
      continue;
    }
    if (auto serial = ask_serial(bus, base, o.scan_timeout, out)) {
      out.ati = ProbedAtiBoard{base, *serial};
      return;
    }
  }
}

}  // namespace

ProbeResult probe_bus(can::CanBus& bus, const cell::DeviceList& list, const ProbeOptions& options) {
  ProbeResult out;
  listen(bus, options.listen, out);
  scan_nodes(bus, list, options, out);
  if (list.sensor.kind == cell::ForceSensorKind::kAtiNetCanOem) find_ati_board(bus, list, options, out);
  return out;
}

}  // namespace hil::controller
