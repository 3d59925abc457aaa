// Master side: configure a remote node's PDOs over SDO with the standard
// procedure (CiA 301, 7.4.7.1 / 7.5.2.35ff):
//   1. set COB-ID bit 31 (PDO invalid), 2. write mapping sub 0 = 0,
//   3. write entries 1..n, 4. write sub 0 = n, 5. write transmission type,
//   inhibit time, event timer, 6. write the COB-ID with bit 31 clear.
// The node must be in Pre-operational. Setup path: throws SdoAbort naming
// the object that failed.
#pragma once

#include <cstdint>

#include "drivers/canopen/common.hpp"
#include "drivers/canopen/pdo_mapping.hpp"
#include "drivers/canopen/sdo_client.hpp"

namespace hil::canopen {

struct PdoConfiguration {
  unsigned number = 1;                 ///< 1..4
  std::uint32_t cob_id = 0;            ///< 0 = predefined connection set for the node
  std::uint8_t transmission_type = 0x01;
  std::uint16_t inhibit_time_100us = 0;  ///< TPDO only (not written for RPDOs)
  std::uint16_t event_timer_ms = 0;
  PdoMapping mapping;                  ///< empty: the PDO is left disabled
  /// The node's PDO frame format: the mapping may hold 64 bits on classic
  /// CAN, 512 on CAN FD (CiA 1301). Checked here before anything is sent.
  PdoFrameFormat frames{};
};

/// Configures RPDO `config.number` of the client's node. Throws SdoAbort,
/// or CanopenError for a PDO number outside 1..4 or a mapping over 64 bits
/// (512 on CAN FD).
void configure_rpdo(SdoClient& sdo, const PdoConfiguration& config);
/// Configures TPDO `config.number` of the client's node. Throws as configure_rpdo.
void configure_tpdo(SdoClient& sdo, const PdoConfiguration& config);
/// Disables (sets bit 31 of) RPDO/TPDO k. Throws SdoAbort.
void disable_rpdo(SdoClient& sdo, unsigned k);
void disable_tpdo(SdoClient& sdo, unsigned k);

}  // namespace hil::canopen
