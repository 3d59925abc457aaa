#include "plant/ground_truth.hpp"

#include <cstdio>

#include "plant/plant_error.hpp"

namespace hil::plant {

const char* TruthCsvWriter::header() noexcept {
  return "t_s,q1_rad,q2_rad,qd1_rad_s,qd2_rad_s,tau1_command_nm,tau2_command_nm,tau1_nm,tau2_nm,"
         "tool_x_m,tool_y_m,tool_vx_m_s,tool_vy_m_s,contact_normal_force_n,contact_normal_force_now_n,"
         "contact_tangential_force_n,process_normal_force_n,process_tangential_force_n,penetration_m,"
         "max_penetration_m,surface_penetration_m,tool_deflection_m,in_contact,contact_phase,contact_episodes,"
         "impact_speed_m_s,depth_of_cut_m,removed_volume_m3,sensor_fx_n,sensor_fy_n,sensor_fz_n,sensor_tx_nm,"
         "sensor_ty_nm,sensor_tz_nm,sensor_overload";
}

std::string TruthCsvWriter::format(const TruthSample& s) {
  char buf[1024];
  std::snprintf(buf, sizeof buf,
                "%.6f,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,"
                "%.9g,%.9g,%.9g,%d,%d,%llu,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%d",
                s.t_s, s.q_rad[0], s.q_rad[1], s.qd_rad_s[0], s.qd_rad_s[1], s.tau_command_nm[0],
                s.tau_command_nm[1], s.tau_applied_nm[0], s.tau_applied_nm[1], s.tool_x_m, s.tool_y_m,
                s.tool_vx_m_s, s.tool_vy_m_s, s.contact_normal_force_n, s.contact_normal_force_now_n,
                s.contact_tangential_force_n, s.process_normal_force_n, s.process_tangential_force_n,
                s.penetration_m, s.max_penetration_m, s.surface_penetration_m, s.tool_deflection_m,
                s.in_contact ? 1 : 0, s.contact_phase, static_cast<unsigned long long>(s.contact_episodes),
                s.impact_speed_m_s, s.depth_of_cut_m, s.removed_volume_m3, s.sensor_wrench[0], s.sensor_wrench[1],
                s.sensor_wrench[2], s.sensor_wrench[3], s.sensor_wrench[4], s.sensor_wrench[5],
                s.sensor_overload ? 1 : 0);
  return buf;
}

TruthCsvWriter::TruthCsvWriter(const std::string& path, int decimation) : out_(path), decimation_(decimation) {
  if (!out_) throw PlantError("cannot write the ground-truth CSV " + path);
  if (decimation < 1) throw PlantError("truth CSV decimation must be >= 1 (got " + std::to_string(decimation) + ")");
  out_ << header() << '\n';
}

void TruthCsvWriter::record(const TruthSample& s) noexcept {
  if (n_++ % static_cast<std::uint64_t>(decimation_) != 0) return;
  try {
    out_ << format(s) << '\n';
  } catch (...) {
  }
}

void TruthCsvWriter::flush() noexcept {
  try {
    out_.flush();
  } catch (...) {
  }
}

}  // namespace hil::plant
