#include "hil/controller/cycle_log.hpp"

#include <stdexcept>

#include "drivers/rt/csv_row.hpp"

namespace hil::controller {

const char* CycleLog::header() noexcept {
  return "k,t_s,phase,segment,q1_rad,q2_rad,dq1_rad_s,dq2_rad_s,qd1_rad,qd2_rad,dqd1_rad_s,dqd2_rad_s,"
         "x_m,y_m,xd_m,yd_m,e_t_m,e_n_m,f_n_n,f_t_n,fx_n,fy_n,p1_hat,p2_hat,p3_hat,xi_hat,tau1_nm,"
         "tau2_nm,compute_us,cycle_us,overrun,wall_s";
}

std::string CycleLog::format(const CycleRecord& r) {
  rt::CsvRow row;
  row.i(r.k).f(r.t_s, 6).s(r.phase).s(r.segment);
  for (const double v : {r.q[0], r.q[1], r.dq[0], r.dq[1], r.qd[0], r.qd[1], r.dqd[0], r.dqd[1], r.x[0], r.x[1],
                         r.xd[0], r.xd[1], r.e_t_m, r.e_n_m})
    row.g(v, 9);
  for (const double v : {r.f_n_n, r.f_t_n, r.f_world_n[0], r.f_world_n[1], r.p_hat[0], r.p_hat[1], r.p_hat[2],
                         r.xi_hat, r.tau_nm[0], r.tau_nm[1]})
    row.g(v, 6);
  row.f(r.compute_us, 3).f(r.cycle_us, 3).i(r.overrun).f(r.wall_s, 6);
  return std::string(row.view());
}

CycleLog::CycleLog(const std::string& path) {
  if (path.empty()) return;
  try {
    file_ = std::make_unique<rt::CsvFileWriter<CycleRecord>>(path, header(), &CycleLog::format, kQueueRows);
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
