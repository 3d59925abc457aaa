// A lockstep run's cycle split into its compute and its communication
// (docs/performance.md, "A lockstep cycle: compute and communication"), from
// what the run already writes: controller.csv's wall_s (after each cycle's
// RPDOs, seconds since the task's first SYNC), compute_us (the law alone)
// and cycle_us (SYNC sent to RPDO written), and plant.log's "physics per
// period: mean X ms" (plant/plant_loop.hpp PhysicsTiming, logged by the
// plant session). Communication is the rest: frames, wake-ups, the
// recorder, the log queue. The plant integrates while the controller's law
// runs (plant/plant_loop.hpp), so wall − physics − law is a lower bound of
// the communication, low by at most the law's time.
#pragma once

#include <optional>
#include <string>

#include "hil/lib/csv_table.hpp"

namespace hil::runner {

struct CycleTiming {
  long cycles = 0;                   ///< controller.csv rows (the tare included)
  double wall_per_cycle_us = 0.0;    ///< mean SYNC-to-SYNC of the controller (wall_s's step)
  double law_per_cycle_us = 0.0;     ///< mean compute_us
  double sync_to_rpdo_us = 0.0;      ///< mean cycle_us
  /// The plant's physics per period (plant.log); NaN when the log has none.
  double plant_physics_per_cycle_us = 0.0;
  /// wall − law − physics (NaN without the physics).
  double communication_per_cycle_us() const noexcept {
    return wall_per_cycle_us - law_per_cycle_us - plant_physics_per_cycle_us;
  }
};

/// The plant's mean physics per period [s] from plant.log's text; nullopt
/// when it has no "physics per period: mean X ms" line.
std::optional<double> plant_physics_per_period_s(const std::string& plant_log);

/// The split from controller.csv and plant.log's text. Throws
/// std::runtime_error naming the column when controller.csv lacks wall_s,
/// compute_us or cycle_us.
CycleTiming cycle_timing(const CsvTable& controller_csv, const std::string& plant_log);

/// `"cycle_timing": {...}` on one line (no trailing comma or newline).
std::string cycle_timing_json(const CycleTiming& timing);

/// summary.json's text with the cycle_timing object as its last member.
/// Throws std::runtime_error if `summary_json` does not end in "}".
std::string with_cycle_timing(const std::string& summary_json, const CycleTiming& timing);

}  // namespace hil::runner
