// Refuse sensor base identifiers whose 16 CAN IDs land on a CANopen COB-ID
// of the cell (CiA 301 predefined connection set). Setup path only.
//
//   ATI IDs:  (base << 4) | 0x0 .. (base << 4) | 0xF
//   CANopen:  NMT 0x000, SYNC 0x080, TIME 0x100 (global);
//             per node n: EMCY 0x080+n, TPDO1..4 0x180/0x280/0x380/0x480+n,
//             RPDO1..4 0x200/0x300/0x400/0x500+n, SDO tx 0x580+n,
//             SDO rx 0x600+n, heartbeat/boot-up 0x700+n
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

namespace hil::ati {

/// One CANopen COB-ID in use: `service` is e.g. "RPDO1", "SYNC";
/// `node` is 0 for the global services.
struct CobIdUse {
  std::uint32_t cob_id = 0;
  std::string service;
  std::uint8_t node = 0;
};

struct IdCollision {
  std::uint32_t can_id = 0;  ///< the sensor's ID that collides
  CobIdUse use;              ///< what CANopen uses it for
};

/// The predefined COB-IDs of the given nodes (master included) plus NMT,
/// SYNC and TIME. Throws AtiConfigError for a node id outside 1..127.
std::vector<CobIdUse> canopen_cob_ids(std::span<const std::uint8_t> node_ids,
                                      std::uint8_t master_node_id);

/// Every sensor ID of `base` that is also a COB-ID (empty: no collision).
/// Throws AtiConfigError for a base above 0x7F or a bad node id.
std::vector<IdCollision> find_id_collisions(std::uint8_t base,
                                            std::span<const std::uint8_t> node_ids,
                                            std::uint8_t master_node_id);

/// The lowest base 0x01..0x7F without collision (0 if none is free).
std::uint8_t suggest_free_base(std::span<const std::uint8_t> node_ids,
                               std::uint8_t master_node_id);

/// Throws AtiConfigError naming both IDs and the service of the first
/// collision, e.g. "ATI base 0x20 uses 0x201 which is RPDO1 of CANopen node
/// 1; choose e.g. base 0x01"; returns normally if the base is free.
void require_no_id_collision(std::uint8_t base, std::span<const std::uint8_t> node_ids,
                             std::uint8_t master_node_id);

}  // namespace hil::ati
