// The standard communication objects (CiA 301, 7.5) every node of this
// project carries, created from one parameter struct. Indices and
// sub-indices used by the services are named here.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "drivers/canopen/common.hpp"
#include "drivers/canopen/object_dictionary.hpp"
#include "drivers/canopen/pdo_mapping.hpp"

namespace hil::canopen {

namespace od {
inline constexpr std::uint16_t kDeviceType = 0x1000;
inline constexpr std::uint16_t kErrorRegister = 0x1001;
inline constexpr std::uint16_t kPredefinedErrorField = 0x1003;
inline constexpr std::uint16_t kCobIdSync = 0x1005;
inline constexpr std::uint16_t kCommunicationCyclePeriod = 0x1006;  ///< UNSIGNED32, us
inline constexpr std::uint16_t kDeviceName = 0x1008;
inline constexpr std::uint16_t kHardwareVersion = 0x1009;
inline constexpr std::uint16_t kSoftwareVersion = 0x100A;
inline constexpr std::uint16_t kConsumerHeartbeatTime = 0x1016;  ///< entries node<<16 | ms
inline constexpr std::uint16_t kProducerHeartbeatTime = 0x1017;  ///< UNSIGNED16, ms
inline constexpr std::uint16_t kIdentity = 0x1018;               ///< 1 vendor, 2 product, 3 revision, 4 serial
inline constexpr std::uint16_t kSyncCounterOverflow = 0x1019;    ///< UNSIGNED8
inline constexpr std::uint16_t kRpdoCommunication = 0x1400;      ///< + (k-1)
inline constexpr std::uint16_t kRpdoMapping = 0x1600;            ///< + (k-1)
inline constexpr std::uint16_t kTpdoCommunication = 0x1800;      ///< + (k-1)
inline constexpr std::uint16_t kTpdoMapping = 0x1A00;            ///< + (k-1)

/// Sub-indices of a PDO communication record.
inline constexpr std::uint8_t kPdoCobId = 1;
inline constexpr std::uint8_t kPdoTransmissionType = 2;
inline constexpr std::uint8_t kPdoInhibitTime = 3;  ///< UNSIGNED16, 100 us units (TPDO only)
inline constexpr std::uint8_t kPdoEventTimer = 5;   ///< UNSIGNED16, ms

/// Number of PDOs of each direction this library provides.
inline constexpr unsigned kPdoCount = 4;
/// Number of 0x1003 history entries.
inline constexpr std::uint8_t kErrorHistoryLength = 8;
/// Max number of mapping entries per PDO.
inline constexpr std::uint8_t kMaxMappedObjects = 8;
}  // namespace od

/// PDO transmission types (CiA 301, Table 71 / 72).
namespace transmission {
inline constexpr std::uint8_t kSynchronousAcyclic = 0x00;  ///< at SYNC, if changed (TPDO)
inline constexpr std::uint8_t kSynchronousEvery = 0x01;    ///< every SYNC; 1..240 = every n-th
inline constexpr std::uint8_t kSynchronousMax = 240;
inline constexpr std::uint8_t kEventManufacturer = 0xFE;
inline constexpr std::uint8_t kEventProfile = 0xFF;
}  // namespace transmission

/// Default configuration of one PDO in the OD.
struct PdoDefault {
  unsigned number = 1;                 ///< 1..4
  bool valid = true;                   ///< COB-ID bit 31 clear
  std::uint32_t cob_id = 0;            ///< 0 = predefined connection set for the node
  std::uint8_t transmission_type = transmission::kEventProfile;
  std::uint16_t inhibit_time_100us = 0;  ///< TPDO only
  std::uint16_t event_timer_ms = 0;
  PdoMapping mapping;                  ///< empty: PDO carries nothing (not sent)
};

/// Parameters of the standard communication objects.
struct CommunicationParameters {
  NodeId node_id = 1;                  ///< for the predefined COB-IDs
  std::uint32_t device_type = 0;       ///< 0x1000 (e.g. 0x00020192 servo drive)
  std::string device_name = "hil device";  ///< 0x1008
  std::string hardware_version = "1.0";    ///< 0x1009
  std::string software_version = "1.0";    ///< 0x100A
  std::uint32_t vendor_id = 0;         ///< 0x1018:1
  std::uint32_t product_code = 0;      ///< 0x1018:2
  std::uint32_t revision_number = 0;   ///< 0x1018:3
  std::uint32_t serial_number = 0;     ///< 0x1018:4
  std::uint16_t producer_heartbeat_ms = 0;   ///< 0x1017
  std::uint8_t consumer_heartbeat_entries = 4;  ///< number of 0x1016 sub-indices
  std::vector<std::uint32_t> consumer_heartbeat = {};  ///< defaults, node<<16 | ms
  std::uint32_t communication_cycle_period_us = 0;    ///< 0x1006
  std::uint8_t sync_counter_overflow = 0;             ///< 0x1019 (0: SYNC without counter)
  std::vector<PdoDefault> rpdos;       ///< RPDOs not listed: invalid, unmapped, type 0xFF
  std::vector<PdoDefault> tpdos;       ///< TPDOs not listed: invalid, unmapped, type 0xFF
  /// The node's PDO frames: the default mappings may hold 64 bits on
  /// classic CAN, 512 on CAN FD (give the PDO engine the same format:
  /// LocalNodeConfig::pdo_frames).
  PdoFrameFormat pdo_frames{};
};

/// Adds 0x1000, 0x1001, 0x1003, 0x1005, 0x1006, 0x1008, 0x1009, 0x100A,
/// 0x1016, 0x1017, 0x1018, 0x1019, 0x1400..0x1403, 0x1600..0x1603,
/// 0x1800..0x1803, 0x1A00..0x1A03 to `od` with the given defaults. PDO COB-ID
/// sub 1 has bit 31 set when the PDO is not valid. Throws OdError/CanopenError
/// on an invalid node ID, PDO number, or a mapping with more than 8 entries
/// or 64 bits (512 with pdo_frames on CAN FD). Setup path. (Mapping entries are checked against the OD by
/// the PDO engine when it starts, since the mapped objects may be added later.)
void add_communication_objects(ObjectDictionary& od, const CommunicationParameters& params);

}  // namespace hil::canopen
