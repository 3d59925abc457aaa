#include "plant/ground_truth.hpp"

#include <cstdio>

#include "drivers/rt/csv_row.hpp"
#include "plant/plant_error.hpp"

namespace hil::plant {

std::string TruthCsvWriter::header(std::size_t joints, bool lift) {
  std::string h = "t_s";
  auto per_joint = [&](const char* prefix, const char* suffix) {
    for (std::size_t j = 1; j <= joints; ++j) h += std::string(",") + prefix + std::to_string(j) + suffix;
  };
  per_joint("q", "_rad");
  per_joint("qd", "_rad_s");
  per_joint("tau", "_command_nm");
  per_joint("tau", "_nm");
  return h +
         ",tool_x_m,tool_y_m,tool_vx_m_s,tool_vy_m_s,contact_normal_force_n,contact_normal_force_now_n,"
         "contact_tangential_force_n,process_normal_force_n,process_tangential_force_n,penetration_m,"
         "max_penetration_m,surface_penetration_m,tool_deflection_m,in_contact,contact_phase,contact_episodes,"
         "impact_speed_m_s,depth_of_cut_m,removed_volume_m3,sensor_fx_n,sensor_fy_n,sensor_fz_n,sensor_tx_nm,"
         "sensor_ty_nm,sensor_tz_nm,sensor_overload,sensor_normal_force_n" + (lift ? ",lift_x_n,lift_y_n" : "");
}

std::string TruthCsvWriter::format(const TruthSample& s, std::size_t joints, bool lift) {
  rt::CsvRow row;
  row.f(s.t_s, 6);
  for (const auto* a : {&s.q_rad, &s.qd_rad_s, &s.tau_command_nm, &s.tau_applied_nm})
    for (std::size_t j = 0; j < joints; ++j) row.g((*a)[j], 9);
  for (const double v : {s.tool_x_m, s.tool_y_m, s.tool_vx_m_s, s.tool_vy_m_s, s.contact_normal_force_n,
                         s.contact_normal_force_now_n, s.contact_tangential_force_n, s.process_normal_force_n,
                         s.process_tangential_force_n, s.penetration_m, s.max_penetration_m, s.surface_penetration_m,
                         s.tool_deflection_m})
    row.g(v, 9);
  row.i(s.in_contact ? 1 : 0).i(s.contact_phase).i(static_cast<long long>(s.contact_episodes));
  for (const double v : {s.impact_speed_m_s, s.depth_of_cut_m, s.removed_volume_m3, s.sensor_wrench[0],
                         s.sensor_wrench[1], s.sensor_wrench[2], s.sensor_wrench[3], s.sensor_wrench[4],
                         s.sensor_wrench[5]})
    row.g(v, 9);
  row.i(s.sensor_overload ? 1 : 0).g(s.sensor_normal_force_n, 9);
  if (lift) row.g(s.lift_x_n, 9).g(s.lift_y_n, 9);
  return std::string(row.view());
}

TruthCsvWriter::TruthCsvWriter(const std::string& path, std::size_t joints, int decimation, bool lift)
    : decimation_(decimation) {
  if (joints > kMaxTruthJoints)
    throw PlantError("truth CSV: " + std::to_string(joints) + " joints, more than " + std::to_string(kMaxTruthJoints));
  if (decimation < 1) throw PlantError("truth CSV decimation must be >= 1 (got " + std::to_string(decimation) + ")");
  try {
    file_ = std::make_unique<rt::CsvFileWriter<TruthSample>>(path, header(joints, lift), [joints, lift](const TruthSample& s) { return format(s, joints, lift); }, kQueueRows);
  } catch (const std::runtime_error& e) {
    throw PlantError(std::string("ground-truth CSV: ") + e.what());
  }
}

void TruthCsvWriter::record(const TruthSample& s) noexcept {
  if (n_++ % static_cast<std::uint64_t>(decimation_) == 0) file_->write(s);
}

void TruthCsvWriter::close() {
  try {
    file_->close();
  } catch (const std::runtime_error& e) {
    throw PlantError(std::string("ground-truth CSV ") + e.what());
  }
}

}  // namespace hil::plant
