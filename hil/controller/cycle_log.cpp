#include "hil/controller/cycle_log.hpp"

#include <stdexcept>

#include "drivers/rt/csv_row.hpp"

namespace hil::controller {

std::string CycleLogLayout::header() const {
  std::string h = "k,t_s,phase,segment";
  for (std::size_t j = 1; j <= joints; ++j) h += ",q" + std::to_string(j) + "_rad";
  for (std::size_t j = 1; j <= joints; ++j) h += ",dq" + std::to_string(j) + "_rad_s";
  for (const auto& s : signals) h += std::string(",") + s.name;
  for (std::size_t j = 1; j <= joints; ++j) h += ",tau" + std::to_string(j) + "_nm";
  return h + ",compute_us,cycle_us,overrun,wall_s";
}

std::string CycleLogLayout::format(const CycleRecord& r) const {
  rt::CsvRow row;
  row.i(r.k).f(r.t_s, 6).s(r.phase).s(r.segment);
  for (std::size_t j = 0; j < joints; ++j) row.g(r.q_rad[j], 9);
  for (std::size_t j = 0; j < joints; ++j) row.g(r.qdot_rad_s[j], 9);
  for (std::size_t i = 0; i < signals.size(); ++i) row.g(r.signals[i], signals[i].digits);
  for (std::size_t j = 0; j < joints; ++j) row.g(r.torque_nm[j], 6);
  row.f(r.compute_us, 3).f(r.cycle_us, 3).i(r.overrun).f(r.wall_s, 6);
  return std::string(row.view());
}

CycleLog::CycleLog(const std::string& path, CycleLogLayout layout) : layout_(std::move(layout)) {
  if (path.empty()) return;
  try {
    file_ = std::make_unique<rt::CsvFileWriter<CycleRecord>>(
        path, layout_.header(), [this](const CycleRecord& r) { return layout_.format(r); }, kQueueRows);
  } catch (const std::runtime_error& e) {
    throw std::runtime_error(std::string("cycle log: ") + e.what());
  }
}

CycleLog::~CycleLog() = default;

void CycleLog::write(const CycleRecord& r) noexcept {
  if (file_) file_->write(r);
}

void CycleLog::close() {
  if (!file_) return;
  try {
    file_->close();
  } catch (const std::runtime_error& e) {
    throw std::runtime_error(std::string("cycle log ") + e.what());
  }
}

}  // namespace hil::controller
