// Ground truth of the cell, one row per truth period (plant.truth_period_s),
// for metrics and plots (hil/lib/metrics.cpp reads the column names below).
// Forces are those on the tool; "normal" is along the workpiece's outward
// normal n (positive = pushing the tool away), "tangential" along the feed t.
// Peak-sensitive columns summarise the row's window (all internal steps since
// the previous row) so that sub-millisecond impacts are never lost.
#pragma once

#include <array>
#include <cstdint>
#include <cstdio>
#include <memory>
#include <string>

#include "drivers/cell/device_list.hpp"
#include "drivers/rt/csv_file_writer.hpp"

namespace hil::plant {

/// Most joints a truth row holds.
inline constexpr std::size_t kMaxTruthJoints = hil::cell::kMaxDrives;

struct TruthSample {
  double t_s = 0.0;
  std::size_t joints = 0;  ///< entries [0, joints) of the joint arrays are valid
  std::array<double, kMaxTruthJoints> q_rad{};
  std::array<double, kMaxTruthJoints> qd_rad_s{};
  std::array<double, kMaxTruthJoints> tau_command_nm{};  ///< latched command (after saturation)
  std::array<double, kMaxTruthJoints> tau_applied_nm{};  ///< after the drive's lag
  double tool_x_m = 0.0, tool_y_m = 0.0;
  double tool_vx_m_s = 0.0, tool_vy_m_s = 0.0;
  double contact_normal_force_n = 0.0;      ///< largest over the window
  double contact_normal_force_now_n = 0.0;  ///< at the row's instant
  double contact_tangential_force_n = 0.0;  ///< at the row's instant (friction)
  double process_normal_force_n = 0.0;      ///< at the row's instant
  double process_tangential_force_n = 0.0;
  double penetration_m = 0.0;          ///< geometric overlap tool/true surface (< 0: gap)
  double max_penetration_m = 0.0;      ///< largest over the window
  double surface_penetration_m = 0.0;  ///< workpiece share, f_n / k_workpiece
  double tool_deflection_m = 0.0;      ///< tool share, f_n / k_tool
  bool in_contact = false;             ///< contact force > 0 at any step of the window
  int contact_phase = 0;               ///< ContactPhase at the row's instant (0 free, 1 loading, 2 unloading, 3 settled)
  std::uint64_t contact_episodes = 0;  ///< touch-downs so far
  double impact_speed_m_s = 0.0;       ///< normal speed at the last touch-down
  double depth_of_cut_m = 0.0;
  double removed_volume_m3 = 0.0;
  std::array<double, 6> sensor_wrench{};  ///< latest F/T output (S frame)
  bool sensor_overload = false;
  /// The F/T outputs' force along n [N]: the largest output of the window
  /// (every 0.5 ms output counts, so the sensor-visible peak is exact at any
  /// truth period); the latest output where the window had none.
  double sensor_normal_force_n = 0.0;
  bool has_lift = false;                 ///< the robot has a balancer (RobotModel::has_external_lift)
  double lift_x_n = 0.0, lift_y_n = 0.0; ///< its force on the tool [N] (W), last step
};

/// Receives the truth rows (Cell calls it once per truth period; cyclic,
/// must not throw).
class TruthSink {
 public:
  virtual ~TruthSink() = default;
  virtual void record(const TruthSample& s) noexcept = 0;
};

/// Writes every `decimation`-th row to a CSV file with a header. record()
/// only queues the row (hil::rt::BackgroundWriter); a writer thread formats
/// and writes it, so a slow file system never delays the physics or the
/// devices' replies. close() reports rows lost to a full queue or a failed
/// write.
class TruthCsvWriter final : public TruthSink {
 public:
  /// Rows the queue holds while the writer is held up (at 1 ms rows, 32 s).
  static constexpr std::size_t kQueueRows = 1 << 15;

  /// Opens `path` for rows of a robot with `joints` joints (and the two
  /// last columns lift_x_n, lift_y_n if `lift`: a robot with a balancer).
  /// Throws PlantError if the file cannot be opened or decimation < 1.
  TruthCsvWriter(const std::string& path, std::size_t joints, int decimation = 1, bool lift = false);
  ~TruthCsvWriter() override = default;
  TruthCsvWriter(const TruthCsvWriter&) = delete;
  TruthCsvWriter& operator=(const TruthCsvWriter&) = delete;
  void record(const TruthSample& s) noexcept override;
  /// Writes what is queued and closes the file; throws PlantError naming the
  /// path if a row was lost or a write failed. Idempotent.
  void close();
  /// The column names for `joints` joints (no newline); `lift` appends
  /// lift_x_n,lift_y_n.
  static std::string header(std::size_t joints, bool lift = false);
  /// One CSV line (no newline) for s (its first `joints` joints; the lift
  /// columns last if `lift`).
  static std::string format(const TruthSample& s, std::size_t joints, bool lift = false);

 private:
  int decimation_;
  std::uint64_t n_ = 0;  // rows offered (the physics' thread)
  std::unique_ptr<rt::CsvFileWriter<TruthSample>> file_;
};

}  // namespace hil::plant
