#include "tools/can-decode/cell_dbc.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <numbers>
#include <sstream>
#include <utility>
#include <vector>

#include "drivers/canopen/common.hpp"
#include "drivers/canopen/nmt.hpp"
#include "drivers/canopen/pdo_mapping.hpp"
#include "drivers/cia401/analog_input_od.hpp"
#include "drivers/cia402/drive_object_dictionary.hpp"
#include "drivers/cia402/power_state_machine.hpp"
#include "tools/can-decode/ati_dbc_text.hpp"
#include "tools/can-decode/code_names.hpp"

namespace hil::tools {

std::string_view embedded_ati_dbc() noexcept { return generated::kAtiDbcText; }

namespace {

namespace cob = hil::canopen::cob;

/// Shortest decimal text that reads back as the same double.
std::string num(double v) {
  if (v == 0.0) return "0";
  char buf[40];
  for (int precision = 1; precision <= 17; ++precision) {
    std::snprintf(buf, sizeof buf, "%.*g", precision, v);
    // Plain notation for ordinary magnitudes (40, not 4e+01).
    const bool exponent = std::string_view(buf).find('e') != std::string_view::npos;
    const double a = std::fabs(v);
    if (exponent && a >= 1e-4 && a < 1e15 && precision < 17) continue;
    if (std::strtod(buf, nullptr) == v) break;
  }
  return buf;
}

std::string hex(std::uint32_t v, int digits) {
  char buf[16];
  std::snprintf(buf, sizeof buf, "0x%0*X", digits, v);
  return buf;
}

struct Signal {
  std::string name;
  unsigned start = 0;
  unsigned length = 0;
  bool is_signed = false;
  double scale = 1.0;
  std::string unit;
  std::string receiver;
  std::string comment;
  std::vector<std::pair<long long, std::string>> values;
};

struct Message {
  std::uint32_t id = 0;
  std::string name;
  unsigned dlc = 0;
  std::string transmitter;
  std::vector<Signal> signals;
  std::string comment;
  bool fd = false;  ///< a CAN FD frame with BRS (attribute VFrameFormat = StandardCAN_FD)
};

std::string signal_line(const Signal& s) {
  const double raw_min = s.is_signed ? -std::ldexp(1.0, static_cast<int>(s.length) - 1) : 0.0;
  const double raw_max = s.is_signed ? std::ldexp(1.0, static_cast<int>(s.length) - 1) - 1.0
                                     : std::ldexp(1.0, static_cast<int>(s.length)) - 1.0;
  return " SG_ " + s.name + " : " + std::to_string(s.start) + "|" + std::to_string(s.length) + "@1" +
         (s.is_signed ? "-" : "+") + " (" + num(s.scale) + ",0) [" + num(raw_min * s.scale) + "|" +
         num(raw_max * s.scale) + "] \"" + s.unit + "\" " + s.receiver + "\n";
}

Signal bits(std::string name, unsigned start, unsigned length, std::string receiver, std::string comment) {
  Signal s;
  s.name = std::move(name);
  s.start = start;
  s.length = length;
  s.receiver = std::move(receiver);
  s.comment = std::move(comment);
  return s;
}

std::string quote_free(std::string text) {
  std::replace(text.begin(), text.end(), '"', '\'');
  return text;
}

// ---- the CANopen part, from the code's constants -----------------------------

/// Signals of one mapped object at bit `offset`.
void add_object_signals(std::vector<Signal>& out, const canopen::PdoMapEntry& e, unsigned offset,
                        const CellBus& bus, const DriveNode& drive, const std::string& rx) {
  namespace o = cia402::obj;
  const double torque_scale = bus.scaling(drive).permille_to_torque(1.0);
  const double position_scale = 2.0 * std::numbers::pi / static_cast<double>(bus.counts_per_rev);
  if (e.index == o::kControlword) {
    Signal cmd = bits("Controlword_Command", offset, 4, rx,
                      "Controlword 0x6040 bits 0..3 (switch on, enable voltage, quick stop (0 = active), enable "
                      "operation): the CiA 402 command they form when bit 7 is 0.");
    for (unsigned v = 0; v < 16; ++v)
      cmd.values.emplace_back(v, cia402::to_string(cia402::decode_controlword(static_cast<std::uint16_t>(v))));
    out.push_back(cmd);
    out.push_back(bits("Controlword_Bits4to6", offset + 4, 3, rx, "Controlword 0x6040 bits 4..6 (mode specific)."));
    out.push_back(bits("Controlword_FaultReset", offset + 7, 1, rx,
                       "Controlword 0x6040 bit 7: fault reset on its rising edge."));
    out.push_back(bits("Controlword_Halt", offset + 8, 1, rx, "Controlword 0x6040 bit 8: halt."));
    out.push_back(bits("Controlword_Bits9to15", offset + 9, 7, rx, "Controlword 0x6040 bits 9..15."));
    return;
  }
  if (e.index == o::kStatusword) {
    Signal st = bits("Statusword_State", offset, 7, rx,
                     "Statusword 0x6041 bits 0..6 (ready to switch on, switched on, operation enabled, fault, "
                     "voltage enabled, quick stop (1 = not active), switch on disabled): the CiA 402 state.");
    for (unsigned v = 0; v < 128; ++v) {
      const auto state = cia402::decode_statusword(static_cast<std::uint16_t>(v));
      if (state) st.values.emplace_back(v, cia402::to_string(*state));
    }
    out.push_back(st);
    out.push_back(bits("Statusword_Warning", offset + 7, 1, rx, "Statusword 0x6041 bit 7: warning."));
    out.push_back(bits("Statusword_Bit8", offset + 8, 1, rx, "Statusword 0x6041 bit 8 (manufacturer specific)."));
    out.push_back(bits("Statusword_Remote", offset + 9, 1, rx, "Statusword 0x6041 bit 9: remote."));
    out.push_back(bits("Statusword_TargetReached", offset + 10, 1, rx, "Statusword 0x6041 bit 10: target reached."));
    out.push_back(bits("Statusword_InternalLimit", offset + 11, 1, rx,
                       "Statusword 0x6041 bit 11: internal limit active (target torque clamped to 0x6072)."));
    out.push_back(bits("Statusword_FollowsTorque", offset + 12, 1, rx,
                       "Statusword 0x6041 bit 12 (CST): the drive follows the target torque."));
    out.push_back(bits("Statusword_Bits13to15", offset + 13, 3, rx, "Statusword 0x6041 bits 13..15."));
    return;
  }
  Signal s;
  s.start = offset;
  s.length = e.bits;
  s.is_signed = true;
  s.receiver = rx;
  const std::string rated = num(drive.rated_torque_nm);
  if (e.index == o::kTargetTorque || e.index == o::kTorqueActual) {
    const bool target = e.index == o::kTargetTorque;
    s.name = target ? "TargetTorque" : "TorqueActual";
    s.scale = torque_scale;
    s.unit = "N.m";
    s.comment = std::string(target ? "Target torque 0x6071" : "Torque actual 0x6077") +
                ", INTEGER16 permille of the rated torque 0x6076 = " + rated + " N.m: " + num(torque_scale) +
                " N.m per permille.";
  } else if (e.index == o::kPositionActual || e.index == o::kVelocityActual) {
    const bool position = e.index == o::kPositionActual;
    s.name = position ? "PositionActual" : "VelocityActual";
    s.scale = position_scale;
    s.unit = position ? "rad" : "rad/s";
    s.comment = std::string(position ? "Position actual 0x6064, INTEGER32 increments"
                                     : "Velocity actual 0x606C, INTEGER32 increments per second") +
                ": 2 pi / " + std::to_string(bus.counts_per_rev) + " rad per increment.";
  } else if ((e.index == o::kAdditionalPositionActual || e.index == o::kAdditionalVelocityActual) &&
             e.subindex == 1 && bus.load_counts_per_rev > 0) {
    const bool position = e.index == o::kAdditionalPositionActual;
    s.name = position ? "LoadPositionActual" : "LoadVelocityActual";
    s.scale = 2.0 * std::numbers::pi / static_cast<double>(bus.load_counts_per_rev);
    s.unit = position ? "rad" : "rad/s";
    s.comment = std::string(position ? "Additional position actual 0x60E4:01 (load-side encoder), INTEGER32 increments"
                                     : "Additional velocity actual 0x60E5:01 (load-side encoder), INTEGER32 "
                                       "increments per second") +
                ": 2 pi / " + std::to_string(bus.load_counts_per_rev) + " rad per increment of the link.";
  } else {
    throw DecodeConfigError("cell DBC: the default mapping holds object " +
                            canopen::format_address(e.index, e.subindex) + ", which the generator does not know");
  }
  out.push_back(s);
}

Message pdo_message(std::uint32_t id, std::string name, const canopen::PdoMapping& mapping, const CellBus& bus,
                    const DriveNode& drive, std::string tx, const std::string& rx, std::string comment) {
  Message m;
  m.id = id;
  m.name = std::move(name);
  m.dlc = static_cast<unsigned>(canopen::payload_bytes(mapping));
  m.transmitter = std::move(tx);
  m.comment = std::move(comment);
  m.fd = bus.can_fd;
  unsigned offset = 0;
  for (const auto& e : mapping) {
    add_object_signals(m.signals, e, offset, bus, drive, rx);
    offset += e.bits;
  }
  return m;
}

std::vector<std::pair<long long, std::string>> sdo_values(SdoDirection dir) {
  std::vector<unsigned> codes;
  for (unsigned b = 0x00; b <= 0x1F; ++b) codes.push_back(b);  // segments
  if (dir == SdoDirection::kRequest) {
    codes.insert(codes.end(), {0x21, 0x22, 0x23, 0x27, 0x2B, 0x2F, 0x40, 0x60, 0x70, 0x80});
  } else {
    codes.insert(codes.end(), {0x20, 0x30, 0x41, 0x42, 0x43, 0x47, 0x4B, 0x4F, 0x60, 0x80});
  }
  std::vector<std::pair<long long, std::string>> out;
  for (unsigned c : codes) out.emplace_back(c, sdo_command_name(static_cast<std::uint8_t>(c), dir));
  return out;
}

Message sdo_message(std::uint32_t id, std::string name, std::string tx, std::string rx, SdoDirection dir,
                    std::uint8_t node) {
  Message m;
  m.id = id;
  m.name = std::move(name);
  m.dlc = 8;
  m.transmitter = std::move(tx);
  const bool req = dir == SdoDirection::kRequest;
  m.comment = std::string(req ? "SDO request (client -> server) to node " : "SDO response (server -> client) of node ") +
              std::to_string(node) +
              ", raw: command byte, index, sub-index, 4 data bytes (expedited value little-endian, segment "
              "data, size, or the abort code). can-decode shows the object name, typed value and abort name.";
  Signal cmd = bits("Command", 0, 8, rx, "SDO command byte (CiA 301 7.2.4.3).");
  cmd.values = sdo_values(dir);
  m.signals.push_back(cmd);
  m.signals.push_back(bits("Index", 8, 16, rx, "Object index (not valid in segment frames)."));
  m.signals.push_back(bits("SubIndex", 24, 8, rx, "Object sub-index (not valid in segment frames)."));
  m.signals.push_back(bits("Data", 32, 32, rx, "Bytes 4..7 little-endian: value, size or abort code."));
  return m;
}

Message heartbeat_message(std::uint8_t node, std::string name, std::string tx, std::string comment) {
  Message m;
  m.id = cob::heartbeat(node);
  m.name = std::move(name);
  m.dlc = 1;
  m.transmitter = std::move(tx);
  m.comment = std::move(comment);
  Signal st = bits("NmtState", 0, 7, "Vector__XXX", "NMT state; 0 is the boot-up message.");
  for (auto s : {canopen::NmtState::kInitialising, canopen::NmtState::kStopped, canopen::NmtState::kOperational,
                 canopen::NmtState::kPreOperational}) {
    const std::string label = s == canopen::NmtState::kInitialising ? "boot-up" : canopen::to_string(s);
    st.values.emplace_back(static_cast<long long>(s), label);
  }
  m.signals.push_back(st);
  m.signals.push_back(bits("Toggle", 7, 1, "Vector__XXX", "Node guarding toggle bit (0 in heartbeats)."));
  return m;
}

std::string analog_node_name(std::uint8_t node) { return "AI_MODULE_" + std::to_string(node); }

Message emcy_frame(std::uint8_t node, std::string tx, std::string comment) {
  Message emcy;
  emcy.id = cob::emcy(node);
  emcy.name = "EMCY_Node" + std::to_string(node);
  emcy.dlc = 8;
  emcy.transmitter = std::move(tx);
  emcy.comment = std::move(comment);
  Signal code = bits("ErrorCode", 0, 16, "CONTROLLER", "Emergency error code (CiA 301 Table 21, CiA 402).");
  for (std::uint16_t c : named_emcy_codes()) code.values.emplace_back(c, quote_free(emcy_code_name(c)));
  emcy.signals.push_back(code);
  emcy.signals.push_back(bits("ErrorRegister", 16, 8, "CONTROLLER",
                              "Error register 0x1001: bit 0 generic, 1 current, 2 voltage, 3 temperature, "
                              "4 communication, 5 device profile, 7 manufacturer."));
  return emcy;
}

/// The frames of the CiA 401 analogue input module (drivers/cia401) at `node`:
/// TPDO1 {0x6401:01..03}, EMCY, SDO response / request, heartbeat.
void add_analog_input_messages(std::vector<Message>& out, std::uint8_t node) {
  const std::string n = std::to_string(node);
  const std::string mod = analog_node_name(node);
  Message emcy = emcy_frame(node, mod,
                            "Emergency of the CiA 401 analogue input module, node " + n + ": 0x3000 (voltage, "
                            "generic; error register bit 2) when a channel reaches its limit 0x6424/0x6425, byte 3 "
                            "(manufacturer byte 0) the mask of the channels over range (bit 0 = x); 0x0000 = error reset once all are "
                            "back inside.");
  emcy.signals.push_back(bits("ChannelsOverRange", 24, 8, "CONTROLLER",
                              "Byte 3 = manufacturer byte 0 (for 0x3000): mask of the channels over range, bit 0 = x "
                              "(0x6401:01), bit 1 = y, bit 2 = z."));
  emcy.signals.push_back(bits("Manufacturer", 32, 32, "CONTROLLER", "Manufacturer-specific bytes 4..7."));
  out.push_back(emcy);

  Message t1;
  t1.id = cob::tpdo(1, node);
  t1.name = "TPDO1_Node" + n;
  t1.transmitter = mod;
  t1.comment = "TPDO1 of the CiA 401 analogue input module, node " + n + " (every SYNC, type 1): read analogue "
               "input 16-bit 0x6401:01..03 = force sensor channels x, y, z, each the 12-bit A/D code "
               "left-justified (value = code * 16, low 4 bits 0); the factor 1/16 gives the code "
               "(-2048..2047). N per code is the controller's calibration (devices.sensor_n_per_count).";
  const char* axis[] = {"X", "Y", "Z"};
  unsigned offset = 0;
  for (const auto& e : cia401::default_tpdo1_mapping()) {
    if (e.index != cia401::obj::kReadAnalogInput16 || e.subindex < 1 || e.subindex > cia401::kChannelCount)
      throw DecodeConfigError("cell DBC: the CiA 401 default TPDO1 holds object " +
                              canopen::format_address(e.index, e.subindex) + ", which the generator does not know");
    Signal s;
    s.name = std::string("AnalogInput") + std::to_string(e.subindex) + "_" + axis[e.subindex - 1];
    s.start = offset;
    s.length = e.bits;
    s.is_signed = true;
    s.scale = 1.0 / 16.0;
    s.unit = "code";
    s.receiver = "CONTROLLER";
    s.comment = "Read analogue input 16-bit " + canopen::format_address(e.index, e.subindex) + " (channel " +
                axis[e.subindex - 1] + "), INTEGER16 left-justified: A/D code = value / 16.";
    t1.signals.push_back(s);
    offset += e.bits;
  }
  t1.dlc = static_cast<unsigned>(canopen::payload_bytes(cia401::default_tpdo1_mapping()));
  out.push_back(t1);
  out.push_back(sdo_message(cob::sdo_tx(node), "SDO_Response_Node" + n, mod, "CONTROLLER", SdoDirection::kResponse,
                            node));
  out.push_back(sdo_message(cob::sdo_rx(node), "SDO_Request_Node" + n, "CONTROLLER", mod, SdoDirection::kRequest,
                            node));
  out.push_back(heartbeat_message(node, "Heartbeat_Node" + n, mod,
                                  "Heartbeat (and boot-up) of the CiA 401 analogue input module, node " + n +
                                      " (0x1017 ms, set by the master)."));
}

std::vector<Message> canopen_messages(const CellBus& bus) {
  std::vector<Message> out;
  std::string all_drives;
  for (const auto& d : bus.drives) all_drives += (all_drives.empty() ? "" : ",") + ("DRIVE_" + std::to_string(d.node_id));
  if (bus.cia401_node) all_drives += "," + analog_node_name(*bus.cia401_node);

  Message nmt;
  nmt.id = cob::kNmt;
  nmt.name = "NMT";
  nmt.dlc = 2;
  nmt.transmitter = "CONTROLLER";
  nmt.comment = "NMT node control (CiA 301 7.2.8.3.1): command specifier, target node (0 = all nodes).";
  Signal cs = bits("NMT_Command", 0, 8, all_drives, "NMT command specifier.");
  for (auto c : {canopen::NmtCommand::kStart, canopen::NmtCommand::kStop, canopen::NmtCommand::kEnterPreOperational,
                 canopen::NmtCommand::kResetNode, canopen::NmtCommand::kResetCommunication})
    cs.values.emplace_back(static_cast<long long>(c), canopen::to_string(c));
  nmt.signals.push_back(cs);
  Signal target = bits("NMT_TargetNode", 8, 8, all_drives, "Addressed node ID, 0 = all nodes.");
  target.values.emplace_back(0, "all nodes");
  nmt.signals.push_back(target);
  out.push_back(nmt);

  Message sync;
  sync.id = cob::kSync;
  sync.name = "SYNC";
  sync.dlc = 0;
  sync.transmitter = "CONTROLLER";
  sync.comment = "SYNC from the master (node " + hex(bus.master_node_id, 2) +
                 ") every control period, DLC 0 (no counter). Starts each cycle (docs/design/cycle.md).";
  out.push_back(sync);

  for (const auto& d : bus.drives) {
    const std::string n = std::to_string(d.node_id);
    const std::string drv = "DRIVE_" + n;
    Message emcy = emcy_frame(d.node_id, drv,
                              "Emergency of drive node " + n + ": error code, error register 0x1001, 5 manufacturer "
                              "bytes (for 0x8100 byte 0 is 1 = SYNC loss, 2 = NMT left operational). Code 0 = error "
                              "reset.");
    emcy.signals.push_back(bits("Manufacturer", 24, 40, "CONTROLLER", "Manufacturer-specific bytes 3..7."));
    out.push_back(emcy);

    const std::string rated = num(d.rated_torque_nm);
    const bool fd_load = bus.can_fd && bus.load_counts_per_rev > 0;
    out.push_back(pdo_message(cob::tpdo(1, d.node_id), "TPDO1_Node" + n,
                              fd_load ? cia402::default_tpdo1_fd_load_mapping() : cia402::default_tpdo1_mapping(), bus,
                              d, drv, "CONTROLLER",
                              fd_load ? "TPDO1 of drive node " + n + " (CAN FD with BRS, every SYNC): position 0x6064, "
                                        "velocity 0x606C of the motor, additional position 0x60E4:01 and velocity "
                                        "0x60E5:01 of the link (" + std::to_string(bus.load_counts_per_rev) +
                                        " increments/rev)."
                                      : "TPDO1 of drive node " + n + " (CST default, every SYNC): position 0x6064, "
                                        "velocity 0x606C."));
    out.push_back(pdo_message(cob::rpdo(1, d.node_id), "RPDO1_Node" + n, cia402::default_rpdo1_mapping(), bus, d,
                              "CONTROLLER", drv,
                              "RPDO1 to drive node " + n + " (CST default, after each SYNC, applied at the next): "
                              "controlword 0x6040, target torque 0x6071 (rated " + rated + " N.m)."));
    out.push_back(pdo_message(cob::tpdo(2, d.node_id), "TPDO2_Node" + n, cia402::default_tpdo2_mapping(), bus, d,
                              drv, "CONTROLLER",
                              "TPDO2 of drive node " + n + " (CST default, event-driven on a statusword change, "
                              "with inhibit time): statusword 0x6041, torque actual 0x6077 (rated " + rated + " N.m)."));
    if (bus.load_counts_per_rev > 0 && !fd_load)
      out.push_back(pdo_message(cob::tpdo(3, d.node_id), "TPDO3_Node" + n, cia402::default_tpdo3_load_mapping(), bus,
                                d, drv, "CONTROLLER",
                                "TPDO3 of drive node " + n + " (every SYNC, type 1; a drive with a load-side encoder): "
                                "additional position 0x60E4:01, additional velocity 0x60E5:01 of the link (" +
                                std::to_string(bus.load_counts_per_rev) + " increments/rev)."));
    out.push_back(sdo_message(cob::sdo_tx(d.node_id), "SDO_Response_Node" + n, drv, "CONTROLLER",
                              SdoDirection::kResponse, d.node_id));
    out.push_back(sdo_message(cob::sdo_rx(d.node_id), "SDO_Request_Node" + n, "CONTROLLER", drv,
                              SdoDirection::kRequest, d.node_id));
    out.push_back(heartbeat_message(d.node_id, "Heartbeat_Node" + n, drv,
                                    "Heartbeat (and boot-up) of drive node " + n + " (0x1017 ms)."));
  }
  if (bus.cia401_node) add_analog_input_messages(out, *bus.cia401_node);
  out.push_back(heartbeat_message(bus.master_node_id, "Heartbeat_Master", "CONTROLLER",
                                  "Heartbeat of the CANopen master (node " + hex(bus.master_node_id, 2) +
                                  "); the drives fault when it stops (0x1016)."));
  return out;
}

// ---- the sensor part, merged from drivers/ati/ft_sensor.dbc ---------------------

struct Statement {
  std::string keyword;
  std::string text;  // with trailing newline(s)
};

std::vector<Statement> split_statements(std::string_view text) {
  std::vector<Statement> out;
  std::string current;
  std::size_t quotes = 0;
  auto flush = [&] {
    if (current.empty()) return;
    std::istringstream ss(current);
    Statement s;
    ss >> s.keyword;
    s.text = current;
    out.push_back(s);
    current.clear();
    quotes = 0;
  };
  std::size_t pos = 0;
  while (pos <= text.size()) {
    const std::size_t nl = text.find('\n', pos);
    std::string line(text.substr(pos, nl == std::string_view::npos ? std::string_view::npos : nl - pos));
    pos = nl == std::string_view::npos ? text.size() + 1 : nl + 1;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    const bool in_string = quotes % 2 == 1;
    if (!in_string) {
      if (line.find_first_not_of(" \t") == std::string::npos) {
        flush();
        continue;
      }
      if (!std::isspace(static_cast<unsigned char>(line[0]))) flush();
    }
    for (std::size_t i = 0; i < line.size(); ++i)
      if (line[i] == '"' && (i == 0 || line[i - 1] != '\\')) ++quotes;
    current += line + "\n";
  }
  flush();
  return out;
}

/// Replaces the `index`-th whitespace token of the statement (a sensor
/// message ID of base 0x01) by the same opcode at `base`.
std::string move_id(const std::string& text, int index, std::uint8_t base) {
  std::size_t pos = 0;
  for (int t = 0;; ++t) {
    pos = text.find_first_not_of(" \t\n", pos);
    if (pos == std::string::npos) throw DecodeConfigError("ATI DBC: statement too short: " + text);
    const std::size_t end = text.find_first_of(" \t\n:", pos);
    if (t == index) {
      const std::string token = text.substr(pos, end - pos);
      char* stop = nullptr;
      const unsigned long id = std::strtoul(token.c_str(), &stop, 10);
      if (token.empty() || *stop != '\0' || id < 0x10 || id > 0x1F)
        throw DecodeConfigError("ATI DBC: message ID '" + token +
                                "' is not one of base 0x01's IDs 16..31 in: " + text.substr(0, text.find('\n')));
      const unsigned moved = (static_cast<unsigned>(base) << 4) | (id & 0xF);
      return text.substr(0, pos) + std::to_string(moved) + text.substr(end);
    }
    pos = end;
  }
}

struct AtiPart {
  std::vector<std::pair<std::uint32_t, std::string>> messages;  // id, BO_ block
  std::vector<std::string> comments, attributes, values, valtypes;
  std::vector<std::string> nodes;
  std::string network_comment;
};

std::uint32_t message_id(const std::string& bo) {
  std::istringstream ss(bo);
  std::string kw;
  std::uint32_t id = 0;
  ss >> kw >> id;
  return id;
}

AtiPart parse_ati(std::string_view dbc, std::uint8_t base) {
  AtiPart p;
  for (const auto& s : split_statements(dbc)) {
    if (s.keyword == "BO_") {
      const std::string moved = move_id(s.text, 1, base);
      p.messages.emplace_back(message_id(moved), moved);
    } else if (s.keyword == "CM_") {
      std::istringstream ss(s.text);
      std::string kw, what;
      ss >> kw >> what;
      if (what == "BO_" || what == "SG_") {
        p.comments.push_back(move_id(s.text, 2, base));
      } else if (!what.empty() && what[0] == '"') {
        const auto a = s.text.find('"'), b = s.text.rfind('"');
        p.network_comment = s.text.substr(a + 1, b - a - 1);
      } else {
        p.comments.push_back(s.text);  // BU_ / EV_ comments: no message ID
      }
    } else if (s.keyword == "VAL_") {
      p.values.push_back(move_id(s.text, 1, base));
    } else if (s.keyword == "SIG_VALTYPE_") {
      p.valtypes.push_back(move_id(s.text, 1, base));
    } else if (s.keyword == "BA_DEF_" || s.keyword == "BA_DEF_DEF_") {
      p.attributes.push_back(s.text);
    } else if (s.keyword == "BA_") {
      std::istringstream ss(s.text);
      std::string kw, name, what;
      ss >> kw >> name >> what;
      p.attributes.push_back(what == "BO_" || what == "SG_" ? move_id(s.text, 3, base) : s.text);
    } else if (s.keyword == "BU_:" || s.keyword == "BU_") {
      std::istringstream ss(s.text.substr(s.text.find(':') + 1));
      std::string node;
      while (ss >> node) p.nodes.push_back(node);
    }
    // VERSION, NS_, BS_: the cell file writes its own.
  }
  return p;
}

// Vector's CAN FD attributes (as CANdb++ and cantools read them): the
// frame format of each FD message and its bit-rate switch. Empty when no
// message is FD, so the classic files carry no attribute definitions.
std::string fd_attributes(const std::vector<Message>& messages) {
  std::string out;
  for (const auto& m : messages)
    if (m.fd) out += "BA_ \"VFrameFormat\" BO_ " + std::to_string(m.id) + " 14;\n";
  if (out.empty()) return out;
  std::string defs = "BA_DEF_ BO_  \"VFrameFormat\" ENUM  \"StandardCAN\",\"ExtendedCAN\"";
  for (int i = 2; i < 14; ++i) defs += ",\"reserved\"";
  defs += ",\"StandardCAN_FD\",\"ExtendedCAN_FD\";\n";
  defs += "BA_DEF_ BO_  \"CANFD_BRS\" ENUM  \"0\",\"1\";\n";
  defs += "BA_DEF_ \"BusType\" STRING ;\n";
  defs += "BA_DEF_DEF_  \"VFrameFormat\" \"StandardCAN\";\n";
  defs += "BA_DEF_DEF_  \"CANFD_BRS\" \"1\";\n";
  defs += "BA_DEF_DEF_  \"BusType\" \"CAN FD\";\n";
  defs += "BA_ \"BusType\" \"CAN FD\";\n";
  return defs + out;
}

}  // namespace

std::string generate_cell_dbc(const CellBus& bus, std::string_view ati_dbc) {
  bus.validate();
  const std::vector<Message> messages = canopen_messages(bus);
  const AtiPart ati = parse_ati(ati_dbc, bus.sensor_base);

  std::vector<std::string> nodes{"CONTROLLER"};
  for (const auto& d : bus.drives) nodes.push_back("DRIVE_" + std::to_string(d.node_id));
  if (bus.cia401_node) nodes.push_back(analog_node_name(*bus.cia401_node));
  const bool ft_sensor = !ati_dbc.empty();
  if (ft_sensor) nodes.push_back("FT_SENSOR");
  for (const auto& n : ati.nodes)
    if (std::find(nodes.begin(), nodes.end(), n) == nodes.end()) nodes.push_back(n);

  std::string out;
  out += "VERSION \"\"\n\n\n";
  out += "NS_ :\n\tNS_DESC_\n\tCM_\n\tBA_DEF_\n\tBA_\n\tVAL_\n\tSIG_VALTYPE_\n\n";
  out += "BS_:\n\n";
  out += "BU_:";
  for (const auto& n : nodes) out += " " + n;
  out += "\n\n\n";

  std::vector<std::pair<std::uint32_t, std::string>> blocks;
  for (const auto& m : messages) {
    std::string b = "BO_ " + std::to_string(m.id) + " " + m.name + ": " + std::to_string(m.dlc) + " " +
                    m.transmitter + "\n";
    for (const auto& s : m.signals) b += signal_line(s);
    blocks.emplace_back(m.id, b);
  }
  for (const auto& [id, b] : ati.messages) blocks.emplace_back(id, b);
  std::stable_sort(blocks.begin(), blocks.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  for (std::size_t i = 1; i < blocks.size(); ++i)
    if (blocks[i].first == blocks[i - 1].first)
      throw DecodeConfigError("cell DBC: two messages on ID " + hex(blocks[i].first, 3) +
                              " (the sensor base collides with a CANopen COB-ID; choose another --base)");
  for (const auto& [id, b] : blocks) out += b + "\n";
  out += "\n";

  std::string network =
      std::string("Cell bus of the hil surface-finishing stack (generated by can-decode --dbc from the code's "
                  "constants; ") +
      (bus.cia401_node ? "tools/fivebar.dbc, docs/bus.md"
                       : bus.load_counts_per_rev > 0
                           ? (bus.can_fd ? "tools/elastic_fd.dbc, docs/bus.md" : "tools/elastic.dbc, docs/bus.md")
                           : "tools/cell.dbc") +
      "). CANopen CiA 301/402 CST drives on nodes";
  for (const auto& d : bus.drives) network += " " + std::to_string(d.node_id) + " (" + num(d.rated_torque_nm) + " N.m)";
  network += ", " + std::to_string(bus.counts_per_rev) + " increments/rev";
  if (bus.load_counts_per_rev > 0)
    network += ", load-side encoders " + std::to_string(bus.load_counts_per_rev) + " increments/rev in " +
               (bus.can_fd ? "the 16-byte CAN FD TPDO1" : "TPDO3");
  if (bus.can_fd) network += "; PDOs as CAN FD frames with BRS (CiA 1301)";
  network += "; master node " + hex(bus.master_node_id, 2);
  if (bus.cia401_node)
    network += "; CiA 401 analogue input module (force sensor, 3 x 12-bit A/D codes left-justified in INTEGER16) "
               "on node " + std::to_string(*bus.cia401_node);
  if (ft_sensor)
    network += "; ATI F/T sensor at base " + hex(bus.sensor_base, 2) + " (IDs " + hex(bus.sensor_base << 4u, 3) +
               ".." + hex((bus.sensor_base << 4u) | 0xFu, 3) + ")";
  network += ".";
  if (bus.sensor_base == 0x01 && !ati.network_comment.empty()) network += " Sensor: " + ati.network_comment;
  out += "CM_ \"" + quote_free(network) + "\";\n";
  for (const auto& m : messages) {
    if (!m.comment.empty()) out += "CM_ BO_ " + std::to_string(m.id) + " \"" + quote_free(m.comment) + "\";\n";
    for (const auto& s : m.signals)
      if (!s.comment.empty())
        out += "CM_ SG_ " + std::to_string(m.id) + " " + s.name + " \"" + quote_free(s.comment) + "\";\n";
  }
  for (const auto& c : ati.comments) out += c;
  out += fd_attributes(messages);
  for (const auto& a : ati.attributes) out += a;
  for (const auto& m : messages) {
    for (const auto& s : m.signals) {
      if (s.values.empty()) continue;
      out += "VAL_ " + std::to_string(m.id) + " " + s.name;
      for (const auto& [v, label] : s.values) out += " " + std::to_string(v) + " \"" + quote_free(label) + "\"";
      out += " ;\n";
    }
  }
  for (const auto& v : ati.values) out += v;
  for (const auto& v : ati.valtypes) out += v;
  return out;
}

}  // namespace hil::tools
