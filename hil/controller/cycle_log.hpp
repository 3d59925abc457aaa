// The controller's per-cycle CSV log (one row per control cycle k).
// Columns (SI units, named with their unit):
//   k (task cycle), t_s (simulation clock: (SYNC number − 1)·T, the plant's
//   time of the sample), phase, segment, q1_rad..qN_rad, dq1_rad_s..dqN_rad_s
//   (N = the cell's drives), the law's signals (control::CellLaw::signals(),
//   e.g. Pagilla's qd1_rad .. xi_hat), tau1_nm..tauN_nm (commanded),
//   compute_us (the law alone: CellLaw::step, or hold in the tare), cycle_us
//   (SYNC sent to RPDO written), overrun (1 when
//   the realtime deadline was missed or feedback was late), wall_s (since
//   the first SYNC of the task).
// The cycle only queues the record (hil::rt::BackgroundWriter, no I/O, no
// formatting); a writer thread formats and writes it, so a slow file system
// never stretches a cycle. Rows that do not fit the queue are counted and
// close() reports them: a log is complete or the run says it is not.
#pragma once

#include <cstdint>
#include <cstdio>
#include <memory>
#include <string>

#include <array>
#include <span>
#include <vector>

#include "control/cell_law.hpp"
#include "drivers/rt/csv_file_writer.hpp"

namespace hil::controller {

struct CycleRecord {
  long k = 0;
  double t_s = 0.0;
  const char* phase = "";
  const char* segment = "";
  std::size_t joints = 0;  ///< entries [0, joints) of the joint arrays are valid
  std::array<double, hil::control::kMaxJoints> q_rad{}, qdot_rad_s{}, torque_nm{};
  std::size_t signal_count = 0;  ///< entries [0, signal_count) of signals are valid
  std::array<double, hil::control::kMaxLawSignals> signals{};
  double compute_us = 0.0, cycle_us = 0.0;
  int overrun = 0;
  double wall_s = 0.0;
};

/// The columns of a cell's log: N joints and the law's signals.
struct CycleLogLayout {
  std::size_t joints = 0;
  std::vector<hil::control::LawSignal> signals;
  /// The column names, comma-separated (without a newline).
  std::string header() const;
  /// One CSV row (without its newline) for r, as written.
  std::string format(const CycleRecord& r) const;
};

class CycleLog {
 public:
  /// Rows the queue holds while the writer is held up (at 4 ms, 65 s).
  static constexpr std::size_t kQueueRows = 1 << 14;

  /// Opens `path` (empty: no log) for rows of `layout`. Throws
  /// std::runtime_error naming the path.
  CycleLog(const std::string& path, CycleLogLayout layout);
  ~CycleLog();
  CycleLog(const CycleLog&) = delete;
  CycleLog& operator=(const CycleLog&) = delete;
  /// Queues one row. Cycle-safe: no allocation, no I/O, never blocks.
  void write(const CycleRecord& r) noexcept;
  /// Writes what is queued and closes the file. Throws std::runtime_error
  /// naming the path if a row was lost (queue full) or a write failed.
  /// Idempotent.
  void close();

  const CycleLogLayout& layout() const noexcept { return layout_; }

 private:
  CycleLogLayout layout_;
  std::unique_ptr<rt::CsvFileWriter<CycleRecord>> file_;  // null: no log
};

}  // namespace hil::controller
