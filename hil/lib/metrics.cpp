#include "hil/lib/metrics.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <tuple>
#include <utility>

#include "hil/lib/json_text.hpp"

namespace hil::runner {
namespace {

// Column names of the logs (controller: hil/controller/cycle_log.hpp;
// plant: plant/ground_truth.hpp). Kept here in one place.
constexpr const char* kT = "t_s";
constexpr const char* kPhase = "phase";
constexpr const char* kFn = "f_n_n";
constexpr const char* kEt = "e_t_m";
constexpr const char* kEn = "e_n_m";
constexpr const char* kTruthFn = "contact_normal_force_n";
constexpr const char* kTruthPenetration = "penetration_m";
constexpr const char* kTruthSensorFn = "sensor_normal_force_n";
constexpr const char* kTruthProcessFt = "process_tangential_force_n";  // the plant's cutting/grinding force  // tool into the true surface, < 0: gap

std::string num(double x) { return json_number(x); }
std::string quote(const std::string& s) { return json_string(s); }

// [a, b, ...] with num() of each.
std::string num_list(const std::vector<double>& v) {
  std::string out = "[";
  for (std::size_t i = 0; i < v.size(); ++i) out += (i ? ", " : "") + num(v[i]);
  return out + "]";
}


}  // namespace

double rms(std::span<const double> v) {
  if (v.empty()) return 0.0;
  double s = 0;
  for (double x : v) s += x * x;
  return std::sqrt(s / static_cast<double>(v.size()));
}

namespace {
// Mean and population standard deviation of v (0, 0 when empty).
std::pair<double, double> mean_and_std(std::span<const double> v) {
  if (v.empty()) return {0.0, 0.0};
  double mean = 0;
  for (double x : v) mean += x;
  mean /= static_cast<double>(v.size());
  double var = 0;
  for (double x : v) var += (x - mean) * (x - mean);
  return {mean, std::sqrt(var / static_cast<double>(v.size()))};
}
}  // namespace

ContactEvents detect_contacts(std::span<const double> t_s, std::span<const double> f_n_n,
                              std::span<const double> penetration_m, const MeasureConfig& cfg) {
  const bool have_gap = !penetration_m.empty();
  ContactEvents events;
  bool in_contact = false;
  for (std::size_t i = 0; i < t_s.size(); ++i) {
    if (!in_contact && f_n_n[i] > cfg.contact_on_n) {
      in_contact = true;
      if (events.first_contact_s < 0) events.first_contact_s = t_s[i];
    } else if (in_contact &&
               (have_gap ? penetration_m[i] < -cfg.bounce_gap_m : f_n_n[i] < cfg.contact_off_n)) {
      in_contact = false;
      events.loss_times_s.push_back(t_s[i]);
    }
  }
  return events;
}

bool is_constrained_phase(const std::string& phase) noexcept {
  return phase == "constrained" || phase == "hybrid" || phase == "move";  // Pagilla, five-bar, elastic
}

PhaseWindows find_phase_windows(std::span<const double> t_s, std::span<const std::string> phase) {
  PhaseWindows w;
  for (std::size_t i = 1; i < phase.size(); ++i) {
    if (phase[i] != phase[i - 1]) {
      std::ostringstream o;
      o << "t=" << t_s[i] << " " << phase[i - 1] << "->" << phase[i];
      w.switches.push_back(o.str());
    }
    if (is_constrained_phase(phase[i])) {
      if (w.constrained_start_s < 0) w.constrained_start_s = t_s[i];
      w.constrained_end_s = t_s[i];
    }
  }
  return w;
}

double impact_window_end_s(const PhaseWindows& phases, double first_contact_s, const MeasureConfig& cfg) {
  return phases.constrained_start_s >= 0 ? phases.constrained_start_s + cfg.steady_after_s
                                         : first_contact_s + cfg.impact_window_s;
}

double peak_in_window(std::span<const double> t_s, std::span<const double> values, double from_s,
                      double to_s) {
  double peak = 0.0;
  for (std::size_t i = 0; i < t_s.size(); ++i)
    if (t_s[i] >= from_s && t_s[i] <= to_s) peak = std::max(peak, values[i]);
  return peak;
}

int count_bounces(std::span<const double> loss_times_s, double end_s) {
  int bounces = 0;
  for (double tl : loss_times_s)
    if (tl < end_s) ++bounces;
  return bounces;
}

TimeWindow steady_window(const PhaseWindows& phases, const MeasureConfig& cfg) {
  return {phases.constrained_start_s + cfg.steady_after_s, phases.constrained_end_s - cfg.steady_end_margin_s};
}

SteadyStatistics steady_statistics(std::span<const double> t_s, std::span<const std::string> phase,
                                   std::span<const double> f_n_n, std::span<const double> e_t_m,
                                   std::span<const double> e_n_m, TimeWindow window, double f_nd_n) {
  std::vector<double> ef, et, en, f;
  for (std::size_t i = 0; i < t_s.size(); ++i) {
    if (!is_constrained_phase(phase[i]) || t_s[i] < window.from_s || t_s[i] > window.to_s) continue;
    ef.push_back(f_n_n[i] - f_nd_n);
    f.push_back(f_n_n[i]);
    et.push_back(e_t_m[i]);
    en.push_back(e_n_m[i]);
  }
  SteadyStatistics st;
  st.samples = f.size();
  if (f.empty()) return st;
  std::tie(st.force_mean_n, st.force_std_n) = mean_and_std(f);
  st.force_rms_error_n = rms(ef);
  st.tangential_rms_error_m = rms(et);
  st.normal_rms_error_m = rms(en);
  return st;
}

// The constrained window split by contact: the position error off the part
// and the force's spread on it (the elastic cell's keys).
// The first and last truth time with a process force on the tool (the
// plant's cutting/grinding force, nonzero only while it removes material);
// {-1, -1} if nothing was cut.
std::pair<double, double> cut_interval(std::span<const double> truth_t_s, std::span<const double> process_tangential_n) {
  double from = -1.0, to = -1.0;
  for (std::size_t i = 0; i < truth_t_s.size() && i < process_tangential_n.size(); ++i)
    if (std::abs(process_tangential_n[i]) > 0.0) {
      if (from < 0) from = truth_t_s[i];
      to = truth_t_s[i];
    }
  return {from, to};
}

// The elastic cell's keys. While the reference rests at the start (after
// the first kStaticSettleS of the task, until the reference first moves or
// the first cut), the static position error of the TRUE tool centre (truth
// tool_x/y_m) against the controller's reference (xd_m, yd_m of the
// controller.csv row at the same plant time: a law on the rigid model
// cannot see its springs' sag in its own error). From the first to the
// last cut, the spread of the measured f_n (the ripple-induced
// oscillation). A run that never cuts has the first only.
constexpr double kStaticSettleS = 0.25;  // skipped at the task's start [s]

double static_rest_error_m(const CsvTable& ctl, const CsvTable& truth, std::span<const std::string> phase,
                           double until_s) {
  const auto& t = ctl.numbers(kT);
  const auto &xd = ctl.numbers("xd_m"), &yd = ctl.numbers("yd_m");
  const auto& tt = truth.numbers(kT);
  const auto &x = truth.numbers("tool_x_m"), &y = truth.numbers("tool_y_m");
  double task_start = -1.0;
  for (std::size_t k = 0; k < t.size(); ++k)
    if (phase[k] != "tare") {
      task_start = t[k];
      break;
    }
  std::vector<double> off;
  std::size_t k = 0;  // controller row at truth time tt[i] (both ascending)
  for (std::size_t i = 0; task_start >= 0 && i < tt.size() && tt[i] < until_s; ++i) {
    while (k + 1 < t.size() && t[k + 1] <= tt[i] + 1e-9) ++k;
    if (k == 0 || phase[k] == "tare" || tt[i] < task_start + kStaticSettleS) continue;
    if (xd[k] != xd[k - 1] || yd[k] != yd[k - 1]) break;  // the reference leaves the start
    off.push_back(std::hypot(x[i] - xd[k], y[i] - yd[k]));
  }
  return rms(off);
}

void add_cut_split(const CsvTable& ctl, const CsvTable& truth, std::span<const std::string> phase, TimeWindow window,
                   Summary& s) {
  if (!(truth.has(kTruthProcessFt) && truth.has("tool_x_m") && truth.has("tool_y_m") && ctl.has("xd_m") &&
        ctl.has("yd_m")))
    return;
  const auto [cut_from, cut_to] = cut_interval(truth.numbers(kT), truth.numbers(kTruthProcessFt));
  const bool cuts = cut_from >= 0;
  s.static_position_error_m =
      static_rest_error_m(ctl, truth, phase, cuts ? cut_from : std::numeric_limits<double>::infinity());
  if (!cuts) return;
  const auto& t = ctl.numbers(kT);
  const auto& fn = ctl.numbers(kFn);
  std::vector<double> on;
  for (std::size_t i = 0; i < t.size(); ++i)
    if (is_constrained_phase(phase[i]) && t[i] >= cut_from && t[i] <= cut_to && t[i] <= window.to_s) on.push_back(fn[i]);
  s.oscillation_rms_n = mean_and_std(on).second;
}

ProfileMetrics profile_metrics(const ProfileColumns& p) {
  ProfileMetrics m;
  const auto& x = p.x_m;
  std::vector<double> dev;
  for (std::size_t i = 0; i < x.size(); ++i) {
    const double dx = i + 1 < x.size() ? x[i + 1] - x[i] : (i > 0 ? x[i] - x[i - 1] : 0.0);
    m.removed_volume_m3 += (p.initial_height_m[i] - p.final_height_m[i]) * dx * p.width_m;
    if (p.worked[i] > 0.5) {
      const double d = p.final_height_m[i] - p.target_height_m[i];
      dev.push_back(d);
      m.max_deviation_m = std::max(m.max_deviation_m, std::abs(d));
    }
  }
  m.rms_deviation_m = rms(dev);
  return m;
}

long saturated_cycles(const std::vector<std::span<const double>>& tau_nm,
                      const std::vector<std::span<const double>>& sat_flags, std::span<const double> limit_nm) {
  std::size_t rows = 0;
  for (const auto& c : tau_nm) rows = std::max(rows, c.size());
  for (const auto& c : sat_flags) rows = std::max(rows, c.size());
  long n = 0;
  for (std::size_t i = 0; i < rows; ++i) {
    bool sat = false;
    for (const auto& c : sat_flags) sat = sat || (i < c.size() && c[i] > 0.5);
    for (std::size_t j = 0; j < tau_nm.size() && !sat; ++j)
      sat = j < limit_nm.size() && limit_nm[j] > 0.0 && i < tau_nm[j].size() &&
            std::abs(tau_nm[j][i]) >= limit_nm[j] * (1.0 - 1e-9);
    n += sat ? 1 : 0;
  }
  return n;
}

double mean_force_ratio(std::span<const double> t_s, std::span<const std::string> phase,
                        std::span<const double> f_n_n, std::span<const double> f_t_n, TimeWindow window,
                        double min_f_n_n) {
  double sum = 0.0;
  std::size_t n = 0;
  for (std::size_t i = 0; i < t_s.size(); ++i) {
    if (!is_constrained_phase(phase[i]) || t_s[i] < window.from_s || t_s[i] > window.to_s) continue;
    if (!(f_n_n[i] > min_f_n_n)) continue;
    sum += f_t_n[i] / f_n_n[i];
    ++n;
  }
  return n ? sum / static_cast<double>(n) : 0.0;
}

double chamfer_width(std::span<const double> initial_height_m, std::span<const double> final_height_m,
                     double min_removed_m) {
  double sum = 0.0;
  std::size_t n = 0;
  for (std::size_t i = 0; i < initial_height_m.size() && i < final_height_m.size(); ++i) {
    const double d = initial_height_m[i] - final_height_m[i];
    if (d > min_removed_m) {
      sum += d;
      ++n;
    }
  }
  return n ? sum / static_cast<double>(n) : 0.0;
}

SensorFigures sensor_figures(std::span<const double> t_s, std::span<const double> f_n_n, double from_s, double to_s,
                             double bounce_end_s, const MeasureConfig& cfg) {
  SensorFigures f;
  f.peak_normal_force_n = peak_in_window(t_s, f_n_n, from_s, to_s);
  f.bounces = count_bounces(detect_contacts(t_s, f_n_n, {}, cfg).loss_times_s, bounce_end_s);
  return f;
}

std::array<double, 3> p_hat_at_a(std::span<const std::string> segment,
                                 const std::array<std::span<const double>, 3>& p_hat) {
  std::size_t rows = segment.size();
  for (const auto& c : p_hat) rows = std::min(rows, c.size());
  if (rows == 0) return {0.0, 0.0, 0.0};
  std::size_t k = rows - 1;
  for (std::size_t i = 0; i < rows; ++i)
    if (segment[i] == "feed_ab") {
      k = i;
      break;
    }
  return {p_hat[0][k], p_hat[1][k], p_hat[2][k]};
}

namespace {

/// Pagilla's p̂ at A (p_hat_at_a()), when the log has the segment and p̂ columns.
void add_p_hat_at_a(const CsvTable& ctl, Summary& s) {
  if (!(ctl.has("segment") && ctl.has("p1_hat") && ctl.has("p2_hat") && ctl.has("p3_hat"))) return;
  s.p_hat_at_a = p_hat_at_a(ctl.text("segment"), {ctl.numbers("p1_hat"), ctl.numbers("p2_hat"), ctl.numbers("p3_hat")});
}

/// Largest |τ| per joint, final ξ̂ and p̂, overruns and the longest compute.
void add_controller_totals(const CsvTable& ctl, Summary& s) {
  for (int j = 1; ctl.has("tau" + std::to_string(j) + "_nm"); ++j) {
    double peak = 0.0;
    for (double x : ctl.numbers("tau" + std::to_string(j) + "_nm")) peak = std::max(peak, std::abs(x));
    s.max_abs_torque_nm.push_back(peak);
  }
  // The Pagilla law's estimates; other laws have none (the keys stay 0).
  if (ctl.has("xi_hat")) s.xi_estimate = ctl.numbers("xi_hat").back();
  for (int i = 0; i < 3; ++i)
    if (ctl.has("p" + std::to_string(i + 1) + "_hat"))
      s.p_hat_final[i] = ctl.numbers("p" + std::to_string(i + 1) + "_hat").back();
  {
    std::vector<std::span<const double>> tau, sat;
    for (int j = 1; ctl.has("tau" + std::to_string(j) + "_nm"); ++j) {
      tau.emplace_back(ctl.numbers("tau" + std::to_string(j) + "_nm"));
      if (ctl.has("sat" + std::to_string(j))) sat.emplace_back(ctl.numbers("sat" + std::to_string(j)));
    }
    s.saturated_cycles = saturated_cycles(tau, sat, s.torque_limit_nm);
  }
  if (ctl.has("overrun"))
    for (double x : ctl.numbers("overrun")) s.overruns += x > 0.5 ? 1 : 0;
  if (ctl.has("compute_us"))
    for (double x : ctl.numbers("compute_us")) s.max_cycle_compute_us = std::max(s.max_cycle_compute_us, x);
}

/// Σ A_i dx, dx as profile_metrics(): the removed volume of a chamfer
/// profile (plant removal = "grinding_energy"), whose column removed_area_m2
/// is each cell's removed cross-section A_i across the edge; the sheet
/// thickness does not enter.
double chamfer_removed_volume_m3(std::span<const double> x_m, std::span<const double> removed_area_m2) {
  double v = 0.0;
  for (std::size_t i = 0; i < x_m.size() && i < removed_area_m2.size(); ++i) {
    const double dx = i + 1 < x_m.size() ? x_m[i + 1] - x_m[i] : (i > 0 ? x_m[i] - x_m[i - 1] : 0.0);
    v += removed_area_m2[i] * dx;
  }
  return v;
}

/// profile_metrics() of the profile CSV's columns (throws naming a missing
/// one); a chamfer profile's removed volume from its removed_area_m2 column.
void add_profile(const CsvTable& profile, Summary& s) {
  ProfileColumns cols;
  cols.x_m = profile.numbers("x_m");
  cols.initial_height_m = profile.numbers("initial_height_m");
  cols.final_height_m = profile.numbers("final_height_m");
  cols.target_height_m = profile.numbers("target_height_m");
  cols.worked = profile.numbers("worked");
  cols.width_m = profile.has("width_m") ? profile.numbers("width_m").front() : 0.0;
  const ProfileMetrics m = profile_metrics(cols);
  s.removed_volume_m3 = profile.has("removed_area_m2")
                            ? chamfer_removed_volume_m3(cols.x_m, profile.numbers("removed_area_m2"))
                            : m.removed_volume_m3;
  s.profile_max_deviation_m = m.max_deviation_m;
  s.profile_rms_deviation_m = m.rms_deviation_m;
  s.chamfer_width_m = chamfer_width(cols.initial_height_m, cols.final_height_m);
  for (std::size_t i = 0; i < cols.x_m.size(); ++i)
    if (cols.initial_height_m[i] > 0.0 && cols.worked[i] > 0.5)
      s.remaining_height_max_m = std::max(s.remaining_height_max_m, cols.final_height_m[i]);
}

}  // namespace

Summary compute_summary(const CsvTable& ctl, const CsvTable& truth,
                        const std::optional<CsvTable>& profile, const MeasureConfig& cfg) {
  Summary s;
  s.f_nd_n = cfg.f_nd_n;
  s.torque_limit_nm = cfg.torque_limit_nm;
  s.period_s = cfg.period_s;
  const auto& t = ctl.numbers(kT);
  const auto& phase = ctl.text(kPhase);
  const auto& fn = ctl.numbers(kFn);
  s.cycles = static_cast<long>(ctl.rows());
  if (ctl.rows() == 0) throw std::runtime_error("controller log has no cycles");
  s.sim_s = t.back() + cfg.period_s;

  const auto& tt = truth.numbers(kT);
  const auto& tfn = truth.numbers(kTruthFn);
  const std::vector<double> no_gap;
  const auto& pen = truth.has(kTruthPenetration) ? truth.numbers(kTruthPenetration) : no_gap;
  const ContactEvents contacts = detect_contacts(tt, tfn, pen, cfg);
  s.first_contact_s = contacts.first_contact_s;

  PhaseWindows phases = find_phase_windows(t, phase);
  s.phase_switches = std::move(phases.switches);

  // peak_normal_force_n: the largest true contact normal force (ground truth,
  // the plant's maximum over each row's window), as Table 1 compares;
  // peak_measured_normal_force_n: the largest f_n the controller received.
  if (contacts.first_contact_s >= 0) {
    const double window_end = impact_window_end_s(phases, contacts.first_contact_s, cfg);
    s.peak_normal_force_n = peak_in_window(tt, tfn, contacts.first_contact_s, window_end);
    s.peak_measured_normal_force_n = peak_in_window(t, fn, contacts.first_contact_s, window_end);
  }
  s.bounces = count_bounces(contacts.loss_times_s,
                            phases.constrained_end_s >= 0 ? phases.constrained_end_s : s.sim_s);
  if (contacts.first_contact_s >= 0) {
    // The sensor's own output stream (every 0.5 ms output, the plant's
    // truth column) where the truth has it; else the controller's samples.
    const bool stream = truth.has(kTruthSensorFn);
    const SensorFigures sensor = sensor_figures(
        stream ? tt : t, stream ? truth.numbers(kTruthSensorFn) : fn, contacts.first_contact_s,
        impact_window_end_s(phases, contacts.first_contact_s, cfg),
        phases.constrained_end_s >= 0 ? phases.constrained_end_s : s.sim_s, cfg);
    s.peak_sensor_normal_force_n = sensor.peak_normal_force_n;
    s.bounces_sensor = sensor.bounces;
  }

  if (phases.constrained_start_s >= 0) {
    const SteadyStatistics st = steady_statistics(t, phase, fn, ctl.numbers(kEt), ctl.numbers(kEn),
                                                  steady_window(phases, cfg), cfg.f_nd_n);
    s.force_mean_n = st.force_mean_n;
    s.force_std_n = st.force_std_n;
    s.force_rms_error_n = st.force_rms_error_n;
    s.tangential_rms_error_m = st.tangential_rms_error_m;
    s.normal_rms_error_m = st.normal_rms_error_m;
    if (ctl.has("f_t_n"))
      s.f_t_over_f_n = mean_force_ratio(t, phase, fn, ctl.numbers("f_t_n"), steady_window(phases, cfg),
                                        cfg.contact_off_n);
  }
  if (phases.constrained_start_s >= 0)
    add_cut_split(ctl, truth, phase, steady_window(phases, cfg), s);
  add_controller_totals(ctl, s);
  add_p_hat_at_a(ctl, s);
  if (profile && profile->rows() > 0) add_profile(*profile, s);
  return s;
}

std::string Summary::to_json() const {
  std::ostringstream o;
  o << "{\n";
  o << "  \"scenario\": " << quote(scenario) << ",\n";
  o << "  \"pacing\": " << quote(pacing) << ",\n";
  o << "  \"period_s\": " << num(period_s) << ",\n";
  o << "  \"f_nd_n\": " << num(f_nd_n) << ",\n";
  o << "  \"first_contact_s\": " << num(first_contact_s) << ",\n";
  o << "  \"peak_normal_force_n\": " << num(peak_normal_force_n) << ",\n";
  o << "  \"peak_measured_normal_force_n\": " << num(peak_measured_normal_force_n) << ",\n";
  o << "  \"peak_sensor_normal_force_n\": " << num(peak_sensor_normal_force_n) << ",\n";
  o << "  \"bounces\": " << bounces << ",\n";
  o << "  \"bounces_sensor\": " << bounces_sensor << ",\n";
  o << "  \"force_rms_error_n\": " << num(force_rms_error_n) << ",\n";
  o << "  \"force_mean_n\": " << num(force_mean_n) << ",\n";
  o << "  \"force_std_n\": " << num(force_std_n) << ",\n";
  o << "  \"tangential_rms_error_m\": " << num(tangential_rms_error_m) << ",\n";
  o << "  \"normal_rms_error_m\": " << num(normal_rms_error_m) << ",\n";
  o << "  \"max_abs_torque_nm\": " << num_list(max_abs_torque_nm) << ",\n";
  o << "  \"torque_limit_nm\": " << num_list(torque_limit_nm) << ",\n";
  o << "  \"xi_estimate\": " << num(xi_estimate) << ",\n";
  o << "  \"p_hat_final\": [" << num(p_hat_final[0]) << ", " << num(p_hat_final[1]) << ", " << num(p_hat_final[2]) << "],\n";
  o << "  \"p_hat_at_a\": [" << num(p_hat_at_a[0]) << ", " << num(p_hat_at_a[1]) << ", " << num(p_hat_at_a[2]) << "],\n";
  o << "  \"removed_volume_m3\": " << num(removed_volume_m3) << ",\n";
  o << "  \"profile_max_deviation_m\": " << num(profile_max_deviation_m) << ",\n";
  o << "  \"profile_rms_deviation_m\": " << num(profile_rms_deviation_m) << ",\n";
  o << "  \"saturated_cycles\": " << saturated_cycles << ",\n";
  o << "  \"f_t_over_f_n\": " << num(f_t_over_f_n) << ",\n";
  o << "  \"chamfer_width_m\": " << num(chamfer_width_m) << ",\n";
  o << "  \"static_position_error_m\": " << num(static_position_error_m) << ",\n";
  o << "  \"oscillation_rms_n\": " << num(oscillation_rms_n) << ",\n";
  o << "  \"remaining_height_max_m\": " << num(remaining_height_max_m) << ",\n";
  o << "  \"cycles\": " << cycles << ",\n";
  o << "  \"overruns\": " << overruns << ",\n";
  o << "  \"max_cycle_compute_us\": " << num(max_cycle_compute_us) << ",\n";
  o << "  \"bus_load_worst_case\": {\"bits_per_cycle\": " << num(bus_load.bits_per_cycle_worst)
    << ", \"bits_per_cycle_mean\": " << num(bus_load.bits_per_cycle_mean)
    << ", \"bits_per_cycle_median\": " << num(bus_load.bits_per_cycle_median)
    << ", \"utilisation_at_period\": " << num(bus_load.utilisation_at_period)
    << ", \"max_rate_hz_at_70_percent\": " << num(bus_load.max_rate_hz)
    << ", \"cycles\": " << bus_load.cycles << "},\n";
  o << "  \"phase_switches\": [";
  for (std::size_t i = 0; i < phase_switches.size(); ++i)
    o << (i ? ", " : "") << quote(phase_switches[i]);
  o << "],\n";
  o << "  \"wall_s\": " << num(wall_s) << ",\n";
  o << "  \"sim_s\": " << num(sim_s) << "\n";
  o << "}\n";
  return o.str();
}

}  // namespace hil::runner
