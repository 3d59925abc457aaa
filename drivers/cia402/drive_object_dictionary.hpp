// The object dictionary of the emulated CiA 402 servo drive (CST only), as
// ONE table of data. The drive (Cia402Drive), the EDS file
// drivers/cia402/drive.eds and the master's default mapping all come from
// here; tests/drivers/cia402/drive_eds_test.cpp checks the committed EDS
// equals the text generated from this table.
//
// Objects (besides the CiA 301 communication objects 0x1000..0x1A03):
//   0x2000     SYNC timeout factor      UNSIGNED8  rw  (manufacturer: SYNC loss after more than factor × 0x1006; 0 = off)
// 0x1006 (CiA 301) defaults to 0: no SYNC supervision until a master writes
// the cycle period (DriveParameters::communication_cycle_period_us).
//   0x603F     error code               UNSIGNED16 ro  mappable
//   0x6040     controlword              UNSIGNED16 rww mappable
//   0x6041     statusword               UNSIGNED16 ro  mappable
//   0x605A     quick stop option code   INTEGER16  rw  (1, 2: stop then Switch on disabled; 5, 6: stay)
//   0x6060     modes of operation       INTEGER8   rww mappable (only 10 = CST accepted)
//   0x6061     modes of operation disp. INTEGER8   ro  mappable
//   0x6064     position actual value    INTEGER32  ro  mappable (increments)
//   0x606C     velocity actual value    INTEGER32  ro  mappable (increments/s)
//   0x6071     target torque            INTEGER16  rww mappable (‰ of 0x6076)
//   0x6072     max torque               UNSIGNED16 rw  mappable (‰ of 0x6076)
//   0x6076     motor rated torque       UNSIGNED32 ro  (mN·m)
//   0x6077     torque actual value      INTEGER16  ro  mappable (‰ of 0x6076)
//   0x608F     position encoder resol.  RECORD: 1 encoder increments, 2 motor revolutions (UNSIGNED32 ro)
//   0x60E4     additional position act. ARRAY 1 × INTEGER32 ro mappable (load-side encoder, increments)
//   0x60E5     additional velocity act. ARRAY 1 × INTEGER32 ro mappable (load-side encoder, increments/s)
//              (0x60E4/0x60E5 only on a drive with a load-side encoder:
//              DriveParameters::load_encoder_increments > 0)
//   0x6502     supported drive modes    UNSIGNED32 ro  (0x00000200: CST)
// Default PDOs (CST, chosen for bus time; docs/cells/pagilla.md):
//   RPDO1 0x200+id {0x6040, 0x6071} 4 bytes, type 1 (applied at the next SYNC)
//   TPDO1 0x180+id {0x6064, 0x606C} 8 bytes, type 1 (every SYNC)
//   TPDO2 0x280+id {0x6041, 0x6077} 4 bytes, type 0xFF (on statusword change), inhibit time
//   TPDO3 0x380+id {0x60E4:01, 0x60E5:01} 8 bytes, type 1 (with a load-side encoder; else unused)
// On a CAN FD bus (DriveParameters::can_fd, CiA 1301) every PDO goes as an
// FD frame with BRS, and a drive with a load-side encoder reports both
// encoders in one TPDO instead of TPDO1 + TPDO3 (docs/bus.md):
//   TPDO1 0x180+id {0x6064, 0x606C, 0x60E4:01, 0x60E5:01} 16 bytes, type 1; TPDO3 unused
// The committed drive.eds is the classic drive without a load encoder.
#pragma once

#include <cstdint>
#include <string>

#include "drivers/canopen/common.hpp"
#include "drivers/canopen/object_dictionary.hpp"
#include "drivers/canopen/pdo_mapping.hpp"

