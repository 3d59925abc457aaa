#include "plant/drive_physics.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "plant/plant_error.hpp"

namespace hil::plant {
namespace {
constexpr double kTwoPi = 6.283185307179586476925;
}

void DriveParams::validate(const char* what) const {
  const std::string w(what);
  if (!(torque_limit_nm > 0.0 && std::isfinite(torque_limit_nm)))
    throw PlantConfigError(w + " torque limit must be > 0 N·m (got " + std::to_string(torque_limit_nm) + ")");
  if (!(torque_time_constant_s >= 0.0 && std::isfinite(torque_time_constant_s)))
    throw PlantConfigError(w + " torque_time_constant_s must be >= 0 (got " + std::to_string(torque_time_constant_s) + ")");
  if (!(counts_per_rev >= 1.0 && std::isfinite(counts_per_rev)))
    throw PlantConfigError(w + " counts_per_rev must be >= 1 (got " + std::to_string(counts_per_rev) + ")");
  if (!(velocity_filter_time_constant_s >= 0.0 && std::isfinite(velocity_filter_time_constant_s)))
    throw PlantConfigError(w + " velocity_filter_time_constant_s must be >= 0");
}

DrivePhysics::DrivePhysics(const DriveParams& params) : params_(params) { params_.validate("devices:"); }

void DrivePhysics::command(double tau) noexcept {
  if (!std::isfinite(tau)) tau = 0.0;
  const double lim = params_.torque_limit_nm;
  saturated_ = std::abs(tau) > lim;
  command_ = std::clamp(tau, -lim, lim);
}

double DrivePhysics::step(double h) noexcept {
  const double T = params_.torque_time_constant_s;
  const double a = T > 0.0 ? 1.0 - std::exp(-h / T) : 1.0;
  applied_ += a * (command_ - applied_);
  return applied_;
}

std::int64_t DrivePhysics::counts_of(double q) const noexcept {
  return static_cast<std::int64_t>(std::floor(q * params_.counts_per_rev / kTwoPi));
}

void DrivePhysics::prime(double q) noexcept {
  last_counts_ = counts_of(q);
  velocity_ = 0.0;
  primed_ = true;
}

DriveSample DrivePhysics::sample(double q, double period) noexcept {
  DriveSample s;
  s.position_counts = counts_of(q);
  if (!primed_) prime(q);
  const double raw = period > 0.0 ? static_cast<double>(s.position_counts - last_counts_) / period : 0.0;
  const double Tv = params_.velocity_filter_time_constant_s;
  const double a = Tv > 0.0 ? 1.0 - std::exp(-period / Tv) : 1.0;
  velocity_ += a * (raw - velocity_);
  last_counts_ = s.position_counts;
  s.velocity_counts_per_s = velocity_;
  const double rad_per_count = kTwoPi / params_.counts_per_rev;
  s.position_rad = static_cast<double>(s.position_counts) * rad_per_count;
  s.velocity_rad_s = velocity_ * rad_per_count;
  s.torque_actual_nm = applied_;
  s.torque_saturated = saturated_;
  return s;
}

}  // namespace hil::plant
