#include "drivers/canopen/communication_objects.hpp"

namespace hil::canopen {

namespace {

OdEntry u8(std::uint8_t sub, std::string name, Access access, std::int64_t def) {
  return OdEntry{sub, std::move(name), DataType::kUnsigned8, access, false, def, {}, {}};
}
OdEntry u16(std::uint8_t sub, std::string name, Access access, std::int64_t def) {
  return OdEntry{sub, std::move(name), DataType::kUnsigned16, access, false, def, {}, {}};
}
OdEntry u32(std::uint8_t sub, std::string name, Access access, std::int64_t def) {
  return OdEntry{sub, std::move(name), DataType::kUnsigned32, access, false, def, {}, {}};
}

void add_pdo(ObjectDictionary& od, bool tpdo, unsigned k, const PdoDefault* d, NodeId node,
             const PdoFrameFormat& frames) {
  const std::uint16_t comm = static_cast<std::uint16_t>(
      (tpdo ? od::kTpdoCommunication : od::kRpdoCommunication) + (k - 1));
  const std::uint16_t map = static_cast<std::uint16_t>(
      (tpdo ? od::kTpdoMapping : od::kRpdoMapping) + (k - 1));
  const std::string kind = tpdo ? "TPDO" : "RPDO";
  std::uint32_t cob_id = tpdo ? cob::tpdo(k, node) : cob::rpdo(k, node);
  bool valid = false;
  std::uint8_t type = transmission::kEventProfile;
  std::uint16_t inhibit = 0, event_timer = 0;
  PdoMapping mapping;
  if (d) {
    if (d->cob_id != 0) cob_id = d->cob_id;
    if (cob_id > can::kMaxStandardId) {
      throw CanopenError(kind + std::to_string(k) + " default COB-ID " + std::to_string(cob_id) +
                         " is not an 11-bit identifier");
    }
    valid = d->valid;
    type = d->transmission_type;
    inhibit = d->inhibit_time_100us;
    event_timer = d->event_timer_ms;
    mapping = d->mapping;
    if (mapping.size() > od::kMaxMappedObjects) {
      throw CanopenError(kind + std::to_string(k) + " default mapping has " +
                         std::to_string(mapping.size()) + " entries; at most 8 are allowed");
    }
    if (total_bits(mapping) > frames.max_bits()) {
      throw CanopenError(kind + std::to_string(k) + " default mapping has " +
                         std::to_string(total_bits(mapping)) +
                         (frames.fd ? " bits; at most 512 fit a CAN FD frame" : " bits; at most 64 fit a CAN frame"));
    }
  }
  const std::int64_t cob_value = std::int64_t{cob_id} | (valid ? 0 : std::int64_t{cob::kInvalidBit});
  std::vector<OdEntry> c;
  c.push_back(u32(od::kPdoCobId, "COB-ID used by " + kind, Access::kRw, cob_value));
  c.push_back(u8(od::kPdoTransmissionType, "Transmission type", Access::kRw, type));
  if (tpdo) {
    c.push_back(u16(od::kPdoInhibitTime, "Inhibit time", Access::kRw, inhibit));
    c.push_back(u8(4, "Reserved", Access::kRw, 0));
  }
  c.push_back(u16(od::kPdoEventTimer, "Event timer", Access::kRw, event_timer));
  od.add(OdObject::record(comm, kind + std::to_string(k) + " communication parameter", std::move(c)));

  OdObject m;
  m.index = map;
  m.name = kind + std::to_string(k) + " mapping parameter";
  m.kind = ObjectKind::kRecord;
  m.entries.push_back(OdEntry{0, "Number of mapped objects", DataType::kUnsigned8, Access::kRw,
                              false, std::int64_t(mapping.size()), std::int64_t{0},
                              std::int64_t{od::kMaxMappedObjects}});
  for (unsigned s = 1; s <= od::kMaxMappedObjects; ++s) {
    const std::int64_t raw = s <= mapping.size() ? mapping[s - 1].raw() : 0;
    m.entries.push_back(u32(static_cast<std::uint8_t>(s), "Mapped object " + std::to_string(s),
                            Access::kRw, raw));
  }
  od.add(std::move(m));
}

}  // namespace

void add_communication_objects(ObjectDictionary& od, const CommunicationParameters& p) {
  validate_node_id(p.node_id, "CommunicationParameters.node_id");
  for (const auto* list : {&p.rpdos, &p.tpdos}) {
    for (const PdoDefault& d : *list) {
      if (d.number < 1 || d.number > od::kPdoCount) {
        throw CanopenError("PDO number " + std::to_string(d.number) + " is out of range 1..4");
      }
    }
  }
  if (p.consumer_heartbeat.size() > p.consumer_heartbeat_entries) {
    throw CanopenError("consumer_heartbeat has " + std::to_string(p.consumer_heartbeat.size()) +
                       " entries but consumer_heartbeat_entries is " +
                       std::to_string(p.consumer_heartbeat_entries));
  }
  if (p.sync_counter_overflow == 1 || p.sync_counter_overflow > 240) {
    throw CanopenError("sync_counter_overflow " + std::to_string(p.sync_counter_overflow) +
                       " is invalid: use 0 (no counter) or 2..240");
  }

  od.add(OdObject::variable(od::kDeviceType, "Device type", DataType::kUnsigned32, Access::kConst,
                            std::int64_t{p.device_type}));
  od.add(OdObject::variable(od::kErrorRegister, "Error register", DataType::kUnsigned8, Access::kRo,
                            std::int64_t{0}, true));
  {
    OdObject e = OdObject::array(od::kPredefinedErrorField, "Pre-defined error field",
                                 od::kErrorHistoryLength, "Standard error field",
                                 DataType::kUnsigned32, Access::kRo, std::int64_t{0}, false,
                                 Access::kRw);
    e.entries[0].name = "Number of errors";
    e.entries[0].default_value = std::int64_t{0};
    od.add(std::move(e));
  }
  od.add(OdObject::variable(od::kCobIdSync, "COB-ID SYNC", DataType::kUnsigned32, Access::kRw,
                            std::int64_t{cob::kSync}));
  od.add(OdObject::variable(od::kCommunicationCyclePeriod, "Communication cycle period",
                            DataType::kUnsigned32, Access::kRw,
                            std::int64_t{p.communication_cycle_period_us}));
  od.add(OdObject::variable(od::kDeviceName, "Manufacturer device name", DataType::kVisibleString,
                            Access::kConst, p.device_name));
  od.add(OdObject::variable(od::kHardwareVersion, "Manufacturer hardware version",
                            DataType::kVisibleString, Access::kConst, p.hardware_version));
  od.add(OdObject::variable(od::kSoftwareVersion, "Manufacturer software version",
                            DataType::kVisibleString, Access::kConst, p.software_version));
  {
    OdObject hb = OdObject::array(od::kConsumerHeartbeatTime, "Consumer heartbeat time",
                                  p.consumer_heartbeat_entries, "Consumer heartbeat time",
                                  DataType::kUnsigned32, Access::kRw, std::int64_t{0}, false,
                                  Access::kConst);
    for (std::size_t i = 0; i < p.consumer_heartbeat.size(); ++i) {
      hb.entries[i + 1].default_value = std::int64_t{p.consumer_heartbeat[i]};
    }
    od.add(std::move(hb));
  }
  od.add(OdObject::variable(od::kProducerHeartbeatTime, "Producer heartbeat time",
                            DataType::kUnsigned16, Access::kRw,
                            std::int64_t{p.producer_heartbeat_ms}));
  od.add(OdObject::record(od::kIdentity, "Identity object",
                          {u32(1, "Vendor-ID", Access::kRo, p.vendor_id),
                           u32(2, "Product code", Access::kRo, p.product_code),
                           u32(3, "Revision number", Access::kRo, p.revision_number),
                           u32(4, "Serial number", Access::kRo, p.serial_number)}));
  od.add(OdObject::variable(od::kSyncCounterOverflow, "Synchronous counter overflow value",
                            DataType::kUnsigned8, Access::kRw,
                            std::int64_t{p.sync_counter_overflow}));

  for (unsigned k = 1; k <= od::kPdoCount; ++k) {
    const PdoDefault* d = nullptr;
    for (const auto& x : p.rpdos) if (x.number == k) d = &x;
    add_pdo(od, false, k, d, p.node_id, p.pdo_frames);
  }
  for (unsigned k = 1; k <= od::kPdoCount; ++k) {
    const PdoDefault* d = nullptr;
    for (const auto& x : p.tpdos) if (x.number == k) d = &x;
    add_pdo(od, true, k, d, p.node_id, p.pdo_frames);
  }
}

}  // namespace hil::canopen