namespace hil::cia402 {

namespace obj {
inline constexpr std::uint16_t kSyncTimeoutFactor = 0x2000;
inline constexpr std::uint16_t kErrorCode = 0x603F;
inline constexpr std::uint16_t kControlword = 0x6040;
inline constexpr std::uint16_t kStatusword = 0x6041;
inline constexpr std::uint16_t kQuickStopOptionCode = 0x605A;
inline constexpr std::uint16_t kModesOfOperation = 0x6060;
inline constexpr std::uint16_t kModesOfOperationDisplay = 0x6061;
inline constexpr std::uint16_t kPositionActual = 0x6064;
inline constexpr std::uint16_t kVelocityActual = 0x606C;
inline constexpr std::uint16_t kTargetTorque = 0x6071;
inline constexpr std::uint16_t kMaxTorque = 0x6072;
inline constexpr std::uint16_t kRatedTorque = 0x6076;
inline constexpr std::uint16_t kTorqueActual = 0x6077;
inline constexpr std::uint16_t kEncoderResolution = 0x608F;  ///< sub 1 increments, sub 2 revolutions
inline constexpr std::uint16_t kSupportedDriveModes = 0x6502;
inline constexpr std::uint16_t kAdditionalPositionActual = 0x60E4;  ///< sub 1: the load-side encoder
inline constexpr std::uint16_t kAdditionalVelocityActual = 0x60E5;  ///< sub 1: the load-side encoder
}  // namespace obj

/// Device type 0x1000 of a CiA 402 servo drive: profile 402 (0x0192) in the
/// low 16 bits, type "servo drive" (0x0002) in the high 16 bits.
inline constexpr std::uint32_t kServoDriveDeviceType = 0x00020192;
inline constexpr std::uint16_t kProfile402 = 0x0192;
/// Modes of operation value of Cyclic Synchronous Torque.
inline constexpr std::int8_t kModeCst = 10;
/// 0x6502 bit for CST.
inline constexpr std::uint32_t kSupportedModeCstBit = 0x00000200;

/// The default CST mapping (shared by device defaults and master config).
canopen::PdoMapping default_rpdo1_mapping();  ///< {0x6040:00/16, 0x6071:00/16}
canopen::PdoMapping default_tpdo1_mapping();  ///< {0x6064:00/32, 0x606C:00/32}
canopen::PdoMapping default_tpdo2_mapping();  ///< {0x6041:00/16, 0x6077:00/16}
canopen::PdoMapping default_tpdo3_load_mapping();  ///< {0x60E4:01/32, 0x60E5:01/32}
/// TPDO1 of a drive with a load-side encoder on CAN FD: both encoders in
/// one 16-byte PDO {0x6064:00/32, 0x606C:00/32, 0x60E4:01/32, 0x60E5:01/32}.
canopen::PdoMapping default_tpdo1_fd_load_mapping();

/// Parameters of one emulated drive's OD (defaults are those written in
/// drive.eds, for node ID 1).
struct DriveParameters {
  canopen::NodeId node_id = 1;
  std::string device_name = "hil CiA 402 CST drive";
  std::uint32_t vendor_id = 0x00000000;   ///< none registered: an emulator
  std::uint32_t product_code = 0x00000402;
  std::uint32_t revision_number = 0x00010000;
  std::uint32_t serial_number = 0;
  std::uint32_t rated_torque_mnm = 100'000;     ///< 0x6076, mN·m (100 N·m)
  std::uint16_t max_torque_permille = 1000;     ///< 0x6072 default
  std::uint32_t encoder_increments = 156'400;   ///< 0x608F:01
  std::uint32_t motor_revolutions = 1;          ///< 0x608F:02
  /// Load-side (second) encoder, increments per revolution of the load
  /// shaft: 0x60E4:01 / 0x60E5:01 and TPDO3 exist when > 0 (0: none).
  std::uint32_t load_encoder_increments = 0;
  /// The drive is on a CAN FD bus (CiA 1301): its TPDOs go as FD frames
  /// with BRS and a mapping may hold 64 bytes; with a load-side encoder
  /// TPDO1 defaults to default_tpdo1_fd_load_mapping() and TPDO3 is unused.
  bool can_fd = false;
  /// 0x1006 default, us. 0 (as real drives ship): no period is assumed
  /// until a master writes one, so there is no SYNC supervision and
  /// Cia402Drive::sync_period_s() is the time that passed between SYNCs.
  std::uint32_t communication_cycle_period_us = 0;
  std::uint8_t sync_timeout_factor = 3;         ///< 0x2000: SYNC loss after more than this × 0x1006 (0 = off)
  std::uint16_t producer_heartbeat_ms = 0;      ///< 0x1017 default (master sets it)
  std::uint16_t tpdo2_inhibit_time_100us = 10;  ///< 0x1801:03 (1 ms)
  std::int16_t quick_stop_option_code = 2;      ///< 0x605A default

  /// Throws canopen::CanopenError naming the parameter if a value is out of
  /// range (node ID, zero rated torque / resolution, max torque, quick stop code).
  void validate() const;
};

/// Builds the drive's object dictionary: the CiA 301 communication objects
/// (add_communication_objects with the default PDOs above) plus the CiA 402
/// objects listed in this file. Throws canopen::CanopenError (validate) or
/// canopen::OdError. Setup path.
canopen::ObjectDictionary make_drive_object_dictionary(const DriveParameters& params = {});

/// The EDS text (CiA 306) of the drive with `params`; drive.eds in this
/// folder is this text for the default parameters (a test checks it;
/// `drive-emu --print-eds` prints it). Throws as make_drive_object_dictionary.
std::string generate_drive_eds(const DriveParameters& params = {});

}  // namespace hil::cia402
