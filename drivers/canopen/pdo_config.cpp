#include "drivers/canopen/pdo_config.hpp"

#include "drivers/canopen/communication_objects.hpp"

namespace hil::canopen {

namespace {

void check_number(unsigned k) {
  if (k < 1 || k > od::kPdoCount) {
    throw CanopenError("PDO number " + std::to_string(k) + " is out of range 1..4");
  }
}

void configure(SdoClient& sdo, const PdoConfiguration& c, bool tpdo) {
  check_number(c.number);
  if (c.mapping.size() > od::kMaxMappedObjects) {
    throw CanopenError("PDO mapping has " + std::to_string(c.mapping.size()) +
                       " entries; at most 8 are allowed");
  }
  if (total_bits(c.mapping) > c.frames.max_bits()) {
    throw CanopenError("PDO mapping has " + std::to_string(total_bits(c.mapping)) +
                       (c.frames.fd ? " bits; at most 512 fit a CAN FD frame" : " bits; at most 64 fit a CAN frame"));
  }
  const std::uint16_t comm = static_cast<std::uint16_t>(
      (tpdo ? od::kTpdoCommunication : od::kRpdoCommunication) + (c.number - 1));
  const std::uint16_t map = static_cast<std::uint16_t>(
      (tpdo ? od::kTpdoMapping : od::kRpdoMapping) + (c.number - 1));
  std::uint32_t cob_id = c.cob_id != 0 ? c.cob_id
                                       : (tpdo ? cob::tpdo(c.number, sdo.node())
                                               : cob::rpdo(c.number, sdo.node()));
  if (cob_id > can::kMaxStandardId) {
    throw CanopenError("PDO COB-ID " + std::to_string(cob_id) + " is not an 11-bit identifier");
  }
  // 1. invalidate (keep the present ID bits so a valid PDO accepts the write).
  const std::uint32_t present = sdo.read<std::uint32_t>(comm, od::kPdoCobId);
  sdo.write<std::uint32_t>(comm, od::kPdoCobId, present | cob::kInvalidBit);
  // 2..4. mapping
  sdo.write<std::uint8_t>(map, 0, 0);
  for (std::size_t i = 0; i < c.mapping.size(); ++i) {
    sdo.write<std::uint32_t>(map, static_cast<std::uint8_t>(i + 1), c.mapping[i].raw());
  }
  sdo.write<std::uint8_t>(map, 0, static_cast<std::uint8_t>(c.mapping.size()));
  // 5. communication parameters
  sdo.write<std::uint8_t>(comm, od::kPdoTransmissionType, c.transmission_type);
  if (tpdo) sdo.write<std::uint16_t>(comm, od::kPdoInhibitTime, c.inhibit_time_100us);
  sdo.write<std::uint16_t>(comm, od::kPdoEventTimer, c.event_timer_ms);
  // 6. validate
  if (!c.mapping.empty()) {
    sdo.write<std::uint32_t>(comm, od::kPdoCobId, cob_id);
  } else {
    sdo.write<std::uint32_t>(comm, od::kPdoCobId, cob_id | cob::kInvalidBit);
  }
}

void disable(SdoClient& sdo, unsigned k, bool tpdo) {
  check_number(k);
  const std::uint16_t comm = static_cast<std::uint16_t>(
      (tpdo ? od::kTpdoCommunication : od::kRpdoCommunication) + (k - 1));
  const std::uint32_t present = sdo.read<std::uint32_t>(comm, od::kPdoCobId);
  sdo.write<std::uint32_t>(comm, od::kPdoCobId, present | cob::kInvalidBit);
}

}  // namespace

void configure_rpdo(SdoClient& sdo, const PdoConfiguration& config) { configure(sdo, config, false); }
void configure_tpdo(SdoClient& sdo, const PdoConfiguration& config) { configure(sdo, config, true); }
void disable_rpdo(SdoClient& sdo, unsigned k) { disable(sdo, k, false); }
void disable_tpdo(SdoClient& sdo, unsigned k) { disable(sdo, k, true); }

}  // namespace hil::canopen
