#pragma once
// In-test elastic-joint arm (no CAN, no ODE): Eq. 1–3 of Barasuol et al.
// with the plant's own (true) parameters, in the link-side-referred form
//   B(q1) q̈1 + C q̇1 + g1 = K (q2 − q1),   J q̈2 + K (q2 − q1) = u
// with J_Aᵀ f added to the links for an optional spring–damper floor
// y = floor_y_m (below the tool; f = (0, k d − c ẏ)⁺ while the tip is d > 0
// below it). RK4 at 0.1 ms (the springs' mode is near 300 rad/s). The
// measurement carries the motor encoders (q2, q̇2), the load-side encoders
// (q1, q̇1) when asked to, and the floor's force on the tool in the sensor
// frame S on link 2 (x axis at q11 + q12 + mount in W).

#include <algorithm>
#include <cmath>

#include "control/cell_law.hpp"
#include "control/elastic_arm_model.hpp"

namespace hil::control::testing {

class ElasticArmSim {
 public:
  explicit ElasticArmSim(const ElasticArmParams& truth, double step_s = 1e-4) : model_(truth), h_(step_s) {}

  Vector2 q1 = Vector2::Zero(), q1d = Vector2::Zero(), q2 = Vector2::Zero(), q2d = Vector2::Zero();

  const ElasticArmModel& model() const { return model_; }

  bool floor = false;
  double floor_y_m = 0.0, floor_k_n_m = 1.0e5, floor_c_n_s_m = 200.0;
  double sensor_mount_angle_rad = 0.0;

  /// The floor's force on the tool, W.
  Vector2 contact_force(const Vector2& a, const Vector2& ad) const {
    if (!floor) return Vector2::Zero();
    const Vector2 x = model_.kinematics().forward(a), v = model_.kinematics().jacobian(a) * ad;
    const double d = floor_y_m - x[1];
    return d > 0.0 ? Vector2(0.0, std::max(0.0, floor_k_n_m * d - floor_c_n_s_m * v[1])) : Vector2::Zero();
  }

  /// At rest at link angles q, the springs holding gravity (z = K⁻¹ g1).
  void rest_at(const Vector2& q) {
    q1 = q;
    q2 = q + model_.gravity(q).cwiseQuotient(model_.params().stiffness_nm_rad);
    q1d.setZero();
    q2d.setZero();
  }

  struct Deriv {
    Vector2 q1, q1d, q2, q2d;
  };

  Deriv f(const Vector2& a, const Vector2& ad, const Vector2& b, const Vector2& bd, const Vector2& u) const {
    const Vector2 z = b - a;
    return {ad, model_.link_acceleration(a, ad, z, contact_force(a, ad)),
            bd, (u - model_.spring_torque(z)).cwiseQuotient(model_.rotor_inertia().diagonal())};
  }

  void integrate(const Vector2& u, double duration_s) {
    const int n = std::max(1, static_cast<int>(std::lround(duration_s / h_)));
    const double h = duration_s / n;
    for (int i = 0; i < n; ++i) {
      const Deriv k1 = f(q1, q1d, q2, q2d, u);
      const Deriv k2 = f(q1 + 0.5 * h * k1.q1, q1d + 0.5 * h * k1.q1d, q2 + 0.5 * h * k1.q2, q2d + 0.5 * h * k1.q2d, u);
      const Deriv k3 = f(q1 + 0.5 * h * k2.q1, q1d + 0.5 * h * k2.q1d, q2 + 0.5 * h * k2.q2, q2d + 0.5 * h * k2.q2d, u);
      const Deriv k4 = f(q1 + h * k3.q1, q1d + h * k3.q1d, q2 + h * k3.q2, q2d + h * k3.q2d, u);
      q1 += h / 6.0 * (k1.q1 + 2.0 * k2.q1 + 2.0 * k3.q1 + k4.q1);
      q1d += h / 6.0 * (k1.q1d + 2.0 * k2.q1d + 2.0 * k3.q1d + k4.q1d);
      q2 += h / 6.0 * (k1.q2 + 2.0 * k2.q2 + 2.0 * k3.q2 + k4.q2);
      q2d += h / 6.0 * (k1.q2d + 2.0 * k2.q2d + 2.0 * k3.q2d + k4.q2d);
    }
  }

  /// The tool tip (the true, load-side one).
  Vector2 tip() const { return model_.kinematics().forward(q1); }

  CellMeasurement measure(double t_s, double period_s, bool load_side = true) const {
    CellMeasurement m;
    m.t_s = t_s;
    m.period_s = period_s;
    m.joints = 2;
    for (int i = 0; i < 2; ++i) {
      m.q_rad[i] = q2[i];
      m.qdot_rad_s[i] = q2d[i];
      m.q_load_rad[i] = q1[i];
      m.qdot_load_rad_s[i] = q1d[i];
    }
    m.has_load_side = load_side;
    const Vector2 f = contact_force(q1, q1d);
    const double th = q1[0] + q1[1] + sensor_mount_angle_rad, c = std::cos(th), sn = std::sin(th);
    m.force_S_n = Vector3(c * f[0] + sn * f[1], -sn * f[0] + c * f[1], 0.0);  // R(−θ) f
    return m;
  }

 private:
  ElasticArmModel model_;
  double h_;
};

}  // namespace hil::control::testing
