// The numbers a run is judged by, computed from the logs of one run.
// Each metric is defined in README.md ("Metrics"); the definitions live here.
#pragma once

#include <array>
#include <optional>
#include <span>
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
  /// The motors' limits, one per joint (the device list's drive.torque_limit_nm).
  std::vector<double> torque_limit_nm;
  double period_s = 0.004;
  double bitrate_bps = 1e6;
};

struct Summary {
  std::string scenario;
  double peak_normal_force_n = 0.0;           ///< true contact force peak (ground truth)
  double peak_measured_normal_force_n = 0.0;  ///< peak of the f_n the controller received
  /// The figure Tables 1–2 compare with the paper: the largest f_n in the
  /// F/T sensor's own output stream, every 0.5 ms output (the truth's
  /// sensor_normal_force_n; the controller's samples where the truth has
  /// no such column), in the same window (sensor_figures()) [N].
  double peak_sensor_normal_force_n = 0.0;
  int bounces = 0;
  /// Bounces as the sensor shows them (sensor_figures()).
  int bounces_sensor = 0;
  double force_rms_error_n = 0.0;
  double force_mean_n = 0.0;
  double force_std_n = 0.0;
  double tangential_rms_error_m = 0.0;
  double normal_rms_error_m = 0.0;
  std::vector<double> max_abs_torque_nm;  ///< per joint (every tau<j>_nm column of controller.csv)
  std::vector<double> torque_limit_nm;    ///< per joint, from the device list
  double xi_estimate = 0.0;
  std::array<double, 3> p_hat_final{0.0, 0.0, 0.0};
  /// Pagilla: p̂ when the trajectory reaches A (p_hat_at_a()).
  std::array<double, 3> p_hat_at_a{0.0, 0.0, 0.0};
  double removed_volume_m3 = 0.0;
  double profile_max_deviation_m = 0.0;   ///< max |final height − target height| on the worked length
  double profile_rms_deviation_m = 0.0;
  /// Cycles with any motor at its limit (saturated_cycles()).
  long saturated_cycles = 0;
  /// Mean measured f_t / f_n over the steady window (mean_force_ratio()).
  double f_t_over_f_n = 0.0;
  /// Mean depth removed where material was removed (chamfer_width()).
  double chamfer_width_m = 0.0;
  /// Elastic cell (Barasuol): RMS of |x_d − x_true| (the truth's tool
  /// centre against the controller's reference) while the reference is at
  /// rest before the first cut (truth process force), from 0.25 s into the
  /// task [m].
  double static_position_error_m = 0.0;
  /// Standard deviation of the measured f_n from the first to the last cut
  /// (truth process force): the ripple-induced oscillation [N].
  double oscillation_rms_n = 0.0;
  /// Highest stock left on the worked cells that had stock [m].
  double remaining_height_max_m = 0.0;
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

// --- The steps of compute_summary, each reachable by a test -----------------
// They take plain columns (times in s, forces in N, lengths in m) and never
// throw; none is for the cycle (they allocate).

/// Ground-truth contact, with hysteresis.
struct ContactEvents {
  double first_contact_s = -1.0;          ///< first time true f_n > contact_on_n; −1: never
  std::vector<double> loss_times_s;       ///< every time contact was lost afterwards
};

/// Contact from the plant's truth rows: on when the true f_n rises above
/// `contact_on_n`; lost when the tool has separated by more than
/// `bounce_gap_m` (penetration_m < −gap) or, when `penetration_m` is empty
/// (a truth without that column), when f_n falls below `contact_off_n`.
/// `t_s`, `f_n_n` and a non-empty `penetration_m` have one entry per row.
ContactEvents detect_contacts(std::span<const double> t_s, std::span<const double> f_n_n,
                              std::span<const double> penetration_m, const MeasureConfig& config);

/// Where the controller's phases change, and its constrained interval.
struct PhaseWindows {
  double constrained_start_s = -1.0;  ///< first cycle in "constrained" (after row 0); −1: none
  double constrained_end_s = -1.0;    ///< last cycle in "constrained"
  std::vector<std::string> switches;  ///< "t=1.234 free->transition", one per change
};

/// The phases in which a law controls the contact force: Pagilla's
/// "constrained", the five-bar's "hybrid" (position along, force normal).
bool is_constrained_phase(const std::string& phase) noexcept;

/// Scans the controller's `phase` column (one entry per cycle at `t_s`).
/// Row 0 only serves as the phase before row 1 (the loop never starts
/// constrained).
PhaseWindows find_phase_windows(std::span<const double> t_s, std::span<const std::string> phase);

/// End of the impact window [s]: constrained start + steady_after_s, or,
/// without a constrained phase, first contact + impact_window_s.
double impact_window_end_s(const PhaseWindows& phases, double first_contact_s,
                           const MeasureConfig& config);

/// Largest `values[i]` with `from_s` ≤ t_s[i] ≤ `to_s`, and never below 0
/// (0 when no sample lies in the window). Used for both peak forces [N].
double peak_in_window(std::span<const double> t_s, std::span<const double> values, double from_s,
                      double to_s);

/// Contact losses strictly before `end_s` (the end of the constrained phase,
/// or of the run): leaving the surface at B is not a bounce.
int count_bounces(std::span<const double> loss_times_s, double end_s);

/// The statistics of the steady constrained phase.
struct SteadyStatistics {
  std::size_t samples = 0;
  double force_mean_n = 0.0;
  double force_std_n = 0.0;            ///< population standard deviation of f_n
  double force_rms_error_n = 0.0;      ///< rms(f_n − f_nd)
  double tangential_rms_error_m = 0.0; ///< rms(e_t)
  double normal_rms_error_m = 0.0;     ///< rms(e_n)
};

/// The steady window [s]: steady_after_s after entering constrained motion
/// to steady_end_margin_s before leaving it.
struct TimeWindow {
  double from_s = 0.0;
  double to_s = 0.0;
};
TimeWindow steady_window(const PhaseWindows& phases, const MeasureConfig& config);

/// Statistics over the cycles in "constrained" with `window.from_s` ≤ t ≤
/// `window.to_s` (all zero when there are none). Columns one per cycle.
SteadyStatistics steady_statistics(std::span<const double> t_s, std::span<const std::string> phase,
                                   std::span<const double> f_n_n, std::span<const double> e_t_m,
                                   std::span<const double> e_n_m, TimeWindow window,
                                   double f_nd_n);

/// Root mean square of `v` (0 for no samples).
double rms(std::span<const double> v);

/// What the finished profile says: removed volume and deviation from target.
struct ProfileMetrics {
  double removed_volume_m3 = 0.0;
  double max_deviation_m = 0.0;  ///< max |final − target| over worked cells
  double rms_deviation_m = 0.0;  ///< rms(final − target) over worked cells
};

/// The profile's columns (one entry per cell, x ascending) and edge width.
struct ProfileColumns {
  std::span<const double> x_m, initial_height_m, final_height_m, target_height_m, worked;
  double width_m = 0.0;
};

/// Removed volume = Σ (initial − final) · dx · width, dx the distance to the
/// next cell (the last cell: to the previous one; a single cell: 0); the
/// deviations over the cells with worked > 0.5.
ProfileMetrics profile_metrics(const ProfileColumns& profile);

/// Cycles in which any motor is at its limit: the law's saturation flag of
/// joint j (`sat_flags[j][i]` > 0.5, when the law logs one) or |τ_j| ≥
/// `limit_nm[j]` (when a limit is known, > 0). `tau_nm[j]` one entry per cycle.
long saturated_cycles(const std::vector<std::span<const double>>& tau_nm,
                      const std::vector<std::span<const double>>& sat_flags,
                      std::span<const double> limit_nm);

/// Mean of f_t / f_n (signed; f_t = tᵀf as the controller measured it) over
/// the cycles in a constrained phase within `window` with f_n > `min_f_n_n`
/// (0 when there are none).
double mean_force_ratio(std::span<const double> t_s, std::span<const std::string> phase,
                        std::span<const double> f_n_n, std::span<const double> f_t_n, TimeWindow window,
                        double min_f_n_n);

/// Chamfer width [m]: the mean depth removed, initial − final height, over
/// the profile's cells where more than `min_removed_m` was removed (the
/// chamfer's leg normal to the edge: the stock the tool took off); 0 when
/// nothing was removed.
double chamfer_width(std::span<const double> initial_height_m, std::span<const double> final_height_m,
                     double min_removed_m = 1e-6);

/// What the F/T sensor shows, as the paper could measure its Tables 1–2.
struct SensorFigures {
  double peak_normal_force_n = 0.0;  ///< largest sampled f_n in [from_s, to_s] (peak_in_window())
  int bounces = 0;                   ///< contact losses in the samples strictly before bounce_end_s
};

/// From samples of the sensor's filtered f_n at `t_s` (compute_summary()
/// passes the truth's sensor_normal_force_n, every output of the sensor, or
/// the controller's one per cycle): the peak in the impact window [`from_s`, `to_s`] (the
/// same window as the truth's peak), and the bounces: contact when f_n
/// rises above `contact_on_n`, lost when it falls below `contact_off_n`
/// (detect_contacts() without a penetration column), the losses after the
/// first contact strictly before `bounce_end_s` (count_bounces()). A loss
/// shorter than the sample spacing, or one in which the filtered force
/// stays above contact_off_n, is not seen.
SensorFigures sensor_figures(std::span<const double> t_s, std::span<const double> f_n_n, double from_s, double to_s,
                             double bounce_end_s, const MeasureConfig& config);

/// Pagilla & Yu's "estimated values after the free motion phase" (Sec. 5.1):
/// p̂ (`p_hat[i]`, one entry per cycle) in the first cycle whose `segment` is
/// "feed_ab", where the trajectory reaches A (p̂ adapts in free motion only,
/// so after an earlier first impact this is p̂ at that impact); the last
/// cycle's when none is. {0, 0, 0} for no cycles.
std::array<double, 3> p_hat_at_a(std::span<const std::string> segment,
                                 const std::array<std::span<const double>, 3>& p_hat);

/// Computes the summary from the controller's per-cycle CSV, the plant's
/// ground-truth CSV and (optional) finished profile CSV. Throws
/// std::runtime_error naming a missing file or column.
Summary compute_summary(const CsvTable& controller, const CsvTable& truth,
                        const std::optional<CsvTable>& profile, const MeasureConfig& config);

}  // namespace hil::runner
