#include "hil/lib/metrics.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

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
constexpr const char* kTruthPenetration = "penetration_m";  // tool into the true surface, < 0: gap

double rms(const std::vector<double>& v) {
  if (v.empty()) return 0.0;
  double s = 0;
  for (double x : v) s += x * x;
  return std::sqrt(s / static_cast<double>(v.size()));
}

std::string num(double x) {
  if (!std::isfinite(x)) return "null";
  std::ostringstream o;
  o.precision(10);
  o << x;
  return o.str();
}

std::string quote(const std::string& s) {
  std::string o = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') o.push_back('\\');
    o.push_back(c);
  }
  return o + "\"";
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

  // Ground-truth contact with hysteresis: on when the true f_n rises above
  // contact_on_n; lost when the tool has separated by more than bounce_gap_m
  // (penetration_m below −gap), or, for a truth without penetration_m, when
  // the true f_n falls below contact_off_n.
  const auto& tt = truth.numbers(kT);
  const auto& tfn = truth.numbers(kTruthFn);
  const bool have_gap = truth.has(kTruthPenetration);
  const std::vector<double> no_gap;
  const auto& pen = have_gap ? truth.numbers(kTruthPenetration) : no_gap;
  bool in_contact = false;
  double first_contact = -1.0;
  std::vector<double> contact_loss_times;
  for (std::size_t i = 0; i < tt.size(); ++i) {
    if (!in_contact && tfn[i] > cfg.contact_on_n) {
      in_contact = true;
      if (first_contact < 0) first_contact = tt[i];
    } else if (in_contact && (have_gap ? pen[i] < -cfg.bounce_gap_m : tfn[i] < cfg.contact_off_n)) {
      in_contact = false;
      contact_loss_times.push_back(tt[i]);
    }
  }
  s.first_contact_s = first_contact;

  // Phase switches and the constrained interval.
  double constrained_start = -1.0, constrained_end = -1.0;
  for (std::size_t i = 1; i < phase.size(); ++i) {
    if (phase[i] != phase[i - 1]) {
      std::ostringstream o;
      o << "t=" << t[i] << " " << phase[i - 1] << "->" << phase[i];
      s.phase_switches.push_back(o.str());
    }
    if (phase[i] == "constrained") {
      if (constrained_start < 0) constrained_start = t[i];
      constrained_end = t[i];
    }
  }

  // The impact window: from the first contact until the steady constrained
  // phase begins (constrained start + steady_after_s); without a constrained
  // phase, impact_window_s after the first contact.
  const double window_end = constrained_start >= 0 ? constrained_start + cfg.steady_after_s
                                                   : first_contact + cfg.impact_window_s;
  // peak_normal_force_n: the largest true contact normal force (ground truth,
  // the plant's maximum over each row's window), as Table 1 compares;
  // peak_measured_normal_force_n: the largest f_n the controller received.
  if (first_contact >= 0) {
    for (std::size_t i = 0; i < tt.size(); ++i)
      if (tt[i] >= first_contact && tt[i] <= window_end)
        s.peak_normal_force_n = std::max(s.peak_normal_force_n, tfn[i]);
    for (std::size_t i = 0; i < t.size(); ++i)
      if (t[i] >= first_contact && t[i] <= window_end)
        s.peak_measured_normal_force_n = std::max(s.peak_measured_normal_force_n, fn[i]);
  }
  // bounces: contact losses after the first contact, until the end of the
  // constrained phase (leaving the surface at B is not a bounce).
  const double bounce_end = constrained_end >= 0 ? constrained_end : s.sim_s;
  for (double tl : contact_loss_times)
    if (tl < bounce_end) ++s.bounces;

  // Steady constrained phase.
  if (constrained_start >= 0) {
    const double a = constrained_start + cfg.steady_after_s;
    const double b = constrained_end - cfg.steady_end_margin_s;
    std::vector<double> ef, et, en, f;
    const auto& e_t = ctl.numbers(kEt);
    const auto& e_n = ctl.numbers(kEn);
    for (std::size_t i = 0; i < t.size(); ++i) {
      if (phase[i] != "constrained" || t[i] < a || t[i] > b) continue;
      ef.push_back(fn[i] - cfg.f_nd_n);
      f.push_back(fn[i]);
      et.push_back(e_t[i]);
      en.push_back(e_n[i]);
    }
    if (!f.empty()) {
      double mean = 0;
      for (double x : f) mean += x;
      mean /= static_cast<double>(f.size());
      double var = 0;
      for (double x : f) var += (x - mean) * (x - mean);
      s.force_mean_n = mean;
      s.force_std_n = std::sqrt(var / static_cast<double>(f.size()));
      s.force_rms_error_n = rms(ef);
      s.tangential_rms_error_m = rms(et);
      s.normal_rms_error_m = rms(en);
    }
  }

  for (int j = 0; j < 2; ++j) {
    const auto& tau = ctl.numbers("tau" + std::to_string(j + 1) + "_nm");
    for (double x : tau) s.max_abs_torque_nm[j] = std::max(s.max_abs_torque_nm[j], std::abs(x));
  }
  s.xi_estimate = ctl.numbers("xi_hat").back();
  for (int i = 0; i < 3; ++i) s.p_hat_final[i] = ctl.numbers("p" + std::to_string(i + 1) + "_hat").back();
  if (ctl.has("overrun"))
    for (double x : ctl.numbers("overrun")) s.overruns += x > 0.5 ? 1 : 0;
  if (ctl.has("compute_us"))
    for (double x : ctl.numbers("compute_us")) s.max_cycle_compute_us = std::max(s.max_cycle_compute_us, x);

  if (profile && profile->rows() > 0) {
    const auto& x = profile->numbers("x_m");
    const auto& h0 = profile->numbers("initial_height_m");
    const auto& h1 = profile->numbers("final_height_m");
    const auto& target = profile->numbers("target_height_m");
    const auto& worked = profile->numbers("worked");
    const double width = profile->has("width_m") ? profile->numbers("width_m").front() : 0.0;
    std::vector<double> dev;
    for (std::size_t i = 0; i < x.size(); ++i) {
      const double dx = i + 1 < x.size() ? x[i + 1] - x[i] : (i > 0 ? x[i] - x[i - 1] : 0.0);
      s.removed_volume_m3 += (h0[i] - h1[i]) * dx * width;
      if (worked[i] > 0.5) {
        dev.push_back(h1[i] - target[i]);
        s.profile_max_deviation_m = std::max(s.profile_max_deviation_m, std::abs(h1[i] - target[i]));
      }
    }
    s.profile_rms_deviation_m = rms(dev);
  }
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
  o << "  \"bounces\": " << bounces << ",\n";
  o << "  \"force_rms_error_n\": " << num(force_rms_error_n) << ",\n";
  o << "  \"force_mean_n\": " << num(force_mean_n) << ",\n";
  o << "  \"force_std_n\": " << num(force_std_n) << ",\n";
  o << "  \"tangential_rms_error_m\": " << num(tangential_rms_error_m) << ",\n";
  o << "  \"normal_rms_error_m\": " << num(normal_rms_error_m) << ",\n";
  o << "  \"max_abs_torque_nm\": [" << num(max_abs_torque_nm[0]) << ", " << num(max_abs_torque_nm[1]) << "],\n";
  o << "  \"torque_limit_nm\": [" << num(torque_limit_nm[0]) << ", " << num(torque_limit_nm[1]) << "],\n";
  o << "  \"xi_estimate\": " << num(xi_estimate) << ",\n";
  o << "  \"p_hat_final\": [" << num(p_hat_final[0]) << ", " << num(p_hat_final[1]) << ", " << num(p_hat_final[2]) << "],\n";
  o << "  \"removed_volume_m3\": " << num(removed_volume_m3) << ",\n";
  o << "  \"profile_max_deviation_m\": " << num(profile_max_deviation_m) << ",\n";
  o << "  \"profile_rms_deviation_m\": " << num(profile_rms_deviation_m) << ",\n";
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
