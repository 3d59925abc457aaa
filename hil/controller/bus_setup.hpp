// The CANopen/ATI master configuration the controller derives from its
// scenario: one DriveMasterConfig per drive, the group's cyclic settings
// and the F/T sensor master's. Used by build/bin/controller and by the
// in-process lockstep benchmark, so both bring the cell up the same way.
#pragma once

#include <vector>

#include "drivers/ati/ft_sensor_master.hpp"
#include "drivers/cia402/cia402_group.hpp"
#include "hil/controller/controller_config.hpp"

namespace hil::controller {

struct BusSetup {
  std::vector<hil::cia402::DriveMasterConfig> drives;  ///< drive 1 (base), drive 2 (elbow)
  hil::cia402::GroupConfig group;
  hil::ati::FtSensorMasterConfig sensor;
};

/// 0x1006 = the period; in lockstep the drives' SYNC-loss supervision
/// (0x2000 × 0x1006) is widened to the lockstep deadline, in realtime it is
/// pacing.drive_sync_timeout_periods (0: the drive's own). Never throws.
BusSetup bus_setup(const ControllerProgramConfig& cfg);

}  // namespace hil::controller
