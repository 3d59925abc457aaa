// run_plant_session(): the plant program's body (build/bin/plant without its
// command line and signals), so the program and an in-process `hil run
// --bus loopback` run one copy of it.
//
// On the given bus: warm-up on a scratch cell (plant/warm_up.hpp), the
// PlantHost (two CiA 402 drives and the F/T sensor), the ground-truth
// writer, serve_bus() until `stop` (or NMT stop), then the finished
// profile and the timing lines. Includes nothing of hil/.
#pragma once

#include <atomic>
#include <cstdint>
#include <string>

#include "drivers/can/can_bus.hpp"
#include "plant/plant_config.hpp"
#include "plant/plant_loop.hpp"

namespace spdlog {
class logger;
}

namespace hil::plant {

struct PlantSessionOptions {
  std::string truth_path;        ///< ground-truth CSV; empty: none
  std::string profile_path;      ///< finished stock profile CSV; empty: none
  int truth_decimation = 1;      ///< write every n-th truth row (>= 1)
  bool exit_on_nmt_stop = false; ///< also end once both drives are NMT Stopped
  /// Where the session's own lines go; null: spdlog's default logger.
  /// (What the libraries below log goes to the default logger.)
  spdlog::logger* log = nullptr;
  /// PlantLoopOptions::master_lost: set once the master is gone under
  /// realtime pacing (build/bin/plant: SIGUSR1); null: never.
  const std::atomic<bool>* master_lost = nullptr;
};

struct PlantSessionResult {
  int exit_status = 0;           ///< 0 served until stopped; 1 failed (error says why)
  std::string error;             ///< what failed; empty on success
  PhysicsTiming timing;          ///< wall time of the physics per period
  std::uint64_t syncs = 0;       ///< SYNCs integrated
  double sim_time_s = 0.0;       ///< cell time at the end [s]
  double removed_volume_m3 = 0.0;
};

/// Runs the cell on `bus` (which must outlive the call) until `stop` is set
/// (or, with exit_on_nmt_stop, both drives are stopped), then writes the
/// profile and closes the truth (a lost truth row is a failure). Never
/// throws: a failure is returned with its message. Not cycle code; it owns
/// the plant's cycle while it runs.
PlantSessionResult run_plant_session(can::CanBus& bus, const PlantConfig& config,
                                     const PlantSessionOptions& options, const std::atomic<bool>& stop);

}  // namespace hil::plant
