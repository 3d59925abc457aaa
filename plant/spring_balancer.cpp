#include "plant/spring_balancer.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "plant/plant_error.hpp"

namespace hil::plant {
namespace {

void require(bool ok, const std::string& what, double value) {
  if (!ok) throw PlantError("robot: balancer " + what + " (got " + std::to_string(value) + ")");
}

}  // namespace

void SpringBalancerParams::validate() const {
  auto finite_nonneg = [](double v) { return std::isfinite(v) && v >= 0.0; };
  auto pos = [](double v) { return std::isfinite(v) && v > 0.0; };
  require(finite_nonneg(lift_force_n), "lift_force_n must be >= 0", lift_force_n);
  require(finite_nonneg(spring_rate_n_per_m), "spring rate must be >= 0 N/m", spring_rate_n_per_m);
  require(pos(max_stroke_m), "max stroke must be > 0 m", max_stroke_m);
  require(finite_nonneg(nominal_stroke_m) && nominal_stroke_m <= max_stroke_m,
          "nominal stroke must lie in [0, max stroke]", nominal_stroke_m);
  require(std::isfinite(rail_height_m), "rail height must be finite", rail_height_m);
  require(pos(trolley_mass_kg), "trolley mass must be > 0 kg", trolley_mass_kg);
  require(finite_nonneg(trolley_rolling_friction), "trolley rolling friction must be >= 0",
          trolley_rolling_friction);
  require(finite_nonneg(trolley_damping_n_s_per_m), "trolley damping must be >= 0 N·s/m",
          trolley_damping_n_s_per_m);
  require(finite_nonneg(gravity_m_s2), "gravity must be >= 0", gravity_m_s2);
}

SpringBalancer::SpringBalancer(const SpringBalancerParams& params) : params_(params) { params_.validate(); }

void SpringBalancer::place_above(const Eigen::Vector3d& p_WE_W) noexcept { set_trolley(p_WE_W.x(), 0.0); }

void SpringBalancer::set_trolley(double x_m, double v_m_s) noexcept {
  x_m_ = x_m;
  v_m_s_ = v_m_s;
}

double SpringBalancer::force_magnitude_n(double cable_length_m) const noexcept {
  if (!params_.enabled()) return 0.0;
  const double s = std::clamp(cable_length_m, 0.0, params_.max_stroke_m);
  return std::max(0.0, params_.lift_force_n + params_.spring_rate_n_per_m * (s - params_.nominal_stroke_m));
}

Eigen::Vector3d SpringBalancer::force_on_end_W(const Eigen::Vector3d& p_WE_W) const noexcept {
  const Eigen::Vector3d d = trolley_point_W() - p_WE_W;
  const double L = d.norm();
  if (!params_.enabled() || L < 1e-9) return Eigen::Vector3d::Zero();
  return force_magnitude_n(L) * d / L;
}

void SpringBalancer::step(double h_s, const Eigen::Vector3d& p_WE_W) noexcept {
  if (!params_.enabled()) return;
  const Eigen::Vector3d f_end = force_on_end_W(p_WE_W);
  const double F_x = -f_end.x();                                   // the cable's pull on the trolley
  const double N = params_.trolley_mass_kg * params_.gravity_m_s2 + f_end.y();  // rail load (cable pulls down)
  const double F_r = params_.trolley_rolling_friction * std::max(N, 0.0);
  const double m = params_.trolley_mass_kg;
  const double damp = 1.0 + h_s * params_.trolley_damping_n_s_per_m / m;  // implicit viscous
  const double v_free = (v_m_s_ + h_s * F_x / m) / damp;
  const double dv_friction = h_s * F_r / m / damp;                 // implicit Coulomb: sticks at 0
  if (std::abs(v_free) <= dv_friction)
    v_m_s_ = 0.0;
  else
    v_m_s_ = v_free - std::copysign(dv_friction, v_free);
  x_m_ += h_s * v_m_s_;
}

}  // namespace hil::plant
