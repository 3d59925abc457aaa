// How long the drives take to stop on their own when the controller dies,
// as the controller configures them (hil/controller/bus_setup.hpp), and how
// long `hil run` keeps the plant serving after such a death (docs/safety.md,
// "When the controller dies"):
//
//   bound = max over the drives of max(heartbeat consumer time 0x1016,
//                                      SYNC-loss window 0x2000 × 0x1006)
//   grace = bound + scenario.plant_grace_margin_s
//
// Each supervision that is on (non-zero) fires within its own time; the
// later of the two is the bound a drive promises even if the other one
// were broken. A supervision that is off counts 0; with both off the
// drives never stop by themselves and the grace is the margin alone.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "hil/controller/cell_hardware.hpp"

namespace hil::runner {

struct DriveSupervision {
  double heartbeat_consumer_s = 0.0;  ///< largest master-heartbeat consumer time over the drives (0: off)
  double sync_loss_s = 0.0;           ///< largest SYNC-loss window 0x2000 × 0x1006 over the drives (0: off)
  double period_s = 0.004;            ///< control period (0x1006)
  std::uint8_t master_node_id = 0x7F;
  std::vector<std::uint8_t> drive_node_ids;  ///< device-list order
  /// max(heartbeat_consumer_s, sync_loss_s) [s].
  double bound_s() const noexcept;
};

/// From the controller's hardware configuration (what it writes to the
/// drives); a drive whose 0x2000 the controller leaves alone keeps the
/// emulated drive's default factor (cia402::DriveParameters). Never throws.
DriveSupervision drive_supervision(const hil::controller::CellHardwareConfig& hardware);

/// The same from a scenario file, through the controller's own loader.
/// Throws what that loader throws (naming the key).
DriveSupervision drive_supervision_of(const std::string& config_path);

/// The grace period: bound_s() + margin_s [s].
double plant_grace_s(const DriveSupervision& supervision, double margin_s) noexcept;

}  // namespace hil::runner
