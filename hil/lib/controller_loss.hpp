// What the drives did after the controller was lost (killed without its
// stop sequence), measured from the recorded bus log and the plant's
// ground truth (docs/safety.md, "When the controller dies").
//
// - The controller's frames are the ones only a master sends: NMT (0x000),
//   SYNC (0x080), its heartbeat (0x700 + master node), and the RPDOs
//   (0x200/0x300/0x400/0x500 + node) and SDO requests (0x600 + node) of
//   the drives. Its last one on the bus is the loss.
// - A drive's torque is zero from its fault EMCY (0x080 + node, error code
//   ≠ 0): the emulated CiA 402 drive and a real one in fault reaction set
//   the torque to zero as they send it. torque_zero_after_s is the time from
//   the controller's last frame to that EMCY, per drive and the worst.
// - The truth's view: the plant time of the controller's last SYNC is
//   (SYNCs on the bus − 1) · T (the plant integrates one period per SYNC
//   from t = 0); truth_torque_zero_after_s is the time from it to the first
//   truth row in which every drive's torque command (tau<j>_command_nm,
//   what the drive applies to its motor) is 0. It exists only when the
//   truth advanced without SYNCs (realtime pacing, the plant told the
//   master is gone); in lockstep the plant's time stops with the SYNCs.
#pragma once

#include <cstdint>
#include <optional>
#include <span>
#include <vector>

#include "drivers/can/candump_format.hpp"
#include "hil/lib/csv_table.hpp"

namespace hil::runner {

/// Who is on the bus (the cell's device list) and the control period.
struct ControllerLossLayout {
  std::uint8_t master_node_id = 0x7F;
  std::vector<std::uint8_t> drive_node_ids;  ///< in device-list order
  double period_s = 0.004;
};

struct DriveReaction {
  std::uint8_t node_id = 0;
  std::uint16_t emcy_code = 0;                   ///< its first fault EMCY after the loss (0: none)
  std::optional<double> torque_zero_after_s;     ///< from the controller's last frame to that EMCY [s]
};

struct ControllerLoss {
  bool master_seen = false;        ///< the log holds any frame of the controller
  double last_master_frame_s = 0;  ///< bus-log time of its last frame [s since the epoch]
  std::uint64_t syncs = 0;         ///< SYNCs on the bus
  double lost_at_s = 0;            ///< plant time of its last SYNC, (syncs − 1) · T [s]
  std::vector<DriveReaction> drives;  ///< one per drive of the layout
  /// The worst over the drives; nullopt when a drive sent no fault EMCY.
  std::optional<double> torque_zero_after_s;
  /// From the truth (see above); nullopt when no truth row after lost_at_s has every command at 0.
  std::optional<double> truth_torque_zero_after_s;
};

/// True for a frame only the master sends (see above).
bool is_master_frame(const can::CanFrame& frame, const ControllerLossLayout& layout);

/// Measures the loss from the log entries (in time order) and, if given,
/// the truth table (columns t_s, tau<j>_command_nm for j = 1..drives).
/// Throws nothing; a truth without those columns gives no truth figure.
ControllerLoss measure_controller_loss(std::span<const can::LogEntry> bus_log, const CsvTable* truth,
                                       const ControllerLossLayout& layout);

}  // namespace hil::runner
