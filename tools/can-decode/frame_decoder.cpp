#include "tools/can-decode/frame_decoder.hpp"

#include <cstdarg>
#include <cstdio>
#include <cstring>

#include "drivers/ati/ati_error.hpp"
#include "drivers/ati/status_word.hpp"
#include "drivers/canopen/common.hpp"
#include "drivers/canopen/emcy.hpp"
#include "drivers/canopen/nmt.hpp"
#include "drivers/canopen/pdo_mapping.hpp"
#include "drivers/canopen/sdo_abort.hpp"
#include "drivers/cia401/adc_model.hpp"
#include "drivers/cia401/analog_input_od.hpp"
#include "drivers/cia402/drive_object_dictionary.hpp"
#include "drivers/cia402/fault_codes.hpp"
#include "drivers/cia402/power_state_machine.hpp"
#include "tools/can-decode/code_names.hpp"

namespace hil::tools {

namespace {

namespace cob = hil::canopen::cob;
using hil::can::CanFrame;

__attribute__((format(printf, 1, 2))) std::string fmt(const char* format, ...) {
  char buf[512];
  va_list args;
  va_start(args, format);
  const int n = std::vsnprintf(buf, sizeof buf, format, args);
  va_end(args);
  if (n < 0) return {};
  return std::string(buf, std::min<std::size_t>(static_cast<std::size_t>(n), sizeof buf - 1));
}

const char* kAxis[6] = {"Fx", "Fy", "Fz", "Tx", "Ty", "Tz"};

std::uint32_t le_u32(const std::uint8_t* p, std::size_t n) {
  std::uint32_t v = 0;
  for (std::size_t i = 0; i < n && i < 4; ++i) v |= std::uint32_t{p[i]} << (8 * i);
  return v;
}

std::string quoted(const std::uint8_t* p, std::size_t n) {
  std::string s = "\"";
  for (std::size_t i = 0; i < n; ++i) {
    const char c = static_cast<char>(p[i]);
    if (c >= 0x20 && c < 0x7F && c != '"' && c != '\\') {
      s += c;
    } else {
      s += fmt("\\x%02X", p[i]);
    }
  }
  return s + "\"";
}

std::string malformed(const CanFrame& f, const std::string& why) {
  return "malformed (" + why + "): DLC " + std::to_string(f.length) + " [" + hex_bytes(f.payload()) + "]";
}

std::string controlword_text(std::uint16_t cw) {
  using namespace hil::cia402;
  std::string s = fmt("controlword 0x%04X (%s", cw, to_string(decode_controlword(cw)));
  if (cw & kCwFaultReset) s += ", fault reset bit";
  if (cw & kCwHalt) s += ", halt";
  return s + ")";
}

std::string statusword_text(std::uint16_t sw) {
  using namespace hil::cia402;
  const auto state = decode_statusword(sw);
  std::string s = fmt("statusword 0x%04X (%s", sw, state ? to_string(*state) : "no state pattern");
  if (sw & kSwWarning) s += ", warning";
  if (sw & kSwRemote) s += ", remote";
  if (sw & kSwTargetReached) s += ", target reached";
  if (sw & kSwInternalLimitActive) s += ", internal limit active";
  if (sw & kSwFollowsCommand) s += ", follows target torque";
  return s + ")";
}

std::string torque_text(const char* what, std::int16_t permille, const cia402::DriveScaling& s) {
  return fmt("%s %.3f N·m (%d ‰)", what, s.permille_to_torque(permille), permille);
}

}  // namespace

std::string hex_bytes(std::span<const std::uint8_t> bytes) {
  if (bytes.empty()) return "-";
  std::string s;
  for (std::size_t i = 0; i < bytes.size(); ++i) {
    if (i) s += ' ';
    s += fmt("%02X", bytes[i]);
  }
  return s;
}

FrameDecoder::FrameDecoder(CellBus bus) : bus_(std::move(bus)) {
  bus_.validate();
  drive_od_ = cia402::make_drive_object_dictionary();
}

// ---- naming (stateless) ----------------------------------------------------

std::string FrameDecoder::sensor_name(const CanFrame& f) const {
  const std::uint8_t op = ati::opcode_of(f);
  const auto req = ati::request_length(op);
  if (op == 0x0) return f.length == 0 ? "F/T READ_SG request" : "F/T READ_SG reply 1/2";
  if (op == 0x1) return "F/T READ_SG reply 2/2";
  if (op >= 0x2 && op <= 0x4) {
    if (op == 0x2 && f.length == 1) return "F/T MATRIX_ROW request";
    return "F/T MATRIX_ROW reply " + std::to_string(op - 1) + "/3";
  }
  if (op == 0x6) return "F/T SET_ACTIVE_CAL";
  if (!req) return "F/T " + ati::opcode_name(op);
  return "F/T " + ati::opcode_name(op) + (f.length == *req ? " request" : " reply");
}

std::string FrameDecoder::name(const CanFrame& f) const {
  if (f.extended) return "unknown (extended ID)";
  if (ati::is_base_frame(f, bus_.sensor_base)) return sensor_name(f);
  const std::uint32_t id = f.id;
  const auto node = static_cast<std::uint8_t>(id & 0x7F);
  const std::uint32_t fn = id & 0x780;
  if (id == cob::kNmt) return "NMT";
  if (id == cob::kSync) return "SYNC";
  if (node == 0) return "unknown";
  const bool analog = bus_.cia401_node && node == *bus_.cia401_node;
  const std::string n = (analog ? " analog input node " : " node ") + std::to_string(node);
  if (fn == cob::kEmcyBase) return "EMCY" + n;
  if (fn >= cob::kTpdo1Base && fn <= 0x500) {
    const bool transmit = (fn & 0x80) != 0;  // 0x180, 0x280, 0x380, 0x480
    const unsigned k = transmit ? (fn - cob::kTpdo1Base) / 0x100 + 1 : (fn - cob::kRpdo1Base) / 0x100 + 1;
    return std::string(transmit ? "TPDO" : "RPDO") + std::to_string(k) + n;
  }
  if (fn == cob::kSdoTxBase) return "SDO response" + n;
  if (fn == cob::kSdoRxBase) return "SDO request" + n;
  if (fn == cob::kHeartbeatBase) {
    if (node == bus_.master_node_id) return "heartbeat master" + n;
    return "heartbeat" + n;
  }
  return "unknown";
}

// ---- decoding ----------------------------------------------------------------

DecodedFrame FrameDecoder::decode(const CanFrame& f) {
  DecodedFrame out{name(f), {}};
  // CAN FD carries the drives' PDOs (devices.can_fd, docs/bus.md); every
  // other frame of the cell is classic.
  const std::uint32_t fd_fn = f.id & 0x780;
  const bool fd_pdo = f.fd && !f.extended && (f.id & 0x7F) != 0 && fd_fn >= cob::kTpdo1Base && fd_fn <= 0x500 &&
                      !ati::is_base_frame(f, bus_.sensor_base);
  if (f.extended || (f.fd && !fd_pdo)) {
    out.text = "not a frame of the cell (" + std::string(f.extended ? "29-bit ID" : "CAN FD") +
               "): [" + hex_bytes(f.payload()) + "]";
    return out;
  }
  if (f.rtr) {
    out.text = "remote request DLC " + std::to_string(f.length) + " (the cell uses none)";
    return out;
  }
  if (ati::is_base_frame(f, bus_.sensor_base)) return decode_sensor(f);
  const std::uint32_t id = f.id;
  const auto node = static_cast<std::uint8_t>(id & 0x7F);
  const std::uint32_t fn = id & 0x780;
  if (id == cob::kNmt) return decode_nmt(f);
  if (id == cob::kSync) return decode_sync(f);
  if (node != 0) {
    if (fn == cob::kEmcyBase) return decode_emcy(f);
    if (fn >= cob::kTpdo1Base && fn <= 0x500) {
      const bool transmit = (fn & 0x80) != 0;
      const unsigned k = transmit ? (fn - cob::kTpdo1Base) / 0x100 + 1 : (fn - cob::kRpdo1Base) / 0x100 + 1;
      return decode_pdo(f, transmit, k, node);
    }
    if (fn == cob::kSdoTxBase) return decode_sdo(f, false, node);
    if (fn == cob::kSdoRxBase) return decode_sdo(f, true, node);
    if (fn == cob::kHeartbeatBase) return decode_heartbeat(f, node);
  }
  out.text = "[" + hex_bytes(f.payload()) + "]";
  return out;
}

DecodedFrame FrameDecoder::decode_nmt(const CanFrame& f) const {
  DecodedFrame out{"NMT", {}};
  if (f.length != 2) {
    out.text = malformed(f, "an NMT command has 2 bytes");
    return out;
  }
  const std::uint8_t cs = f.data[0];
  const std::uint8_t target = f.data[1];
  const char* cmd = nullptr;
  switch (cs) {
    case 0x01: case 0x02: case 0x80: case 0x81: case 0x82:
      cmd = canopen::to_string(static_cast<canopen::NmtCommand>(cs));
      break;
    default: break;
  }
  const std::string who = target == 0 ? "all nodes" : "node " + std::to_string(target);
  out.text = cmd ? std::string(cmd) + " -> " + who
                 : fmt("unknown command specifier 0x%02X -> %s", cs, who.c_str());
  return out;
}

DecodedFrame FrameDecoder::decode_sync(const CanFrame& f) const {
  DecodedFrame out{"SYNC", {}};
  if (f.length == 0) {
    out.text = "(no counter)";
  } else if (f.length == 1) {
    out.text = "counter " + std::to_string(f.data[0]);
  } else {
    out.text = malformed(f, "SYNC has 0 or 1 byte");
  }
  return out;
}

DecodedFrame FrameDecoder::decode_emcy(const CanFrame& f) const {
  DecodedFrame out{name(f), {}};
  const auto m = canopen::decode_emcy(f);
  if (!m) {
    out.text = malformed(f, "EMCY has 8 bytes");
    return out;
  }
  if (m->is_reset()) {
    out.text = fmt("error reset (0x0000), register 0x%02X (%s)", m->error_register,
                   error_register_names(m->error_register).c_str());
    return out;
  }
  out.text = fmt("error 0x%04X %s, register 0x%02X (%s), manufacturer [%s]", m->error_code,
                 emcy_code_name(m->error_code).c_str(), m->error_register,
                 error_register_names(m->error_register).c_str(),
                 hex_bytes(m->manufacturer).c_str());
  if (bus_.cia401_node && (f.id & 0x7F) == *bus_.cia401_node && m->error_code == cia401::kEmcyInputOverRange) {
    out.text += fmt(": analog input over range, channel mask 0x%02X", m->manufacturer[0]);
  } else if (const auto why = cia402::describe_comm_fault(m->error_code, m->manufacturer[0]); !why.empty()) {
    out.text += ": " + std::string(why.substr(0, why.find(':')));  // the reason, not the advice
  }
  return out;
}

DecodedFrame FrameDecoder::decode_analog_pdo(const CanFrame& f, bool transmit, unsigned k) const {
  DecodedFrame out{name(f), {}};
  if (!transmit || k != 1) {
    out.text = "[" + hex_bytes(f.payload()) + "] (not in the CiA 401 module's mapping: TPDO1 only)";
    return out;
  }
  canopen::PdoPayload p(cia401::default_tpdo1_mapping());
  if (!p.assign(f.payload())) {
    out.text = malformed(f, "shorter than the " + std::to_string(p.size_bytes()) + "-byte TPDO1 {0x6401:01..03}");
    return out;
  }
  static constexpr const char* kAxis[] = {"x", "y", "z"};
  for (std::size_t i = 0; i < cia401::kChannelCount; ++i) {
    const auto v = p.get_position<std::int16_t>(i);
    out.text += fmt("%sinput %s %d counts (0x6401 %d)", i ? ", " : "", kAxis[i],
                    cia401::code_from_object_value(v), v);
  }
  if (f.length > p.size_bytes())
    out.text += " (+" + std::to_string(f.length - p.size_bytes()) + " bytes beyond the mapping)";
  return out;
}

DecodedFrame FrameDecoder::decode_pdo(const CanFrame& f, bool transmit, unsigned k,
                                      std::uint8_t node) const {
  DecodedFrame out{name(f), {}};
  if (bus_.cia401_node && node == *bus_.cia401_node) return decode_analog_pdo(f, transmit, k);
  const DriveNode* drive = bus_.drive(node);
  canopen::PdoMapping mapping;
  // A TPDO1 of 16 bytes or more can only be the CAN FD layout with the load-side encoder.
  const bool fd_load_tpdo1 = transmit && k == 1 && f.fd && f.length >= 16;
  if (drive) {
    if (!transmit && k == 1) mapping = cia402::default_rpdo1_mapping();
    if (transmit && k == 1)
      mapping = fd_load_tpdo1 ? cia402::default_tpdo1_fd_load_mapping() : cia402::default_tpdo1_mapping();
    if (transmit && k == 2) mapping = cia402::default_tpdo2_mapping();
    if (transmit && k == 3) mapping = cia402::default_tpdo3_load_mapping();
  }
  if (mapping.empty()) {
    out.text = "[" + hex_bytes(f.payload()) + "] (" +
               (drive ? "not in the default CST mapping" : "node not in --nodes") + ")";
    return out;
  }
  canopen::PdoPayload p(mapping, f.fd ? canopen::PdoFrameFormat::fd_brs() : canopen::PdoFrameFormat::classic());
  if (!p.assign(f.payload())) {
    out.text = malformed(f, "shorter than the " + std::to_string(p.size_bytes()) + "-byte default mapping");
    return out;
  }
  const cia402::DriveScaling s = bus_.scaling(*drive);
  namespace o = cia402::obj;
  if (!transmit) {
    out.text = controlword_text(p.get<std::uint16_t>(o::kControlword, 0)) + ", " +
               torque_text("target torque", p.get<std::int16_t>(o::kTargetTorque, 0), s);
  } else if (k == 3) {
    out.text = load_text(p);
  } else if (k == 1) {
    const auto pos = p.get<std::int32_t>(o::kPositionActual, 0);
    const auto vel = p.get<std::int32_t>(o::kVelocityActual, 0);
    out.text = fmt("position %.6f rad (%d counts), velocity %.6f rad/s (%d counts/s)",
                   s.counts_to_position(pos), pos, s.counts_to_velocity(vel), vel);
    if (fd_load_tpdo1) out.text += "; " + load_text(p);
  } else {
    out.text = statusword_text(p.get<std::uint16_t>(o::kStatusword, 0)) + ", " +
               torque_text("torque actual", p.get<std::int16_t>(o::kTorqueActual, 0), s);
  }
  // The cell's mappings (4, 8, 16 bytes) are FD lengths: an FD frame of them has no padding.
  if (f.length > p.size_bytes())
    out.text += " (+" + std::to_string(f.length - p.size_bytes()) + " bytes beyond the mapping)";
  return out;
}

std::string FrameDecoder::load_text(const canopen::PdoPayload& p) const {
  namespace o = cia402::obj;
  const auto pos = p.get<std::int32_t>(o::kAdditionalPositionActual, 1);
  const auto vel = p.get<std::int32_t>(o::kAdditionalVelocityActual, 1);
  if (bus_.load_counts_per_rev == 0)
    return fmt("load-side position %d counts, velocity %d counts/s (give --load-counts-per-rev for rad)", pos, vel);
  cia402::DriveScaling load;
  load.encoder_increments = bus_.load_counts_per_rev;
  return fmt("load-side position %.6f rad (%d counts), velocity %.6f rad/s (%d counts/s)",
             load.counts_to_position(pos), pos, load.counts_to_velocity(vel), vel);
}

std::string FrameDecoder::object_label(std::uint16_t index, std::uint8_t sub) const {
  std::string s = canopen::format_address(index, sub);
  const auto* obj = drive_od_.object(index);
  const auto* entry = drive_od_.entry(index, sub);
  if (obj && entry) {
    s += " " + (obj->kind == canopen::ObjectKind::kVar ? obj->name : obj->name + " / " + entry->name);
  } else if (obj) {
    s += " " + obj->name;
  }
  return s;
}

std::string FrameDecoder::sdo_value(std::uint16_t index, std::uint8_t sub, const std::uint8_t* d,
                                    std::size_t n) const {
  using canopen::DataType;
  const auto* entry = drive_od_.entry(index, sub);
  const DataType type = entry ? entry->type : DataType::kUnsigned32;
  const std::uint32_t u = le_u32(d, n);
  switch (type) {
    case DataType::kVisibleString: return quoted(d, n);
    case DataType::kReal32:
      if (n == 4) {
        float v;
        std::memcpy(&v, &u, 4);
        return fmt("%g", static_cast<double>(v));
      }
      break;
    case DataType::kInteger8:
    case DataType::kInteger16:
    case DataType::kInteger32: {
      if (n == 0 || n > 4) break;
      const unsigned bits = static_cast<unsigned>(8 * n);
      std::int64_t v = u;
      if (bits < 64 && (u >> (bits - 1)) & 1) v -= std::int64_t{1} << bits;
      return fmt("%lld (0x%0*X)", static_cast<long long>(v), static_cast<int>(2 * n), u);
    }
    default: break;
  }
  std::string s = fmt("%u (0x%0*X)", u, static_cast<int>(2 * n), u);
  const bool mapping_record = (index >= 0x1600 && index <= 0x17FF) || (index >= 0x1A00 && index <= 0x1BFF);
  if (mapping_record && sub >= 1 && n == 4 && u != 0) {
    const auto e = canopen::PdoMapEntry::from_raw(u);
    s += " = " + canopen::format_address(e.index, e.subindex) + ", " + std::to_string(e.bits) + " bits";
  }
  return s;
}

DecodedFrame FrameDecoder::decode_sdo(const CanFrame& f, bool request, std::uint8_t node) {
  DecodedFrame out{name(f), {}};
  if (f.length != 8) {
    out.text = malformed(f, "an SDO frame has 8 bytes");
    return out;
  }
  const std::uint8_t b = f.data[0];
  const unsigned cs = b >> 5;
  const auto dir = request ? SdoDirection::kRequest : SdoDirection::kResponse;
  const std::string cmd = sdo_command_name(b, dir);
  const auto index = static_cast<std::uint16_t>(f.data[1] | (f.data[2] << 8));
  const std::uint8_t sub = f.data[3];
  const std::string obj = object_label(index, sub);
  const std::uint32_t data32 = le_u32(&f.data[4], 4);
  const bool expedited = (b & 0x02) != 0, size_indicated = (b & 0x01) != 0;
  const std::size_t n_exp = size_indicated ? 4 - ((b >> 2) & 3) : 4;
  const std::size_t n_seg = 7 - ((b >> 1) & 7);

  if (cs == 4) {
    const auto code = static_cast<canopen::SdoAbortCode>(data32);
    out.text = fmt("abort %s: 0x%08X %s", obj.c_str(), data32, canopen::to_string(code));
    if (!request) uploads_.erase(node);
    return out;
  }
  if (request) {
    switch (cs) {
      case 1:
        if (expedited) {
          out.text = "write " + obj + " = " + sdo_value(index, sub, &f.data[4], n_exp) + " [" + cmd + "]";
        } else {
          out.text = cmd + " " + obj + (size_indicated ? ", " + std::to_string(data32) + " bytes" : "");
        }
        return out;
      case 2: out.text = "read " + obj; return out;
      case 0: out.text = cmd + ": [" + hex_bytes({&f.data[1], n_seg}) + "]"; return out;
      default: out.text = cmd; return out;
    }
  }
  switch (cs) {
    case 3: out.text = "write " + obj + " ok"; return out;
    case 2:
      if (expedited) {
        out.text = "read " + obj + " = " + sdo_value(index, sub, &f.data[4], n_exp) + " [" + cmd + "]";
      } else {
        uploads_[node] = SdoUpload{index, sub, {}};
        out.text = "read " + obj + ": segmented" +
                   (size_indicated ? ", " + std::to_string(data32) + " bytes follow" : "");
      }
      return out;
    case 0: {
      out.text = cmd + ": [" + hex_bytes({&f.data[1], n_seg}) + "]";
      auto it = uploads_.find(node);
      if (it != uploads_.end()) {
        it->second.data.insert(it->second.data.end(), &f.data[1], &f.data[1] + n_seg);
        if (b & 0x01) {
          const auto& u = it->second;
          out.text += "; upload complete: " + object_label(u.index, u.subindex) + " = " +
                      sdo_value(u.index, u.subindex, u.data.data(), u.data.size());
          uploads_.erase(it);
        }
      }
      return out;
    }
    default: out.text = cmd; return out;
  }
}

DecodedFrame FrameDecoder::decode_heartbeat(const CanFrame& f, std::uint8_t node) const {
  DecodedFrame out{name(f), {}};
  if (f.length != 1) {
    out.text = malformed(f, "a heartbeat has 1 byte");
    return out;
  }
  const auto state = canopen::nmt_state_from_byte(f.data[0]);
  if (!state) {
    out.text = fmt("unknown state byte 0x%02X", f.data[0]);
  } else if (*state == canopen::NmtState::kInitialising) {
    out.text = "boot-up";
  } else {
    out.text = canopen::to_string(*state);
  }
  if (f.data[0] & 0x80) out.text += " (toggle bit set)";
  (void)node;
  return out;
}

void FrameDecoder::update_calibration() {
  si_matrix_.reset();
  if (!counts_) return;
  for (const auto& row : matrix_seen_)
    for (bool seen : row)
      if (!seen) return;
  try {
    si_matrix_ = ati::GaugeModel::si_matrix(matrix_, *counts_, units_);
  } catch (const ati::AtiError&) {
    si_matrix_.reset();
  }
}

DecodedFrame FrameDecoder::decode_sensor(const CanFrame& f) {
  DecodedFrame out{sensor_name(f), {}};
  const std::uint8_t op = ati::opcode_of(f);
  const auto bad = [&](const char* expected) {
    out.text = malformed(f, expected);
    return out;
  };
  switch (op) {
    case 0x0: {
      if (f.length == 0) {
        out.text = "(poll)";
        return out;
      }
      const auto r = ati::decode_sg_first(f);
      if (!r) return bad("request DLC 0 or reply DLC 8");
      sg_first_ = r;
      out.text = fmt("status 0x%04X (%s), sg0 %d, sg2 %d, sg4 %d", r->status,
                     ati::describe_status(r->status).c_str(), r->sg_even[0], r->sg_even[1], r->sg_even[2]);
      return out;
    }
    case 0x1: {
      const auto r = ati::decode_sg_second(f);
      if (!r) return bad("reply DLC 6");
      out.text = fmt("sg1 %d, sg3 %d, sg5 %d", r->sg_odd[0], r->sg_odd[1], r->sg_odd[2]);
      if (!sg_first_) {
        out.text += "; no first reply before it (out of order)";
        return out;
      }
      const ati::Gauges g = ati::merge_gauges(*sg_first_, *r);
      const std::uint16_t status = sg_first_->status;
      sg_first_.reset();
      out.text += fmt("; gauges [%d %d %d %d %d %d]", g[0], g[1], g[2], g[3], g[4], g[5]);
      if (si_matrix_) {
        ati::Vector6d sg;
        for (int i = 0; i < 6; ++i) sg(i) = g[i];
        const ati::Vector6d w = *si_matrix_ * sg;
        out.text += fmt("; wrench F = (%.3f, %.3f, %.3f) N, T = (%.4f, %.4f, %.4f) N·m (calibration from the log, no tare%s)",
                        w(0), w(1), w(2), w(3), w(4), w(5),
                        units_seen_ ? "" : "; no UNIT_CODES reply: N and N-m assumed");
      } else {
        out.text += " (raw: no MATRIX_ROW and COUNTS_PER_UNIT replies seen yet)";
      }
      if (ati::is_critical(status)) out.text += "; SENSOR FAULT";
      return out;
    }
    case 0x2:
    case 0x3:
    case 0x4: {
      if (op == 0x2 && f.length == 1) {
        if (f.data[0] > 5) {
          matrix_row_requested_.reset();
          out.text = fmt("row %u (invalid: rows are 0..5)", f.data[0]);
        } else {
          matrix_row_requested_ = f.data[0];
          out.text = fmt("row %u (%s)", f.data[0], kAxis[f.data[0]]);
        }
        return out;
      }
      const auto part = ati::decode_matrix_row_part(f);
      if (!part) return bad(op == 0x2 ? "request DLC 1 or reply DLC 8" : "reply DLC 8");
      const int c0 = 2 * part->part, c1 = c0 + 1;
      const std::string coeffs = fmt("SG%d %.7g, SG%d %.7g", c0, static_cast<double>(part->coefficients[0]),
                                     c1, static_cast<double>(part->coefficients[1]));
      if (matrix_row_requested_) {
        const int row = *matrix_row_requested_;
        matrix_(row, c0) = part->coefficients[0];
        matrix_(row, c1) = part->coefficients[1];
        matrix_seen_[row][part->part] = true;
        update_calibration();
        out.text = fmt("row %d (%s): ", row, kAxis[row]) + coeffs;
        if (part->part == 2 && si_matrix_) out.text += "; calibration complete";
      } else {
        out.text = "row unknown (request not in the log): " + coeffs;
      }
      return out;
    }
    case 0x5: {
      if (f.length == 0) return out;
      const auto s = ati::decode_serial(f);
      if (!s) return bad("request DLC 0 or reply DLC 8");
      out.text = quoted(reinterpret_cast<const std::uint8_t*>(s->data()), s->size());
      return out;
    }
    case 0x6: {
      if (f.length != 1) return bad("DLC 1");
      if (set_cal_pending_) {
        set_cal_pending_ = false;
        out.name += " reply";
        out.text = fmt("active calibration %u (echo)", f.data[0]);
      } else {
        set_cal_pending_ = true;
        out.name += " request";
        out.text = fmt("calibration %u", f.data[0]);
        // A new slot: the matrix read before it no longer applies.
        matrix_seen_ = {};
        update_calibration();
      }
      return out;
    }
    case 0x7: {
      if (f.length == 0) return out;
      const auto c = ati::decode_counts(f);
      if (!c) return bad("request DLC 0 or reply DLC 8");
      counts_ = c;
      update_calibration();
      out.text = fmt("%u counts per force unit, %u counts per torque unit", c->counts_per_force,
                     c->counts_per_torque);
      if (si_matrix_) out.text += "; calibration complete";
      return out;
    }
    case 0x8: {
      if (f.length == 0) return out;
      const auto u = ati::decode_unit_codes(f);
      if (!u) return bad("request DLC 0 or reply DLC 2");
      units_ = *u;
      units_seen_ = true;
      update_calibration();
      out.text = "force " + ati::force_unit_name(u->force) + ", torque " + ati::torque_unit_name(u->torque);
      return out;
    }
    case 0x9: {
      if (f.length == 1) {
        out.text = fmt("index %u", f.data[0]);
        return out;
      }
      const auto v = ati::decode_diag_adc(f);
      if (!v) return bad("request DLC 1 or reply DLC 2");
      out.text = fmt("value %u", *v);
      return out;
    }
    case 0xC:
      if (f.length != 0) return bad("DLC 0");
      out.text = "(board returns to calibration 0)";
      return out;
    case 0xD:
      if (f.length == 1) {
        out.text = fmt("new base 0x%02X (effective at the next power-up)", f.data[0] & 0x7F);
        return out;
      }
      if (f.length != 0) return bad("request DLC 1 or reply DLC 0");
      out.text = "(acknowledged)";
      return out;
    case 0xE:
      if (f.length == 1) {
        out.text = fmt("divisor %u = %u bit/s (effective at the next power-up)", f.data[0],
                       ati::baud_from_divisor_code(f.data[0]));
        return out;
      }
      if (f.length != 0) return bad("request DLC 1 or reply DLC 0");
      out.text = "(acknowledged)";
      return out;
    case 0xF: {
      if (f.length == 0) return out;
      const auto v = ati::decode_firmware(f);
      if (!v) return bad("request DLC 0 or reply DLC 4");
      out.text = "version " + v->to_string();
      return out;
    }
    default:
      out.text = "opcode not used by the protocol: [" + hex_bytes(f.payload()) + "]";
      return out;
  }
}

}  // namespace hil::tools
