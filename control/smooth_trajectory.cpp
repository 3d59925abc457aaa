#include "control/smooth_trajectory.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "control/control_error.hpp"

namespace hil::control {
namespace {

std::string num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

void require(bool ok, const std::string& what) {
  if (!ok) throw ConfigError("SmoothTrajectory: " + what);
}

/// Σ(τ) = ∫₀^τ σ.
double smooth_step_integral(double t) noexcept {
  const double t2 = t * t, t6 = t2 * t2 * t2;
  return t6 * (21.0 + t * (-60.0 + t * (67.5 + t * (-35.0 + 7.0 * t))));
}

}  // namespace

void smooth_step_9(double tau, double out[5]) noexcept {
  const double t = std::clamp(tau, 0.0, 1.0), t2 = t * t, t3 = t2 * t, t4 = t2 * t2;
  out[0] = t4 * t * (126.0 + t * (-420.0 + t * (540.0 + t * (-315.0 + 70.0 * t))));
  out[1] = t4 * (630.0 + t * (-2520.0 + t * (3780.0 + t * (-2520.0 + 630.0 * t))));
  out[2] = t3 * (2520.0 + t * (-12600.0 + t * (22680.0 + t * (-17640.0 + 5040.0 * t))));
  out[3] = t2 * (7560.0 + t * (-50400.0 + t * (113400.0 + t * (-105840.0 + 35280.0 * t))));
  out[4] = t * (15120.0 + t * (-151200.0 + t * (453600.0 + t * (-529200.0 + 211680.0 * t))));
}

SmoothTrajectory::SmoothTrajectory(const Vector2& p_a, const Vector2& p_b, double v_c, double t_a)
    : a_(p_a), b_(p_b) {
  require(p_a.allFinite() && p_b.allFinite(), "p_a_m and p_b_m must be finite");
  L_ = (p_b - p_a).norm();
  require(L_ > 1e-9, "p_a_m and p_b_m must differ");
  require(std::isfinite(v_c) && v_c > 0.0, "cruise_speed_m_s = " + num(v_c) + " m/s must be > 0");
  require(std::isfinite(t_a) && t_a > 0.0, "ramp_s = " + num(t_a) + " s must be > 0");
  require(L_ >= v_c * t_a * (1.0 - 1e-12), "the ramps do not fit: length " + num(L_) + " m < cruise_speed_m_s * ramp_s = " +
                                               num(v_c * t_a) + " m (shorten the ramp or slow down)");
  u_ = (p_b - p_a) / L_;
  v_ = v_c;
  t_a_ = t_a;
  T_ = std::max(L_ / v_c + t_a, 2.0 * t_a);
}

SmoothTrajectory SmoothTrajectory::rest_to_rest(const Vector2& p_a, const Vector2& p_b, double duration_s) {
  require(std::isfinite(duration_s) && duration_s > 0.0, "duration_s = " + num(duration_s) + " s must be > 0");
  const double t_a = 0.5 * duration_s;
  return SmoothTrajectory(p_a, p_b, (p_b - p_a).norm() / t_a, t_a);
}

SmoothSample SmoothTrajectory::sample(double t_s) const noexcept {
  double s[5] = {0.0, 0.0, 0.0, 0.0, 0.0};  // s, ṡ, s̈, s⁽³⁾, s⁽⁴⁾
  double d[5];
  if (!(t_s > 0.0)) {
    s[0] = 0.0;
  } else if (t_s >= T_) {
    s[0] = L_;
  } else if (t_s < t_a_ || t_s > T_ - t_a_) {
    const bool up = t_s < t_a_ && t_s <= 0.5 * T_;
    const double tau = up ? t_s / t_a_ : (T_ - t_s) / t_a_, sign = up ? 1.0 : -1.0;
    smooth_step_9(tau, d);
    s[0] = up ? v_ * t_a_ * smooth_step_integral(tau) : L_ - v_ * t_a_ * smooth_step_integral(tau);
    s[1] = v_ * d[0];
    s[2] = sign * v_ * d[1] / t_a_;
    s[3] = v_ * d[2] / (t_a_ * t_a_);
    s[4] = sign * v_ * d[3] / (t_a_ * t_a_ * t_a_);
  } else {
    s[0] = v_ * (t_s - 0.5 * t_a_);
    s[1] = v_;
  }
  return {a_ + s[0] * u_, s[1] * u_, s[2] * u_, s[3] * u_, s[4] * u_};
}

}  // namespace hil::control
