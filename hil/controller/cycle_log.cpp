#include "hil/controller/cycle_log.hpp"

#include <cerrno>
#include <cstring>
#include <stdexcept>

#include "drivers/rt/csv_row.hpp"

namespace hil::controller {

const char* CycleLog::header() noexcept {
  return "k,t_s,phase,segment,q1_rad,q2_rad,dq1_rad_s,dq2_rad_s,qd1_rad,qd2_rad,dqd1_rad_s,dqd2_rad_s,"
         "x_m,y_m,xd_m,yd_m,e_t_m,e_n_m,f_n_n,f_t_n,fx_n,fy_n,p1_hat,p2_hat,p3_hat,xi_hat,tau1_nm,"
         "tau2_nm,compute_us,cycle_us,overrun,wall_s\n";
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
  std::string line(row.view());
  line += '\n';
  return line;
}

CycleLog::CycleLog(const std::string& path) : path_(path) {
  if (path.empty()) return;
  file_ = std::fopen(path.c_str(), "w");
  if (!file_) throw std::runtime_error("cannot write cycle log " + path + ": " + std::strerror(errno));
  std::setvbuf(file_, nullptr, _IOFBF, 1 << 16);
  if (std::fputs(header(), file_) == EOF) write_error_ = true;
  writer_ = std::make_unique<rt::BackgroundWriter<CycleRecord>>(
      kQueueRows,
      [this](const CycleRecord& r) {
        if (std::fputs(format(r).c_str(), file_) == EOF) write_error_ = true;
      },
      [this] {
        if (std::fflush(file_) != 0) write_error_ = true;
      });
}

CycleLog::~CycleLog() {
  try {
    close();
  } catch (...) {
    // close() is called explicitly where the error can be reported.
  }
}

void CycleLog::write(const CycleRecord& r) noexcept {
  if (!writer_) return;
  ++rows_;
  writer_->push(r);
}

void CycleLog::close() {
  if (!file_) return;
  writer_->finish();
  const std::uint64_t lost = writer_->dropped();
  if (std::fclose(file_) != 0) write_error_ = true;
  file_ = nullptr;
  if (lost > 0)
    throw std::runtime_error("cycle log " + path_ + ": " + std::to_string(lost) + " of " + std::to_string(rows_) +
                             " rows lost (the writer fell " + std::to_string(kQueueRows) +
                             " rows behind: is the log on slow or network storage?)");
  if (write_error_) throw std::runtime_error("cycle log " + path_ + ": write failed (" + std::strerror(errno) + ")");
}

}  // namespace hil::controller
