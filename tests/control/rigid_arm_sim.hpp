#pragma once
// In-test rigid model of the arm (no CAN, no ODE):
//   M(q) q̈ + C(q, q̇) q̇ = τ + Jᵀ f            (Pagilla & Yu Eq. 40, true β)
// integrated with classical RK4 at 0.5 ms, and a spring–damper contact with
// the straight surface y = y_true (docs/cells/pagilla.md: free side y < y_true, n = (0,−1)):
//   d = y − y_true (penetration), f_n = max(0, k d + c ḋ) while d > 0,
//   f = n f_n + t ξ f_n   (f_t = ξ f_n, Eq. 17, along t, default (1, 0)).
// run_closed_loop() samples (q, q̇, f_n, f_t) every period and applies the
// torque computed from sample k during [t_{k+1}, t_{k+2}] (one period of
// transport delay, docs/design/cycle.md).

#include <algorithm>
#include <cmath>
#include <functional>

#include <Eigen/LU>

#include "control/arm2link_dynamics.hpp"
#include "control/arm2link_kinematics.hpp"
#include "control/types.hpp"

namespace hil::control::testing {

struct ContactModel {
  bool enabled = false;
  double y_true_m = 0.55;          ///< real surface location
  double stiffness_n_m = 1.0e5;    ///< k
  double damping_n_s_m = 400.0;    ///< c
  double xi = 0.0;                 ///< grinding coefficient: f_t = ξ f_n
  Vector2 tangent = Vector2(1.0, 0.0);  ///< t along which f_t acts (docs/cells/pagilla.md: (1, 0))
};

struct ContactForce {
  double f_n_n = 0.0;
  double f_t_n = 0.0;
  Vector2 f_world_n = Vector2::Zero();
};

class RigidArmSim {
 public:
  RigidArmSim(const Vector3& beta_true, const Arm2LinkGeometry& geometry,
              const ContactModel& contact = {}, double step_s = 0.0005)
      : beta_(beta_true), kin_(geometry), contact_(contact), h_(step_s) {}

  Vector2 q = Vector2::Zero();
  Vector2 qdot = Vector2::Zero();
  double t_s = 0.0;

  ContactModel& contact() { return contact_; }
  const Arm2LinkKinematics& kinematics() const { return kin_; }

  ContactForce contact_force(const Vector2& qq, const Vector2& qqd) const {
    ContactForce cf;
    if (!contact_.enabled) return cf;
    const Vector2 x = kin_.forward(qq);
    const double d = x(1) - contact_.y_true_m;
    if (d <= 0.0) return cf;
    const double d_dot = (kin_.jacobian(qq) * qqd)(1);
    const double fn = std::max(0.0, contact_.stiffness_n_m * d + contact_.damping_n_s_m * d_dot);
    cf.f_n_n = fn;
    cf.f_t_n = contact_.xi * fn;
    cf.f_world_n = Vector2(0.0, -1.0) * fn + contact_.tangent * cf.f_t_n;
    return cf;
  }

  ContactForce contact_force() const { return contact_force(q, qdot); }

  Vector2 acceleration(const Vector2& qq, const Vector2& qqd, const Vector2& tau) const {
    const Matrix2 M = mass_matrix(qq, beta_);
    const Matrix2 C = coriolis_matrix(qq, qqd, beta_);
    const Vector2 ext = kin_.jacobian(qq).transpose() * contact_force(qq, qqd).f_world_n;
    return M.inverse() * (tau + ext - C * qqd);
  }

  /// Integrates [t, t + duration] with constant tau (RK4, step h).
  void integrate(const Vector2& tau, double duration_s) {
    const int n = std::max(1, static_cast<int>(std::lround(duration_s / h_)));
    const double h = duration_s / n;
    for (int i = 0; i < n; ++i) {
      const Vector2 k1q = qdot, k1v = acceleration(q, qdot, tau);
      const Vector2 k2q = qdot + 0.5 * h * k1v, k2v = acceleration(q + 0.5 * h * k1q, k2q, tau);
      const Vector2 k3q = qdot + 0.5 * h * k2v, k3v = acceleration(q + 0.5 * h * k2q, k3q, tau);
      const Vector2 k4q = qdot + h * k3v, k4v = acceleration(q + h * k3q, k4q, tau);
      q += h / 6.0 * (k1q + 2.0 * k2q + 2.0 * k3q + k4q);
      qdot += h / 6.0 * (k1v + 2.0 * k2v + 2.0 * k3v + k4v);
      t_s += h;
    }
  }

  Measurement measure(double period_s) const {
    Measurement m;
    m.t_s = t_s;
    m.period_s = period_s;
    m.q_rad = q;
    m.qdot_rad_s = qdot;
    const ContactForce cf = contact_force();
    m.f_n_n = cf.f_n_n;
    m.f_t_n = cf.f_t_n;
    return m;
  }

 private:
  Vector3 beta_;
  Arm2LinkKinematics kin_;
  ContactModel contact_;
  double h_;
};

/// Runs `cycles` control periods. controller(m) returns the torque for sample
/// m; observer(m, tau) sees every sample. With delay, torque k is applied from
/// t_{k+1} (zero during the first period).
inline void run_closed_loop(RigidArmSim& sim, double period_s, int cycles,
                            const std::function<Vector2(const Measurement&)>& controller,
                            const std::function<void(const Measurement&, const Vector2&)>& observer = {},
                            bool one_period_delay = true) {
  Vector2 applied = Vector2::Zero();
  for (int k = 0; k < cycles; ++k) {
    Measurement m = sim.measure(period_s);
    m.t_s = k * period_s;  // exact task time (the sim's clock accumulates rounding)
    const Vector2 tau = controller(m);
    if (observer) observer(m, tau);
    if (!one_period_delay) applied = tau;
    sim.integrate(applied, period_s);
    if (one_period_delay) applied = tau;
  }
}

}  // namespace hil::control::testing
