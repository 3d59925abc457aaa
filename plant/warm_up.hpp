// Warming the plant's code paths before the cyclic phase.
//
// The first period a process integrates costs far more than the others: the
// pages of ODE's and the cell's working memory are faulted in, lazy symbol
// binding runs, caches are cold, and under an emulator (QEMU TCG, the test
// VM) every code path is translated the first time it runs: measured there,
// 45 to 87 ms for the first 4 ms period against a mean of 2 ms, i.e. a dozen
// late replies in a row at the start of a realtime run. warm_up() pays that
// before the bus starts: it integrates a few periods of a scratch cell built
// from the same configuration, in free motion and with the tool pressed on
// the workpiece (contact, fine steps, the process model), then throws the
// scratch cell away. The cell that runs the task is untouched, so a run's
// results do not depend on it.
#pragma once

#include "plant/plant_config.hpp"

namespace hil::plant {

struct WarmUpReport {
  int periods = 0;         ///< periods integrated in all
  bool contact = false;    ///< the surface was reachable: the in-contact periods ran
  double max_contact_force_n = 0.0;  ///< largest normal contact force seen in them
  double wall_s = 0.0;     ///< time it took
};

/// Integrates `periods` free-motion and `periods` in-contact periods of a
/// scratch Cell built from `config`. Throws what Cell's constructor throws.
WarmUpReport warm_up(const PlantConfig& config, int periods = 3);

}  // namespace hil::plant
