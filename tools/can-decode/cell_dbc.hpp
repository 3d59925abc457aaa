// The cell's DBC file (Vector CANdb++ text), generated from the code's own
// constants so it cannot drift from them:
//   COB-IDs                       hil::canopen::cob (predefined connection set)
//   PDO layouts                   hil::cia402 default CST mappings (bit offsets, lengths)
//   scale factors                 CellBus: 2π / counts_per_rev rad per count,
//                                 rated / 1000 N·m per ‰ (hil::cia402::DriveScaling)
//   VAL_ tables                   NMT commands / states (hil::canopen), CiA 402 states
//                                 (hil::cia402::decode_statusword), SDO command bytes
//                                 and EMCY codes (code_names.hpp)
//   sensor frames                 drivers/ati/ft_sensor.dbc (the ATI helper's file),
//                                 merged and moved to the cell's base
//   CiA 401 module (if cia401_node) hil::cia401 default TPDO1 {0x6401:01..03}, 1/16 per A/D code
//   load-side encoders (if        hil::cia402 TPDO3 {0x60E4:01, 0x60E5:01} per drive,
//     load_counts_per_rev > 0)    2π / load_counts_per_rev rad per count
// tools/cell.dbc is this text for the default CellBus; a unit test checks the
// committed file is identical (regenerate: `can-decode --dbc > tools/cell.dbc`).
// tools/fivebar.dbc: the five-bar cell (drives 1, 2; CiA 401 module at node 3;
// no ATI sensor), `can-decode --dbc --no-ati --cia401-node 3 --nodes 1,2
// --rated-torque-nm 2.0,3.9 --counts-per-rev 102400 > tools/fivebar.dbc`.
// tools/elastic.dbc: the elastic-joint cell (drives 1, 2 rated 1.3 N·m, 2^17
// motor counts/rev, load-side encoders of 2^20 counts/rev in TPDO3; the ATI
// sensor at base 0x01), `can-decode --dbc --nodes 1,2 --rated-torque-nm
// 1.3,1.3 --counts-per-rev 131072 --load-counts-per-rev 1048576 > tools/elastic.dbc`.
// tools/elastic_fd.dbc: the same cell on CAN FD (devices.can_fd, the lab's
// 1 ms layout, docs/bus.md): every PDO an FD frame with BRS (attributes
// VFrameFormat = StandardCAN_FD, CANFD_BRS), both encoders in one 16-byte
// TPDO1, no TPDO3; the same command with `--fd`.
#pragma once

#include <string>
#include <string_view>

#include "tools/can-decode/cell_bus.hpp"

namespace hil::tools {

/// drivers/ati/ft_sensor.dbc as it was when the program was configured
/// (empty if the file did not exist).
std::string_view embedded_ati_dbc() noexcept;

/// The cell DBC for `bus`, with the sensor messages of `ati_dbc` (a DBC for
/// base 0x01, IDs 0x010..0x01F) moved to bus.sensor_base. Throws
/// DecodeConfigError if `bus` does not validate or `ati_dbc` holds a message
/// outside 0x010..0x01F. An empty `ati_dbc` gives a DBC without the
/// sensor (no FT_SENSOR node, no sensor messages). Setup path.
std::string generate_cell_dbc(const CellBus& bus, std::string_view ati_dbc);

}  // namespace hil::tools
