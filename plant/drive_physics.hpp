// What a direct-drive servo (NSK Megatorque) does to the torque command and
// to the position it reports, without any protocol:
//   τ_applied' = (sat(τ_cmd) − τ_applied) / T_τ        first-order lag,
//       integrated exactly per internal step: α = 1 − exp(−h / T_τ)
//   sat(τ) = clamp(τ, −τ_max, τ_max)                    (245 / 40 N·m)
//   counts = floor(q · N / 2π)                          N = 156,400 counts/rev
//   v_raw  = (counts_k − counts_{k−1}) / T              per control period
//   v      = first-order filter of v_raw, time constant T_v (0: none)
#pragma once

#include <cstdint>

namespace hil::plant {

struct DriveParams {
  double torque_limit_nm = 245.0;
  double torque_time_constant_s = 0.001;   ///< T_τ (0: no lag)
  double counts_per_rev = 156400.0;
  double velocity_filter_time_constant_s = 0.0;  ///< T_v (0: raw difference)
  /// Throws PlantConfigError naming the bad value (`what` prefixes it).
  void validate(const char* what) const;
};

/// The drive's view of its joint at one sampling instant.
struct DriveSample {
  std::int64_t position_counts = 0;
  double velocity_counts_per_s = 0.0;  ///< filtered difference of counts
  double position_rad = 0.0;           ///< counts · 2π / N
  double velocity_rad_s = 0.0;         ///< velocity_counts_per_s · 2π / N
  double torque_actual_nm = 0.0;       ///< applied (lagged, saturated) torque
  bool torque_saturated = false;       ///< the command exceeded the limit
};

class DrivePhysics {
 public:
  explicit DrivePhysics(const DriveParams& params);

  /// Latches a new torque command [N·m] (saturated here). Cycle-safe.
  void command(double tau_nm) noexcept;
  /// Advances the lag by h_s [s]; returns the applied torque [N·m]. Cycle-safe.
  double step(double h_s) noexcept;
  /// Samples the encoder at joint position q_rad; the velocity is the
  /// count difference to the previous sample over period_s (first call:
  /// zero). Cycle-safe.
  DriveSample sample(double q_rad, double period_s) noexcept;
  /// Resets the velocity history to the encoder reading at q_rad (no jump on the first sample).
  void prime(double q_rad) noexcept;

  double applied_torque_nm() const noexcept { return applied_; }
  double commanded_torque_nm() const noexcept { return command_; }
  bool saturated() const noexcept { return saturated_; }
  const DriveParams& params() const noexcept { return params_; }
  std::int64_t counts_of(double q_rad) const noexcept;

 private:
  DriveParams params_;
  double command_ = 0.0;  // after saturation
  bool saturated_ = false;
  double applied_ = 0.0;
  bool primed_ = false;
  std::int64_t last_counts_ = 0;
  double velocity_ = 0.0;
};

}  // namespace hil::plant
