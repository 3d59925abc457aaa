// The controller's per-cycle CSV log (one row per control cycle k).
// Columns (SI units, named with their unit):
//   k (task cycle), t_s (simulation clock: (SYNC number − 1)·T, the plant's
//   time of the sample), phase, segment, q1_rad, q2_rad, dq1_rad_s, dq2_rad_s,
//   qd1_rad, qd2_rad, dqd1_rad_s, dqd2_rad_s, x_m, y_m, xd_m, yd_m,
//   e_t_m (tangential position error), e_n_m (normal position error, + into
//   the surface), f_n_n, f_t_n (contact force normal/tangential, from the
//   F/T sensor), fx_n, fy_n (world frame), p1_hat, p2_hat, p3_hat, xi_hat,
//   tau1_nm, tau2_nm (commanded), compute_us (law + supervisor time),
//   cycle_us (SYNC to RPDO written), overrun (1 when the realtime deadline
//   was missed), wall_s (since the first SYNC)
// The cycle only queues the record (hil::rt::BackgroundWriter, no I/O, no
// formatting); a writer thread formats and writes it, so a slow file system
// never stretches a cycle. Rows that do not fit the queue are counted and
// close() reports them: a log is complete or the run says it is not.
#pragma once

#include <cstdint>
#include <cstdio>
#include <memory>
#include <string>

#include "drivers/rt/csv_file_writer.hpp"

namespace hil::controller {

struct CycleRecord {
  long k = 0;
  double t_s = 0.0;
  const char* phase = "";
  const char* segment = "";
  double q[2]{}, dq[2]{}, qd[2]{}, dqd[2]{};
  double x[2]{}, xd[2]{};
  double e_t_m = 0.0, e_n_m = 0.0;
  double f_n_n = 0.0, f_t_n = 0.0, f_world_n[2]{};
  double p_hat[3]{};
  double xi_hat = 0.0;
  double tau_nm[2]{};
  double compute_us = 0.0, cycle_us = 0.0;
  int overrun = 0;
  double wall_s = 0.0;
};

class CycleLog {
 public:
  /// Rows the queue holds while the writer is held up (at 4 ms, 65 s).
  static constexpr std::size_t kQueueRows = 1 << 14;

  /// Opens `path` (empty: no log). Throws std::runtime_error naming the path.
  explicit CycleLog(const std::string& path);
  ~CycleLog();
  CycleLog(const CycleLog&) = delete;
  CycleLog& operator=(const CycleLog&) = delete;
  /// Queues one row. Cycle-safe: no allocation, no I/O, never blocks.
  void write(const CycleRecord& r) noexcept;
  /// Writes what is queued and closes the file. Throws std::runtime_error
  /// naming the path if a row was lost (queue full) or a write failed.
  /// Idempotent.
  void close();

  /// One CSV row (without its newline) for r, as written.
  static std::string format(const CycleRecord& r);
  /// The column names (without a newline).
  static const char* header() noexcept;

 private:
  std::unique_ptr<rt::CsvFileWriter<CycleRecord>> file_;  // null: no log
};

}  // namespace hil::controller
