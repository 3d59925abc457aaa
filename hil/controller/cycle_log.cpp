#include "hil/controller/cycle_log.hpp"

#include <cerrno>
#include <cstring>
#include <stdexcept>

namespace hil::controller {

CycleLog::CycleLog(const std::string& path) {
  if (path.empty()) return;
  file_ = std::fopen(path.c_str(), "w");
  if (!file_) throw std::runtime_error("cannot write cycle log " + path + ": " + std::strerror(errno));
  std::setvbuf(file_, nullptr, _IOFBF, 1 << 20);
  std::fputs(
      "k,t_s,phase,segment,q1_rad,q2_rad,dq1_rad_s,dq2_rad_s,qd1_rad,qd2_rad,dqd1_rad_s,dqd2_rad_s,"
      "x_m,y_m,xd_m,yd_m,e_t_m,e_n_m,f_n_n,f_t_n,fx_n,fy_n,p1_hat,p2_hat,p3_hat,xi_hat,tau1_nm,"
      "tau2_nm,compute_us,cycle_us,overrun,wall_s\n",
      file_);
}

CycleLog::~CycleLog() {
  if (file_) std::fclose(file_);
}

void CycleLog::write(const CycleRecord& r) {
  if (!file_) return;
  std::fprintf(file_,
               "%ld,%.6f,%s,%s,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,"
               "%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.3f,%.3f,%d,%.6f\n",
               r.k, r.t_s, r.phase, r.segment, r.q[0], r.q[1], r.dq[0], r.dq[1], r.qd[0], r.qd[1],
               r.dqd[0], r.dqd[1], r.x[0], r.x[1], r.xd[0], r.xd[1], r.e_t_m, r.e_n_m, r.f_n_n,
               r.f_t_n, r.f_world_n[0], r.f_world_n[1], r.p_hat[0], r.p_hat[1], r.p_hat[2],
               r.xi_hat, r.tau_nm[0], r.tau_nm[1], r.compute_us, r.cycle_us, r.overrun, r.wall_s);
  if (++rows_ % 256 == 0) std::fflush(file_);
}

void CycleLog::flush() {
  if (file_) std::fflush(file_);
}

}  // namespace hil::controller
