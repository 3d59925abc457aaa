// The wrist force/torque sensor's physics, without the CAN protocol:
//   - input each internal step: the wrench of the environment on the tool
//     (contact + process), expressed in the sensor frame S, torque about
//     the sensor origin;
//   - analogue front end: the mean of the input over each sample period
//     (0.5 ms by default; an integrating converter, so short impacts are
//     not aliased away);
//   - raw sample = mean + offset + noise (N(0, σ²) per axis from a seeded
//     mt19937_64 through Box–Muller: deterministic for a seed);
//   - overload flag: any |raw force| > range_n or |raw torque| > range_nm;
//   - DSP low-pass: 2nd-order Butterworth per axis at cutoff_hz (bilinear
//     transform, pre-warped), run at the sample rate; 0 Hz = no filter.
#pragma once

#include <array>
#include <cstdint>
#include <random>

namespace hil::plant {

struct FtSensorParams {
  double sample_period_s = 0.0005;
  double cutoff_hz = 300.0;
  double noise_n = 0.05;    ///< σ per force axis [N]
  double noise_nm = 0.002;  ///< σ per torque axis [N·m]
  std::array<double, 3> offset_n{0.0, 0.0, 0.0};
  std::array<double, 3> offset_nm{0.0, 0.0, 0.0};
  double range_n = 660.0;   ///< per force axis
  double range_nm = 60.0;   ///< per torque axis
  std::uint64_t seed = 1;
  /// Throws PlantConfigError naming the bad value.
  void validate() const;
};

/// One output sample: wrench on the tool in S (fx fy fz [N], tx ty tz [N·m]).
struct FtSample {
  std::array<double, 6> wrench{};
  bool overload = false;
  std::uint64_t index = 0;  ///< sample number since start
};

class FtSensorPhysics {
 public:
  explicit FtSensorPhysics(const FtSensorParams& params);

  /// Adds the wrench w (S frame) held for dt_s [s]. Cycle-safe.
  void accumulate(const std::array<double, 6>& w, double dt_s) noexcept;
  /// Closes the current sample window: produces the next output sample.
  /// Cycle-safe.
  const FtSample& take_sample() noexcept;
  /// The latest output sample.
  const FtSample& latest() const noexcept { return out_; }
  const FtSensorParams& params() const noexcept { return params_; }

 private:
  double gaussian() noexcept;

  FtSensorParams params_;
  std::mt19937_64 rng_;
  std::array<double, 6> sum_{};
  double window_s_ = 0.0;
  // biquad
  double b0_ = 1, b1_ = 0, b2_ = 0, a1_ = 0, a2_ = 0;
  std::array<double, 6> x1_{}, x2_{}, y1_{}, y2_{};
  bool have_spare_ = false;
  double spare_ = 0.0;
  FtSample out_;
};

}  // namespace hil::plant
