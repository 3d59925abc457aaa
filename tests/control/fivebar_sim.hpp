#pragma once
// In-test rigid model of the five-bar arm (no CAN, no ODE), built from
// FivebarDynamics with the plant's own (true) parameters:
//   M(q) q̈ + H(q, q̇) + G(q) + F_f(q̇) = τ + Jᵀ (0, F_b) + Jᵀ f
// with a spring–damper wall through `wall_point` with normal n (towards the
// arm): d = −nᵀ(x − p_w) (penetration), f_n = max(0, k d + c ḋ) while d > 0,
// f = n f_n − μ f_n tanh(v_t / 1 mm/s) t (sliding friction along t).
// RK4 at 0.5 ms; the torque of sample k is applied during [t_{k+1}, t_{k+2}]
// (one period of transport delay, as rigid_arm_sim.hpp).

#include <Eigen/LU>
#include <algorithm>
#include <cmath>

#include "control/cell_law.hpp"
#include "control/fivebar_dynamics.hpp"

namespace hil::control::testing {

struct FivebarWall {
  Vector2 point_m = Vector2(0.30, 0.0);
  Vector2 normal = Vector2(-1.0, 0.0);
  double stiffness_n_m = 2.0e4;
  double damping_n_s_m = 20.0;
  double mu = 0.1;
};

class FivebarSim {
 public:
  FivebarSim(const FivebarMassParams& truth, double lift_n, const FivebarWall& wall, double step_s = 0.0005)
      : dyn_(truth), lift_(lift_n), wall_(wall), h_(step_s) {}

  Vector2 q = Vector2::Zero(), qdot = Vector2::Zero();

  const FivebarDynamics& dynamics() const { return dyn_; }

  Vector2 wall_force(const Vector2& qq, const Vector2& qqd) const {
    const FivebarKinematics& k = dyn_.kinematics();
    const Vector2 x = k.forward(qq), v = k.jacobian(qq) * qqd, n = wall_.normal;
    const Vector2 t(-n[1], n[0]);
    const double d = -n.dot(x - wall_.point_m);
    if (d <= 0.0) return Vector2::Zero();
    const double fn = std::max(0.0, wall_.stiffness_n_m * d - wall_.damping_n_s_m * n.dot(v));
    return n * fn - t * (wall_.mu * fn * std::tanh(t.dot(v) / 1e-3));
  }

  Vector2 acceleration(const Vector2& qq, const Vector2& qqd, const Vector2& tau) const {
    const Matrix2 Jt = dyn_.kinematics().jacobian(qq).transpose();
    const Vector2 rhs = tau + dyn_.balancer_torque(qq, lift_) + Jt * wall_force(qq, qqd) - dyn_.coriolis(qq, qqd) -
                        dyn_.gravity(qq) - dyn_.friction(qqd);
    return dyn_.mass_matrix(qq).lu().solve(rhs);
  }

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
    }
  }

  /// δ: the sensor's x axis is at q2 + π + δ in W (on link 4, from A to E).
  double sensor_mount_angle_rad = 0.0;

  /// The wall's force on the tool (f_W) in the sensor frame S on link 4:
  /// f_S = R(−θ) f_W with θ = q2 + π + δ (written out, not via Eigen).
  static Vector3 to_sensor(const Vector2& f_W, double theta) {
    const double c = std::cos(theta), s = std::sin(theta);
    return Vector3(c * f_W[0] + s * f_W[1], -s * f_W[0] + c * f_W[1], 0.0);
  }

  /// The cell's measurement: encoders and a 3-axis sensor at E on link 4.
  CellMeasurement measure(double t_s, double period_s) const {
    CellMeasurement m;
    m.t_s = t_s;
    m.period_s = period_s;
    m.joints = 2;
    m.q_rad[0] = q[0], m.q_rad[1] = q[1];
    m.qdot_rad_s[0] = qdot[0], m.qdot_rad_s[1] = qdot[1];
    const Vector2 f = wall_force(q, qdot);
    m.force_S_n = to_sensor(f, q[1] + M_PI + sensor_mount_angle_rad);
    return m;
  }

 private:
  FivebarDynamics dyn_;
  double lift_;
  FivebarWall wall_;
  double h_;
};

}  // namespace hil::control::testing
