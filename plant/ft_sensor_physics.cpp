#include "plant/ft_sensor_physics.hpp"

#include <cmath>
#include <string>

#include "plant/plant_error.hpp"

namespace hil::plant {
namespace {
constexpr double kPi = 3.14159265358979323846;
}

void FtSensorParams::validate() const {
  if (!(sample_period_s > 0.0 && std::isfinite(sample_period_s)))
    throw PlantConfigError("devices.sensor_sample_period_s: must be > 0 (got " + std::to_string(sample_period_s) + ")");
  const double nyquist = 0.5 / sample_period_s;
  if (!(cutoff_hz >= 0.0 && cutoff_hz < nyquist))
    throw PlantConfigError("devices.sensor_cutoff_hz: must be in [0, " + std::to_string(nyquist) +
                           ") Hz for the sample period (got " + std::to_string(cutoff_hz) + ")");
  if (!(noise_n >= 0.0 && noise_nm >= 0.0))
    throw PlantConfigError("devices.sensor_noise_n / sensor_noise_nm: must be >= 0");
  if (!(range_n > 0.0 && range_nm > 0.0))
    throw PlantConfigError("devices.sensor_range_n / sensor_range_nm: must be > 0");
  for (double o : offset_n)
    if (!std::isfinite(o)) throw PlantConfigError("devices.sensor_offset_n: must be finite");
  for (double o : offset_nm)
    if (!std::isfinite(o)) throw PlantConfigError("devices.sensor_offset_nm: must be finite");
}

FtSensorPhysics::FtSensorPhysics(const FtSensorParams& params) : params_(params), rng_(params.seed) {
  params_.validate();
  if (params_.cutoff_hz > 0.0) {
    const double K = std::tan(kPi * params_.cutoff_hz * params_.sample_period_s);
    const double norm = 1.0 / (1.0 + std::sqrt(2.0) * K + K * K);
    b0_ = K * K * norm;
    b1_ = 2.0 * b0_;
    b2_ = b0_;
    a1_ = 2.0 * (K * K - 1.0) * norm;
    a2_ = (1.0 - std::sqrt(2.0) * K + K * K) * norm;
  }
}

double FtSensorPhysics::gaussian() noexcept {
  if (have_spare_) {
    have_spare_ = false;
    return spare_;
  }
  // Box–Muller on 53-bit uniforms: the same numbers on every platform.
  auto uniform = [this] { return (static_cast<double>(rng_() >> 11) + 0.5) * 0x1.0p-53; };
  const double u1 = uniform(), u2 = uniform();
  const double r = std::sqrt(-2.0 * std::log(u1));
  spare_ = r * std::sin(2.0 * kPi * u2);
  have_spare_ = true;
  return r * std::cos(2.0 * kPi * u2);
}

void FtSensorPhysics::accumulate(const std::array<double, 6>& w, double dt) noexcept {
  for (int i = 0; i < 6; ++i) sum_[i] += w[i] * dt;
  window_s_ += dt;
}

const FtSample& FtSensorPhysics::take_sample() noexcept {
  bool overload = false;
  for (int i = 0; i < 6; ++i) {
    const double mean = window_s_ > 0.0 ? sum_[i] / window_s_ : 0.0;
    const double offset = i < 3 ? params_.offset_n[i] : params_.offset_nm[i - 3];
    const double sigma = i < 3 ? params_.noise_n : params_.noise_nm;
    const double raw = mean + offset + sigma * gaussian();
    if (std::abs(raw) > (i < 3 ? params_.range_n : params_.range_nm)) overload = true;
    double y = raw;
    if (params_.cutoff_hz > 0.0) {
      if (out_.index == 0) {  // the filter starts at rest on the first value
        x1_[i] = x2_[i] = y1_[i] = y2_[i] = raw;
      }
      y = b0_ * raw + b1_ * x1_[i] + b2_ * x2_[i] - a1_ * y1_[i] - a2_ * y2_[i];
      x2_[i] = x1_[i];
      x1_[i] = raw;
      y2_[i] = y1_[i];
      y1_[i] = y;
    }
    out_.wrench[i] = y;
    sum_[i] = 0.0;
  }
  window_s_ = 0.0;
  out_.overload = overload;
  ++out_.index;
  return out_;
}

}  // namespace hil::plant
