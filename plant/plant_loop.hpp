// serve_bus(): the plant's loop on a CAN bus, as one function used by
// build/bin/plant, the in-process lockstep benchmark and the control-loop
// tests (so there is one copy of it).
//
// After SYNC k the TPDOs are out at once (PlantHost::handle); the period is
// integrated when the polled sensor's READ_SG has been answered (or after
// plant.sensor_request_wait_s), so the controller computes while the
// physics runs instead of after it. The inputs were fixed at SYNC: the
// order changes the latency, never the result.
#pragma once

#include <atomic>
#include <cstdint>
#include <string>

#include "drivers/can/can_bus.hpp"
#include "plant/plant_host.hpp"

namespace hil::plant {

/// Wall time the physics took per period (the plant owns no clock; this is
/// only for the log and for telling whether realtime pacing can be held).
struct PhysicsTiming {
  std::uint64_t periods = 0;
  double total_s = 0.0;
  double max_s = 0.0;
  double max_at_s = 0.0;  ///< simulated time at the end of the slowest period
  double first_s = 0.0;
  double mean_s() const noexcept { return periods ? total_s / static_cast<double>(periods) : 0.0; }
  std::uint64_t bus_errors = 0;    ///< error frames / bus state events received
  std::string first_bus_error;     ///< the first one's description (logged by the owner after the run)
  bool ended_on_nmt_stop = false;  ///< the loop ended because both drives were put in NMT Stopped
};

struct PlantLoopOptions {
  /// Also end once both drives have been put in NMT Stopped (after having
  /// been Operational); without it NMT stop only stops the PDOs (CiA 301).
  bool exit_on_nmt_stop = false;
  /// Set (by the owner, from another thread or a signal handler) once the
  /// master is known to be gone under realtime pacing: from then the cell
  /// keeps time on the wall clock (PlantHost::advance_without_sync), so the
  /// drives' fault reaction is seen in the truth (docs/safety.md). Null:
  /// never (the cell only advances on SYNC).
  const std::atomic<bool>* master_lost = nullptr;
};

/// Starts `host` (boot-up messages) and serves `bus` until `stop` is set (or
/// the NMT stop of options), then handles the frames already received and
/// integrates the last SYNC's period (with the master lost: every period
/// due by then, however long the physics takes). Bus error events are
/// counted. Throws what the bus throws.
PhysicsTiming serve_bus(PlantHost& host, can::CanBus& bus, const std::atomic<bool>& stop,
                        const PlantLoopOptions& options = {});

}  // namespace hil::plant
