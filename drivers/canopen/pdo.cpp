#include "drivers/canopen/pdo.hpp"

#include <algorithm>

namespace hil::canopen {

namespace {

std::uint16_t comm_index(bool tpdo, unsigned k) {
  return static_cast<std::uint16_t>((tpdo ? od::kTpdoCommunication : od::kRpdoCommunication) + (k - 1));
}
std::uint16_t map_index(bool tpdo, unsigned k) {
  return static_cast<std::uint16_t>((tpdo ? od::kTpdoMapping : od::kRpdoMapping) + (k - 1));
}

std::uint32_t od_u32(const ObjectDictionary& od, std::uint16_t index, std::uint8_t sub,
                     std::uint32_t fallback = 0) noexcept {
  const auto b = od.bytes(index, sub);
  return b.size() == 4 ? get_le<std::uint32_t>(b.data()) : fallback;
}
std::uint16_t od_u16(const ObjectDictionary& od, std::uint16_t index, std::uint8_t sub) noexcept {
  const auto b = od.bytes(index, sub);
  return b.size() == 2 ? get_le<std::uint16_t>(b.data()) : 0;
}
std::uint8_t od_u8(const ObjectDictionary& od, std::uint16_t index, std::uint8_t sub,
                   std::uint8_t fallback = 0) noexcept {
  const auto b = od.bytes(index, sub);
  return b.size() == 1 ? b[0] : fallback;
}

/// Bit length of a dummy entry (index 0x0001..0x0007 = DEFTYPE).
std::size_t dummy_bits(std::uint16_t index) noexcept {
  return size_bits(static_cast<DataType>(index));
}

bool transmission_type_allowed(std::uint8_t type) noexcept {
  return type <= transmission::kSynchronousMax || type == transmission::kEventManufacturer ||
         type == transmission::kEventProfile;
}

std::string pdo_name(bool tpdo, unsigned k) { return (tpdo ? "TPDO" : "RPDO") + std::to_string(k); }

}  // namespace

PdoEngine::PdoEngine(ObjectDictionary& od, can::CanBus& bus, NodeId node_id, EmcyProducer* emcy,
                     PdoFrameFormat format)
    : od_(od), bus_(bus), node_id_(node_id), emcy_(emcy), format_(format) {
  validate_node_id(node_id, "PDO engine node ID");
  for (bool tpdo : {false, true}) {
    for (unsigned k = 1; k <= od::kPdoCount; ++k) {
      if (!od.contains(comm_index(tpdo, k), od::kPdoCobId) || !od.contains(map_index(tpdo, k), 0)) {
        throw CanopenError("PDO engine: " + pdo_name(tpdo, k) + " records " +
                           format_address(comm_index(tpdo, k), 0).substr(0, 6) + "/" +
                           format_address(map_index(tpdo, k), 0).substr(0, 6) +
                           " are missing (call add_communication_objects first)");
      }
    }
  }
  install_hooks();
  reload();
}

void PdoEngine::install_hooks() {
  for (bool tpdo : {false, true}) {
    for (unsigned k = 1; k <= od::kPdoCount; ++k) {
      od_.add_write_hook(comm_index(tpdo, k), [this, tpdo, k](const OdWrite& w) {
        return check_comm_write(tpdo, k, w);
      });
      od_.add_write_hook(map_index(tpdo, k), [this, tpdo, k](const OdWrite& w) {
        return check_map_write(tpdo, k, w);
      });
      auto reload_one = [this, tpdo, k](std::uint16_t, std::uint8_t, WriteOrigin) {
        std::string error;
        load(tpdo, k, &error);
      };
      od_.add_written_callback(comm_index(tpdo, k), reload_one);
      od_.add_written_callback(map_index(tpdo, k), reload_one);
    }
  }
}

SdoAbortCode PdoEngine::check_entry(bool tpdo, std::uint32_t raw) const noexcept {
  const PdoMapEntry e = PdoMapEntry::from_raw(raw);
  if (e.is_dummy()) {
    return e.bits == dummy_bits(e.index) ? SdoAbortCode::kOk : SdoAbortCode::kNotMappable;
  }
  const OdEntry* def = od_.entry(e.index, e.subindex);
  if (!def) {
    return od_.contains(e.index) ? SdoAbortCode::kSubindexDoesNotExist
                                 : SdoAbortCode::kObjectDoesNotExist;
  }
  if (!def->pdo_mappable || def->type == DataType::kVisibleString) return SdoAbortCode::kNotMappable;
  if (tpdo ? !is_readable(def->access) : !is_writable(def->access)) return SdoAbortCode::kNotMappable;
  if (e.bits != size_bits(def->type)) return SdoAbortCode::kNotMappable;
  return SdoAbortCode::kOk;
}

SdoAbortCode PdoEngine::check_comm_write(bool tpdo, unsigned k, const OdWrite& w) const noexcept {
  const std::uint16_t comm = comm_index(tpdo, k);
  const std::uint32_t current = od_u32(od_, comm, od::kPdoCobId, cob::kInvalidBit);
  const bool valid_now = (current & cob::kInvalidBit) == 0;
  switch (w.subindex) {
    case od::kPdoCobId: {
      const std::uint32_t v = get_le<std::uint32_t>(w.data.data());
      if (v & cob::kExtendedBit) return SdoAbortCode::kValueRange;
      const std::uint32_t id = v & 0x1FFFFFFFu;
      if (id > can::kMaxStandardId || id == 0) return SdoAbortCode::kValueRange;
      const bool valid_new = (v & cob::kInvalidBit) == 0;
      if (valid_now && valid_new && id != (current & 0x1FFFFFFFu)) return SdoAbortCode::kValueRange;
      if (!valid_now && valid_new) {
        // Becoming valid: the mapping in the OD must be usable.
        const std::uint16_t map = map_index(tpdo, k);
        const std::uint8_t n = od_u8(od_, map, 0);
        std::size_t bits = 0;
        for (std::uint8_t s = 1; s <= n; ++s) {
          const std::uint32_t raw = od_u32(od_, map, s);
          if (check_entry(tpdo, raw) != SdoAbortCode::kOk) return SdoAbortCode::kParameterIncompatible;
          bits += raw & 0xFF;
        }
        if (bits > format_.max_bits()) return SdoAbortCode::kPdoLengthExceeded;
      }
      return SdoAbortCode::kOk;
    }
    case od::kPdoTransmissionType:
      return transmission_type_allowed(w.data[0]) ? SdoAbortCode::kOk : SdoAbortCode::kValueRange;
    case od::kPdoInhibitTime:
      return (tpdo && valid_now) ? SdoAbortCode::kValueRange : SdoAbortCode::kOk;
    default:
      return SdoAbortCode::kOk;
  }
}

SdoAbortCode PdoEngine::check_map_write(bool tpdo, unsigned k, const OdWrite& w) const noexcept {
  if (w.origin == WriteOrigin::kLocal) return SdoAbortCode::kOk;  // the device's own defaults
  if (operational_) return SdoAbortCode::kDeviceState;
  const std::uint32_t cob_raw = od_u32(od_, comm_index(tpdo, k), od::kPdoCobId, cob::kInvalidBit);
  if ((cob_raw & cob::kInvalidBit) == 0) return SdoAbortCode::kUnsupportedAccess;
  const std::uint16_t map = map_index(tpdo, k);
  if (w.subindex == 0) {
    const std::uint8_t n = w.data[0];
    if (n > od::kMaxMappedObjects) return SdoAbortCode::kValueRange;
    std::size_t bits = 0;
    for (std::uint8_t s = 1; s <= n; ++s) {
      const std::uint32_t raw = od_u32(od_, map, s);
      const SdoAbortCode code = check_entry(tpdo, raw);
      if (code != SdoAbortCode::kOk) return code;
      bits += raw & 0xFF;
    }
    return bits > format_.max_bits() ? SdoAbortCode::kPdoLengthExceeded : SdoAbortCode::kOk;
  }
  if (od_u8(od_, map, 0) != 0) return SdoAbortCode::kUnsupportedAccess;
  const std::uint32_t raw = get_le<std::uint32_t>(w.data.data());
  if (raw == 0) return SdoAbortCode::kOk;
  return check_entry(tpdo, raw);
}

bool PdoEngine::load(bool tpdo, unsigned k, std::string* error) noexcept {
  Pdo& p = (tpdo ? tpdo_ : rpdo_)[k - 1];
  const std::uint16_t comm = comm_index(tpdo, k), map = map_index(tpdo, k);
  const std::uint32_t cob_raw = od_u32(od_, comm, od::kPdoCobId, cob::kInvalidBit);
  const std::uint16_t trigger_index = p.trigger_index;  // the device's choice survives a remap
  const std::uint8_t trigger_subindex = p.trigger_subindex;
  p = Pdo{};
  p.trigger_index = trigger_index;
  p.trigger_subindex = trigger_subindex;
  p.cob_id = cob_raw & 0x1FFFFFFFu;
  p.transmission_type = od_u8(od_, comm, od::kPdoTransmissionType, transmission::kEventProfile);
  p.inhibit_100us = tpdo ? od_u16(od_, comm, od::kPdoInhibitTime) : 0;
  p.event_timer_ms = od_u16(od_, comm, od::kPdoEventTimer);
  const bool cob_valid = (cob_raw & cob::kInvalidBit) == 0 && (cob_raw & cob::kExtendedBit) == 0 &&
                         p.cob_id <= can::kMaxStandardId;
  const std::uint8_t n = od_u8(od_, map, 0);
  std::size_t bits = 0;
  bool ok = n <= od::kMaxMappedObjects;
  // Kept: building the error text and the mapping allocates (setup or an SDO
  // remap, not the cycle); out of memory marks the PDO invalid. No send here.
  try {
    for (std::uint8_t s = 1; ok && s <= n; ++s) {
      const std::uint32_t raw = od_u32(od_, map, s);
      const SdoAbortCode code = check_entry(tpdo, raw);
      const PdoMapEntry e = PdoMapEntry::from_raw(raw);
      if (code != SdoAbortCode::kOk) {
        if (error) {
          *error = pdo_name(tpdo, k) + " mapping entry " + std::to_string(s) + " (" +
                   format_address(e.index, e.subindex) + ", " + std::to_string(e.bits) +
                   " bits) is not usable: " + to_string(code);
        }
        ok = false;
        break;
      }
      p.map.push_back({e.index, e.subindex, e.bits, e.is_dummy()});
      bits += e.bits;
    }
    if (ok && bits > format_.max_bits()) {
      if (error) *error = too_long(tpdo, k, bits);
      ok = false;
    }
    if (ok && cob_valid && !transmission_type_allowed(p.transmission_type)) {
      if (error) *error = pdo_name(tpdo, k) + " transmission type " +
                          std::to_string(p.transmission_type) + " is not supported";
      ok = false;
    }
  } catch (...) {
    ok = false;
  }
  if (!ok) p.map.clear();
  p.bytes = (bits + 7) / 8;
  p.valid = ok && cob_valid && !p.map.empty();
  return ok;
}

std::string PdoEngine::too_long(bool tpdo, unsigned k, std::size_t bits) const {
  return pdo_name(tpdo, k) + " mapping has " + std::to_string(bits) +
         (format_.fd ? " bits (max 512 on CAN FD)" : " bits (max 64)");
}

void PdoEngine::reload() noexcept {
  config_errors_.clear();
  for (bool tpdo : {false, true}) {
    for (unsigned k = 1; k <= od::kPdoCount; ++k) {
      std::string error;
      if (!load(tpdo, k, &error)) {
        try {  // kept: out of memory loses the diagnostic text only (no send)
          config_errors_.push_back(error);
        } catch (...) {
        }
      }
    }
  }
}

void PdoEngine::set_operational(bool operational) noexcept {
  if (operational == operational_) return;
  operational_ = operational;
  for (Pdo& p : rpdo_) p.latched = false;
  for (Pdo& p : tpdo_) {
    p.sync_count = 0;
    p.have_sent = false;
    p.requested = false;
  }
}

std::size_t PdoEngine::pack(const Pdo& p, Bytes& out) const noexcept {
  out.fill(0);
  std::size_t offset = 0;
  for (const Mapped& m : p.map) {
    if (!m.dummy) {
      const auto b = od_.bytes(m.index, m.subindex);
      if (b.size() * 8 >= m.bits) copy_bits(out.data(), offset, b.data(), 0, m.bits);
    }
    offset += m.bits;
  }
  return p.bytes;
}

void PdoEngine::unpack(const Pdo& p, const std::uint8_t* data) noexcept {
  std::size_t offset = 0;
  for (const Mapped& m : p.map) {
    if (!m.dummy) {
      std::uint8_t value[8] = {};  // one object: at most 64 bits (check_entry)
      copy_bits(value, 0, data, offset, m.bits);
      const std::size_t n = (m.bits + 7) / 8;
      if (od_.write(m.index, m.subindex, {value, n}, WriteOrigin::kRpdo) != SdoAbortCode::kOk) {
        ++stats_.rpdo_write_refused;
      }
    }
    offset += m.bits;
  }
}

bool PdoEngine::handle(const can::CanFrame& frame, std::uint64_t now_us) {
  (void)now_us;
  if (frame.extended || frame.rtr) return false;
  for (Pdo& p : rpdo_) {
    if (!p.valid || p.cob_id != frame.id) continue;
    if (!operational_) return true;
    if (frame.length < p.bytes) {
      ++stats_.rpdos_short;
      if (emcy_) emcy_->report(emcy_code::kPdoLength, error_register::kCommunication);
      return true;
    }
    // An FD frame carries the mapped bytes padded to the next FD length.
    const std::size_t expected = frame.fd ? PdoFrameFormat::fd_brs().frame_length(p.bytes) : p.bytes;
    if (frame.length > expected) {
      ++stats_.rpdos_long;
      if (emcy_) emcy_->report(emcy_code::kPdoLengthExceeded, error_register::kCommunication);
    } else if (emcy_) {
      emcy_->clear(emcy_code::kPdoLength);
      emcy_->clear(emcy_code::kPdoLengthExceeded);
    }
    ++stats_.rpdos_received;
    if (p.transmission_type <= transmission::kSynchronousMax) {
      std::copy(frame.data.begin(), frame.data.end(), p.latch.begin());
      p.latched = true;
    } else {
      unpack(p, frame.data.data());
    }
    return true;
  }
  return false;
}

unsigned PdoEngine::apply_sync_rpdos(std::uint64_t now_us) noexcept {
  (void)now_us;
  if (!operational_) return 0;
  unsigned n = 0;
  for (Pdo& p : rpdo_) {
    if (!p.valid || !p.latched) continue;
    p.latched = false;
    unpack(p, p.latch.data());
    ++n;
  }
  return n;
}

bool PdoEngine::transmit(Pdo& p, const Bytes& data, std::uint64_t now_us) noexcept {
  // COB-ID checked (11 bit) and p.bytes <= format_.max_bits() / 8 in load().
  const can::CanFrame frame = make_pdo_frame(p.cob_id, {data.data(), p.bytes}, format_);
  if (stats_.tpdo_sends.record(bus_.try_send(frame))) return false;
  p.last_data = data;
  p.have_sent = true;
  p.last_sent_us = now_us;
  p.event_timer_start_us = now_us;
  p.requested = false;
  return true;
}

unsigned PdoEngine::send_sync_tpdos(std::uint64_t now_us) noexcept {
  if (!operational_) return 0;
  unsigned sent = 0;
  Bytes data{};
  for (Pdo& p : tpdo_) {
    if (!p.valid || p.transmission_type > transmission::kSynchronousMax) continue;
    if (p.transmission_type == transmission::kSynchronousAcyclic) {
      pack(p, data);
      if (p.have_sent && !p.requested && data == p.last_data) continue;
    } else {
      if (++p.sync_count < p.transmission_type) continue;
      p.sync_count = 0;
      pack(p, data);
    }
    if (transmit(p, data, now_us)) ++sent;
  }
  return sent;
}

unsigned PdoEngine::process(std::uint64_t now_us) noexcept {
  if (!operational_) return 0;
  unsigned sent = 0;
  Bytes data{};
  for (Pdo& p : tpdo_) {
    if (!p.valid || p.transmission_type <= transmission::kSynchronousMax) continue;
    pack(p, data);
    const bool changed = !p.have_sent || p.requested || trigger_changed(p, data);
    const bool timer_due = p.event_timer_ms != 0 && p.have_sent &&
                           now_us >= p.event_timer_start_us + std::uint64_t{p.event_timer_ms} * 1000;
    if (!changed && !timer_due) continue;
    const bool inhibited = p.have_sent && p.inhibit_100us != 0 &&
                           now_us < p.last_sent_us + std::uint64_t{p.inhibit_100us} * 100;
    if (inhibited) continue;
    if (transmit(p, data, now_us)) ++sent;
  }
  return sent;
}

void PdoEngine::set_event_trigger(unsigned k, std::uint16_t index, std::uint8_t subindex) noexcept {
  if (k < 1 || k > od::kPdoCount) return;
  tpdo_[k - 1].trigger_index = index;
  tpdo_[k - 1].trigger_subindex = subindex;
}

bool PdoEngine::trigger_changed(const Pdo& p, const Bytes& data) noexcept {
  // The trigger object's bit range in the packed payload (little-endian bit order).
  std::size_t offset = 0;
  for (const Mapped& e : p.map) {
    if (!e.dummy && p.trigger_index != 0 && e.index == p.trigger_index &&
        e.subindex == p.trigger_subindex) {
      for (std::size_t b = offset; b < offset + e.bits; ++b) {
        const std::uint8_t mask = static_cast<std::uint8_t>(1u << (b % 8));
        if ((data[b / 8] & mask) != (p.last_data[b / 8] & mask)) return true;
      }
      return false;
    }
    offset += e.bits;
  }
  return data != p.last_data;  // no trigger object mapped: any change
}

void PdoEngine::on_change(unsigned k) noexcept {
  if (k >= 1 && k <= od::kPdoCount) tpdo_[k - 1].requested = true;
}

PdoMapping PdoEngine::rpdo_mapping(unsigned k) const {
  PdoMapping m;
  if (k < 1 || k > od::kPdoCount) return m;
  for (const Mapped& e : rpdo_[k - 1].map) m.push_back({e.index, e.subindex, e.bits});
  return m;
}

PdoMapping PdoEngine::tpdo_mapping(unsigned k) const {
  PdoMapping m;
  if (k < 1 || k > od::kPdoCount) return m;
  for (const Mapped& e : tpdo_[k - 1].map) m.push_back({e.index, e.subindex, e.bits});
  return m;
}

}  // namespace hil::canopen
