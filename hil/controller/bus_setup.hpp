// The hardware configuration the controller derives from its scenario: the
// device list, one DriveMasterConfig per drive and the group's cyclic
// settings. Used by build/bin/controller and the in-process runs, so both
// bring the cell up the same way.
#pragma once

#include "hil/controller/cell_hardware.hpp"
#include "hil/controller/controller_config.hpp"

namespace hil::controller {

/// 0x1006 = the period; in lockstep the drives' SYNC-loss supervision
/// (0x2000 × 0x1006) is widened to the lockstep deadline, in realtime it is
/// pacing.drive_sync_timeout_periods (0: the drive's own); devices.can_fd
/// puts the drives' PDOs on CAN FD (DriveMasterConfig::can_fd). Never throws.
CellHardwareConfig hardware_config(const ControllerProgramConfig& cfg);

}  // namespace hil::controller
