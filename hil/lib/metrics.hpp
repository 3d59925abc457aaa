// The numbers a run is judged by, computed from the logs of one run.
// Each metric is defined in README.md ("Metrics"); the definitions live here.
#pragma once

#include <array>
#include <optional>
#include <string>
#include <vector>

#include "hil/lib/bus_load.hpp"
#include "hil/lib/csv_table.hpp"

namespace hil::runner {

/// Windows and thresholds of the metric definitions ([measure] section).
struct MeasureConfig {
  double impact_window_s = 1.0;         ///< peak force window when no constrained phase follows
  double steady_after_s = 1.0;          ///< steady phase starts this long after entering constrained
  double steady_end_margin_s = 0.2;     ///< ... and ends this long before leaving it
  double contact_on_n = 2.0;            ///< ground-truth contact when true f_n rises above this
  double contact_off_n = 0.5;           ///< ... and lost when it falls below this (truth without penetration_m)
  /// With the truth's penetration_m: contact is lost only when the tool has
  /// separated from the part by more than this gap [m] (a tool resting at
  /// a fraction of a newton is in contact; 10 µm is below what the arm's
  /// encoders resolve at the tool, ~25 µm).
  double bounce_gap_m = 1e-5;
  double f_nd_n = 45.0;                 ///< desired normal force (from [controller])
  std::array<double, 2> torque_limit_nm{245.0, 40.0};
  double period_s = 0.004;
  double bitrate_bps = 1e6;
};

struct Summary {
  std::string scenario;
  double peak_normal_force_n = 0.0;           ///< true contact force peak (ground truth)
  double peak_measured_normal_force_n = 0.0;  ///< peak of the f_n the controller received
  int bounces = 0;
  double force_rms_error_n = 0.0;
  double force_mean_n = 0.0;
  double force_std_n = 0.0;
  double tangential_rms_error_m = 0.0;
  double normal_rms_error_m = 0.0;
  std::array<double, 2> max_abs_torque_nm{0.0, 0.0};
  std::array<double, 2> torque_limit_nm{245.0, 40.0};
  double xi_estimate = 0.0;
  std::array<double, 3> p_hat_final{0.0, 0.0, 0.0};
  double removed_volume_m3 = 0.0;
  double profile_max_deviation_m = 0.0;   ///< max |final height − target height| on the worked length
  double profile_rms_deviation_m = 0.0;
  long cycles = 0;
  long overruns = 0;
  double max_cycle_compute_us = 0.0;
  BusLoad bus_load;
  double wall_s = 0.0;
  double sim_s = 0.0;
  double first_contact_s = -1.0;
  std::vector<std::string> phase_switches;  ///< "t=1.234 free->transition"
  double f_nd_n = 0.0;
  double period_s = 0.0;
  std::string pacing;

  /// JSON object with the keys documented in README.md.
  std::string to_json() const;
};

/// Computes the summary from the controller's per-cycle CSV, the plant's
/// ground-truth CSV and (optional) finished profile CSV. Throws
/// std::runtime_error naming a missing file or column.
Summary compute_summary(const CsvTable& controller, const CsvTable& truth,
                        const std::optional<CsvTable>& profile, const MeasureConfig& config);

}  // namespace hil::runner
