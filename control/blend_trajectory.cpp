#include "control/blend_trajectory.hpp"

#include <cmath>
#include <string>

#include "control/control_error.hpp"

namespace hil::control {

BlendTrajectory::BlendTrajectory(const Vector2& p_a, const Vector2& p_b, double t_f, double t_b)
    : a_(p_a), b_(p_b), u_(1.0, 0.0), L_((p_b - p_a).norm()), t_f_(t_f), t_b_(t_b) {
  if (!(p_a.allFinite() && p_b.allFinite())) throw ConfigError("BlendTrajectory: the end points must be finite");
  if (!(std::isfinite(t_f) && t_f > 0.0))
    throw ConfigError("BlendTrajectory: t_f = " + std::to_string(t_f) + " s must be finite and > 0");
  if (!(std::isfinite(t_b) && t_b > 0.0 && t_b <= 0.5 * t_f))
    throw ConfigError("BlendTrajectory: t_b = " + std::to_string(t_b) + " s must be in (0, t_f/2 = " +
                      std::to_string(0.5 * t_f) + "] s");
  if (L_ > 0.0) u_ = (p_b - p_a) / L_;
  v_ = L_ / (t_f - t_b);
  acc_ = v_ / t_b;
}

BlendSample BlendTrajectory::sample(double t) const noexcept {
  double s = 0.0, sd = 0.0, sdd = 0.0;
  if (!(t > 0.0)) {
    s = 0.0;
  } else if (t >= t_f_) {
    s = L_;
  } else if (t < t_b_) {
    s = 0.5 * acc_ * t * t, sd = acc_ * t, sdd = acc_;
  } else if (t <= t_f_ - t_b_) {
    s = v_ * (t - 0.5 * t_b_), sd = v_;
  } else {
    const double r = t_f_ - t;
    s = L_ - 0.5 * acc_ * r * r, sd = acc_ * r, sdd = -acc_;
  }
  return {a_ + s * u_, sd * u_, sdd * u_};
}

}  // namespace hil::control
