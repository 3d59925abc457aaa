// The devices of a cell, as data: the CiA 402 drives (one per actuated
// joint, in joint order) and the one force sensor, with the node IDs and
// the values a master and an emulator both need. The plant serves what the
// list says; the controller brings up what the list says. Each robot gives
// its default list (robot_devices.cpp); a scenario may replace it with its
// own [[devices.drive]] entries and [devices] keys (docs/architecture.md).
//
// Units: SI; node IDs and the sensor base are the wire's numbers.
#pragma once

#include <cstdint>
#include <stdexcept>

#include "drivers/error/error.hpp"
#include <string>
#include <string_view>
#include <vector>

namespace hil::cell {

/// A device list or one of its entries is inconsistent (the message names
/// the key and the value). Setup path only.
class DeviceListError : public hil::Error {
 public:
  explicit DeviceListError(const std::string& what) : hil::Error(Errc::kConfig, what) {}
};

/// Most drives a cell may have: the joints of the cycle's fixed-size arrays
/// (control::kMaxJoints, the truth rows; static_asserts in hil/controller
/// and plant/ tie them to this one number).
inline constexpr std::size_t kMaxDrives = 6;

/// A position sensor a drive reports in its TPDOs.
enum class Encoder : std::uint8_t {
  kMotor,  ///< motor side: 0x6064 position actual value, 0x606C velocity
  kLoad,   ///< load side (after the reduction and the joint's elasticity): 0x60E4:01 / 0x60E5:01 in TPDO3
};

const char* to_string(Encoder e) noexcept;

/// One CiA 402 drive in cyclic synchronous torque mode.
struct DriveSpec {
  std::uint8_t node_id = 1;                 ///< CANopen node ID (1..127)
  std::string name = "drive";               ///< joint name, for messages and the EDS device name
  std::string product = "CiA 402 drive";    ///< what the drive is (an emulator's device name, 0x1008)
  double rated_torque_nm = 1.0;             ///< 0x6076 (1 ‰ of torque = rated / 1000)
  double torque_limit_nm = 1.0;             ///< motor limit (0x6072 = limit / rated in ‰)
  double counts_per_rev = 1.0;              ///< encoder increments per revolution (0x608F)
  std::vector<Encoder> encoders{Encoder::kMotor};  ///< what the TPDOs report
  /// The motor has a holding brake that the drive engages outside Operation
  /// enabled (CiA 402 brake control): the joint is held until the drive is
  /// enabled, instead of falling or rising freely. An emulator models it.
  bool holding_brake = false;
  /// Motor turns per joint (load-side) turn of the reduction behind the
  /// motor (0x6091 gear ratio: motor revolutions / shaft revolutions). 1:
  /// a direct drive. The elastic-joint arm's harmonic drives are 100
  /// (docs/elastic.md). Positions and torques on the bus stay motor-side;
  /// a controller that works link-side divides positions by it and
  /// multiplies torques by it.
  double gear_ratio = 1.0;
  /// Increments per load-shaft revolution of the load-side encoder (with
  /// encoders = ["motor", "load"]).
  double load_counts_per_rev = 1048576.0;

  /// Whether the drive has a load-side encoder.
  bool has_load_encoder() const noexcept;

  /// Throws DeviceListError naming `what` (e.g. "devices.drive[1]") and the bad value.
  void validate(const std::string& what) const;
};

/// The kinds of force sensor a cell can carry.
enum class ForceSensorKind : std::uint8_t {
  kAtiNetCanOem,  ///< ATI Net CAN OEM F/T board (docs/ati-protocol.md), 16 IDs from base << 4
  kCia401AnalogInput,  ///< 3-axis sensor through a CiA 401 analogue input module (drivers/cia401), a CANopen node
};

/// "ati_netcanoem" for kAtiNetCanOem, "cia401_analog" for kCia401AnalogInput.
const char* to_string(ForceSensorKind k) noexcept;
/// Parses a kind's name; throws DeviceListError listing the known names.
ForceSensorKind force_sensor_kind(std::string_view name);

struct ForceSensorSpec {
  ForceSensorKind kind = ForceSensorKind::kAtiNetCanOem;
  std::uint8_t base = 0x01;   ///< ATI: IDs base<<4 .. base<<4 | 0xF (0x01: 0x010..0x01F)
  bool streaming = false;     ///< ATI: our SYNC-streaming extension (docs/ati-protocol.md)
  std::uint8_t node_id = 3;   ///< CiA 401 module: its CANopen node ID (1..127)
};

struct DeviceList {
  std::vector<DriveSpec> drives;   ///< joint order: drives[j] actuates joint j
  ForceSensorSpec sensor;
  std::uint8_t master_node_id = 0x7F;  ///< the controller's node (heartbeat producer)
  /// The bus is CAN FD (devices.can_fd, docs/bus.md): the drives' PDOs go
  /// as FD frames with bit-rate switching (CiA 1301), and a drive with a
  /// load-side encoder reports both encoders in one 16-byte TPDO1 instead
  /// of TPDO1 + TPDO3. NMT, SYNC, SDO, heartbeat, EMCY and the force
  /// sensor stay classic frames. The interface must carry FD (MTU 72).
  bool can_fd = false;

  /// At least one drive, each drive valid, and a free CAN ID layout
  /// (require_free_can_id_layout, can_id_layout.hpp): node IDs of the
  /// drives, the master and a CiA 401 module in 1..127 and unique, no CAN
  /// ID used twice (the ATI board's 16 IDs against every COB-ID). Throws
  /// DeviceListError naming the key, both users and a fix.
  void validate() const;
  /// The drives' node IDs in joint order.
  std::vector<std::uint8_t> drive_node_ids() const;
};

/// The robot of a scenario that does not name one ([robot] model).
inline constexpr const char* kDefaultRobotModel = "pagilla";

/// The default devices of a robot model ("pagilla", ...). Throws
/// DeviceListError listing the known models.
DeviceList robot_devices(std::string_view robot_model);
/// The robot models the stack knows.
std::vector<std::string> known_robot_models();

}  // namespace hil::cell
