// What the decoder and the DBC generator know about the cell's bus
// (docs/cells/pagilla.md): which CANopen nodes are drives, their rated torque
// (the scale of the per-mille torque objects) and encoder resolution, the
// master's node ID and the F/T sensor's ATI base. COB-IDs, PDO mappings and
// frame layouts are not repeated here: they come from hil::canopen,
// hil::cia402 and hil::ati.
#pragma once

#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "drivers/cia402/scaling.hpp"
#include "drivers/error/error.hpp"

namespace hil::tools {

/// A bad decoder/DBC setting (node list, rated torque, base). The message
/// names the setting and the offending value. Setup-path error.
class DecodeConfigError : public Error {
 public:
  explicit DecodeConfigError(const std::string& what, std::error_code code = Errc::kConfig)
      : Error(code, what) {}
};

/// One CiA 402 drive on the bus.
struct DriveNode {
  std::uint8_t node_id = 1;
  double rated_torque_nm = 245.0;  ///< 0x6076 in N·m: 1 ‰ of torque = rated / 1000 N·m
};

struct CellBus {
  /// Drives, in docs/cells/pagilla.md order (node 1 base joint 245 N·m, node 2 elbow 40 N·m).
  std::vector<DriveNode> drives{{1, 245.0}, {2, 40.0}};
  /// Encoder increments per revolution (0x608F:01, one motor revolution);
  /// default: the drive OD's default (docs/cells/pagilla.md: 156,400).
  std::uint32_t counts_per_rev = cia402::DriveScaling{}.encoder_increments;
  /// Increments per revolution of the drives' load-side encoders (TPDO3
  /// {0x60E4:01, 0x60E5:01}, `--load-counts-per-rev`); 0: shown in counts only.
  std::uint32_t load_counts_per_rev = 0;
  /// The drives' PDOs are CAN FD frames with BRS (CiA 1301, `--fd`): a drive
  /// with a load-side encoder then reports both encoders in one 16-byte
  /// TPDO1 (hil::cia402::default_tpdo1_fd_load_mapping) and has no TPDO3.
  bool can_fd = false;
  std::uint8_t master_node_id = 0x7F;  ///< produces SYNC and heartbeat 0x77F
  std::uint8_t sensor_base = 0x01;     ///< ATI base: sensor IDs (base << 4) | 0x0..0xF
  /// Node ID of a CiA 401 analogue input module (drivers/cia401), if the
  /// cell has one (`--cia401-node`); unset: no such node (Pagilla layout).
  std::optional<std::uint8_t> cia401_node;

  /// Throws DecodeConfigError naming the value: node ID outside 1..127 or
  /// repeated, rated torque not finite and > 0, counts per revolution 0,
  /// master ID outside 1..127, base above 0x7F, a CiA 401 node outside
  /// 1..127 or equal to a drive's or the master's.
  void validate() const;

  /// The drive with this node ID, or nullptr. Never throws.
  const DriveNode* drive(std::uint8_t node_id) const noexcept;

  /// The scaling of one drive's wire values (rated torque rounded to mN·m).
  cia402::DriveScaling scaling(const DriveNode& drive) const;
};

/// Builds a CellBus from the command-line lists "1,2" and "245,40" (one
/// rated torque per node, or one for all). Throws DecodeConfigError naming
/// the option and the bad element.
CellBus make_cell_bus(const std::string& nodes_csv, const std::string& rated_torques_csv,
                      std::uint32_t counts_per_rev, std::uint8_t sensor_base);

/// Parses "0x01", "1", "0X7f" (decimal or hex). Throws DecodeConfigError
/// naming `what` on anything else or a value above `max`.
unsigned parse_unsigned(const std::string& text, unsigned max, const char* what);

}  // namespace hil::tools
