#include "plant/contact_law.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "plant/plant_error.hpp"

namespace hil::plant {

namespace {
// ẋ1 of one implicit step of the 1-DOF contact: m (ẋ1 − ẋ0) = −h k (x0 + θ h ẋ1).
double predicted_rate(double depth, double xdot, double k, double m, double h, double theta = 0.5) noexcept {
  if (!(m > 0.0)) return xdot;
  return (xdot - h * k * std::max(depth, 0.0) / m) / (1.0 + theta * h * h * k / m);
}
}  // namespace

double RestitutionLaw::rebound_speed(double v_in_m_s) const noexcept {
  return v_in_m_s <= threshold_m_s ? 0.0 : coefficient * (v_in_m_s - threshold_m_s);
}

void RestitutionLaw::validate() const {
  if (!(coefficient >= 0.0 && coefficient <= 1.0))
    throw PlantConfigError("workpiece.restitution: must be in [0, 1] (got " + std::to_string(coefficient) + ")");
  if (!(threshold_m_s >= 0.0 && std::isfinite(threshold_m_s)))
    throw PlantConfigError("workpiece.restitution_threshold_m_s: must be >= 0 (got " +
                           std::to_string(threshold_m_s) + ")");
}

void ContactLawParams::validate() const {
  restitution.validate();
  if (!(stiffness_n_per_m > 0.0 && std::isfinite(stiffness_n_per_m)))
    throw PlantConfigError("workpiece.stiffness_n_per_m: must be > 0 (got " + std::to_string(stiffness_n_per_m) + ")");
  if (!(settled_damping_ratio >= 0.0 && std::isfinite(settled_damping_ratio)))
    throw PlantConfigError("workpiece.settled_damping_ratio: must be >= 0 (got " +
                           std::to_string(settled_damping_ratio) + ")");
  if (!(theta >= 0.5 && theta <= 1.0))
    throw PlantConfigError("plant.contact_theta: must be in [0.5, 1] (got " + std::to_string(theta) + ")");
  if (!(set_recovery_time_s >= 0.0 && std::isfinite(set_recovery_time_s)))
    throw PlantConfigError("workpiece.set_recovery_time_s: must be >= 0 (got " + std::to_string(set_recovery_time_s) + ")");
  if (!(max_unloading_ratio >= 1.0 && std::isfinite(max_unloading_ratio)))
    throw PlantConfigError("max_unloading_ratio must be >= 1");
}

ContactLaw::ContactLaw(const ContactLawParams& params) : params_(params) { params_.validate(); }

SoftContact ContactLaw::soft(double depth, double k, double d, double h) const noexcept {
  // λ = k (x0 + θ h ẋ1) + d ẋ1  <=>  ERP = h k / (θ h k + d), CFM = 1 / (θ h k + d)
  const double denom = params_.theta * h * k + d;
  SoftContact s;
  s.active = true;
  s.depth_m = depth;
  s.erp = h * k / denom;
  s.cfm = 1.0 / denom;
  s.stiffness_n_per_m = k;
  return s;
}

SoftContact ContactLaw::update(double x, double xdot, double m, double h) noexcept {
  const double k = params_.stiffness_n_per_m;
  switch (phase_) {
    case ContactPhase::kFree:
      offset_ = std::clamp(offset_, 0.0, std::max(x, 0.0));  // the set relaxes as the tool leaves
      if (x > offset_) {
        phase_ = ContactPhase::kLoading;
        ++episodes_;
        v_in_ = std::max(xdot, 0.0);
        ratio_ = find_unloading_ratio(params_, m, v_in_, h);
        offset_ = x;  // start at zero spring force: no energy from the discrete detection
        return soft(0.0, k, 0.0, h);
      }
      return {};
    case ContactPhase::kLoading:
      // Turn to unloading at the start of the step in which the loading
      // branch would reverse the motion (predicted with the 1-DOF form of
      // the step), not one step late: the plastic limit then really stops.
      if (xdot >= 0.0 && predicted_rate(x - offset_, xdot, k, m, h, params_.theta) >= 0.0) {
        const double depth = x - offset_;
        if (depth <= 0.0) {
          phase_ = ContactPhase::kFree;
          return {};
        }
        return soft(depth, k, 0.0, h);
      }
      {  // turning point: unloading branch through the current force
        const double F = k * std::max(x - offset_, 0.0);
        offset_ = x - F / (k * ratio_);
        phase_ = ContactPhase::kUnloading;
        unloading_steps_ = 0;
      }
      [[fallthrough]];
    case ContactPhase::kUnloading: {
      const double ku = k * ratio_;
      if (xdot > 0.0 && unloading_steps_ > 0) {  // pushed back in before leaving: settled, force continuous
        const double F = ku * std::max(x - offset_, 0.0);
        offset_ = x - F / k;
        phase_ = ContactPhase::kSettled;
      } else {
        const double depth = x - offset_;
        if (depth <= 0.0) {
          phase_ = ContactPhase::kFree;
          return {};
        }
        ++unloading_steps_;
        return soft(depth, ku, 0.0, h);
      }
    }
      [[fallthrough]];
    case ContactPhase::kSettled: {
      const double depth = x - offset_;
      if (depth <= 0.0) {
        phase_ = ContactPhase::kFree;
        return {};
      }
      const double d = 2.0 * params_.settled_damping_ratio * std::sqrt(k * std::max(m, 0.0));
      const SoftContact sc = soft(depth, k, d, h);
      const double T = params_.set_recovery_time_s;
      offset_ *= T > 0.0 ? std::exp(-h / T) : 0.0;  // the permanent set recovers (for the next step)
      return sc;
    }
  }
  return {};
}

bool ContactLaw::needs_fine_steps(double x, double xdot, double h) const noexcept {
  if (phase_ == ContactPhase::kLoading || phase_ == ContactPhase::kUnloading) return true;
  if (phase_ == ContactPhase::kFree) {
    const double reach = x + std::max(xdot, 0.0) * h;
    return reach > std::clamp(offset_, 0.0, std::max(x, 0.0)) - 1e-12 && reach > -1e-3;
  }
  return false;
}

double ContactLaw::simulate_rebound(const ContactLawParams& p, double m, double v_in, double ratio,
                                    double h) noexcept {
  if (!(m > 0.0) || !(v_in > 0.0) || !(h > 0.0)) return 0.0;
  const double k = p.stiffness_n_per_m;
  double x = 0.0, u = v_in, off = 0.0;
  bool unloading = false;
  for (int i = 0; i < 1000000; ++i) {
    if (!unloading && (u < 0.0 || predicted_rate(x - off, u, k, m, h, p.theta) < 0.0)) {
      const double F = k * std::max(x - off, 0.0);
      off = x - F / (k * ratio);
      unloading = true;
    }
    const double depth = x - off;
    if (unloading && depth <= 0.0) return std::max(-u, 0.0);
    const double kk = unloading ? k * ratio : k;
    double u1 = (u - h * kk * depth / m) / (1.0 + p.theta * h * h * kk / m);
    const double lambda = kk * (depth + p.theta * h * u1);
    if (lambda < 0.0) u1 = u;  // complementarity: the contact lets go
    u = u1;
    x += h * u;
  }
  return 0.0;
}

double ContactLaw::find_unloading_ratio(const ContactLawParams& p, double m, double v_in, double h) noexcept {
  const double rmax = p.max_unloading_ratio;
  const double target = p.restitution.rebound_speed(v_in);
  if (!(v_in > 0.0) || target <= 0.0) return rmax;
  if (simulate_rebound(p, m, v_in, 1.0, h) <= target) return 1.0;
  if (simulate_rebound(p, m, v_in, rmax, h) >= target) return rmax;
  double lo = 0.0, hi = std::log(rmax);  // bisection on log(k_u/k)
  for (int i = 0; i < 48; ++i) {
    const double mid = 0.5 * (lo + hi);
    if (simulate_rebound(p, m, v_in, std::exp(mid), h) > target)
      lo = mid;
    else
      hi = mid;
  }
  return std::exp(0.5 * (lo + hi));
}

}  // namespace hil::plant
