#include "control/elastic_impedance_law.hpp"

#include <Eigen/LU>
#include <cmath>
#include <cstdio>
#include <string>

#include "control/control_error.hpp"

namespace hil::control {
namespace {

constexpr LawSignal kSignals[] = {
    {"xd_m", 9},          {"yd_m", 9},          {"x_m", 9},           {"y_m", 9},          {"e_x_m", 9},
    {"e_y_m", 9},         {"zd1_rad", 9},       {"zd2_rad", 9},       {"z1_rad", 9},       {"z2_rad", 9},
    {"zt1_rad", 9},       {"zt2_rad", 9},       {"zdot_d1_rad_s", 6}, {"zdot_d2_rad_s", 6}, {"zddot_d1_rad_s2", 6},
    {"zddot_d2_rad_s2", 6}, {"u1_nm", 6},       {"u2_nm", 6},         {"f_x_n", 6},        {"f_y_n", 6},
    {"e_t_m", 9},         {"e_n_m", 9},         {"f_n_n", 6},         {"f_t_n", 6},
};
static_assert(std::size(kSignals) <= kMaxLawSignals);

std::string num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

void require(bool ok, const std::string& what) {
  if (!ok) throw ConfigError("ElasticImpedanceLawConfig." + what);
}

Vector2 to_world(const Vector3& f_S, const Vector2& q, double mount) noexcept {
  const double th = q[0] + q[1] + mount, c = std::cos(th), s = std::sin(th);
  return {c * f_S[0] - s * f_S[1], s * f_S[0] + c * f_S[1]};
}

Vector2 pair(const std::array<double, kMaxJoints>& a) noexcept { return {a[0], a[1]}; }

}  // namespace

void ElasticImpedanceLawConfig::validate() const {
  model.validate();
  impedance.validate();
  rotor.validate();
  for (const auto& [nm, v] : {std::pair{"settle_s", settle_s}, std::pair{"hold_s", hold_s}})
    require(std::isfinite(v) && v >= 0.0, std::string(nm) + " = " + num(v) + " s must be finite and >= 0");
  require(std::isfinite(sensor_mount_angle_rad), "sensor_mount_angle_rad must be finite");
  require(std::isfinite(jet_step_s) && jet_step_s > 0.0 && jet_step_s <= 1e-2,
          "jet_step_s = " + num(jet_step_s) + " s must be in (0, 0.01]");
  require(std::isfinite(singularity_margin) && singularity_margin > 0.0 && singularity_margin < 1.0,
          "singularity_margin = " + num(singularity_margin) + " must be in (0, 1)");
  require(std::isfinite(start_tolerance_m) && start_tolerance_m > 0.0, "start_tolerance_m must be > 0");
  require(std::isfinite(start_speed_limit_m_s) && start_speed_limit_m_s > 0.0, "start_speed_limit_m_s must be > 0");
}

ElasticImpedanceLaw::ElasticImpedanceLaw(const ElasticImpedanceLawConfig& config)
    : config_((config.validate(), config)),
      model_(config.model),
      traj_(config.path_start_m, config.path_end_m, config.cruise_speed_m_s, config.ramp_s) {
  for (int k = 0; k <= 20; ++k) {  // the line inside the workspace, away from the stretched/folded arm
    const Vector2 p = traj_.start_m() + (traj_.end_m() - traj_.start_m()) * (k / 20.0);
    Vector2 q;
    require(model_.kinematics().inverse(p, Elbow::kPositive, q) && std::abs(std::sin(q[1])) > config_.singularity_margin,
            "path: the point (" + num(p[0]) + ", " + num(p[1]) + ") m is out of reach or within singularity_margin = " +
                num(config_.singularity_margin) + " of the singular arm");
  }
}

const char* ElasticImpedanceLaw::name(Phase p) noexcept {
  switch (p) {
    case Phase::kStart: return "start";
    case Phase::kMove: return "move";
    case Phase::kDone: return "done";
  }
  return "?";
}

std::span<const LawSignal> ElasticImpedanceLaw::signals() const noexcept { return kSignals; }

double ElasticImpedanceLaw::task_duration_s() const noexcept {
  return config_.settle_s + traj_.duration_s() + config_.hold_s;
}

void ElasticImpedanceLaw::reset() noexcept {
  last_phase_ = Phase::kStart;
  holding_ = false;
  has_last_u_ = false;  // the first cycle after a reset predicts nothing
}

ElasticImpedanceLaw::Phase ElasticImpedanceLaw::phase_at(double t) const noexcept {
  if (t < config_.settle_s) return Phase::kStart;
  return t < config_.settle_s + traj_.duration_s() ? Phase::kMove : Phase::kDone;
}

SmoothSample ElasticImpedanceLaw::reference(double t, const SmoothSample* fixed) const noexcept {
  return fixed ? *fixed : traj_.sample(t - config_.settle_s);  // p_a before the move, p_b after it
}

bool ElasticImpedanceLaw::read(const CellMeasurement& m, State& s) const noexcept {
  if (m.joints < kJoints || !std::isfinite(m.t_s) || !(std::isfinite(m.period_s) && m.period_s > 0.0)) return false;
  s.q2 = pair(m.q_rad);
  s.q2d = pair(m.qdot_rad_s);
  s.load_side = m.has_load_side;
  s.q1 = m.has_load_side ? pair(m.q_load_rad) : s.q2;
  s.q1d = m.has_load_side ? pair(m.qdot_load_rad_s) : s.q2d;
  if (config_.mode == ElasticLawMode::kElastic && !m.has_load_side) return false;  // Hyp. 2.2
  const Vector2& q_law = config_.mode == ElasticLawMode::kElastic ? s.q1 : s.q2;
  s.f_W = to_world(m.force_S_n, q_law, config_.sensor_mount_angle_rad);
  if (!(s.q1.allFinite() && s.q1d.allFinite() && s.q2.allFinite() && s.q2d.allFinite() && s.f_W.allFinite())) return false;
  return std::abs(std::sin(q_law[1])) > 1e-3;  // J_A⁻¹ exists (Hyp. 2.3)
}

Vector2 ElasticImpedanceLaw::desired_link_torque(const Vector2& q, const Vector2& qd, const SmoothSample& r,
                                                 const Vector2& h, bool with_rotors) const noexcept {
  const Arm2LinkKinematics& kin = model_.kinematics();
  const ImpedanceGains& g = config_.impedance;
  const Matrix2 J = kin.jacobian(q);
  const Vector2 x_t = r.p_m - kin.forward(q), xd_t = r.v_m_s - J * qd;  // x̃, x̃̇
  // u0 of Eq. 11 with the force term that makes Eq. 12 hold, in the link space.
  const Vector2 u0 = r.a_m_s2 + (g.d_m_n_s_m.cwiseProduct(xd_t) + g.k_m_n_m.cwiseProduct(x_t) - h).cwiseQuotient(g.b_m_kg);
  const Vector2 a_d = J.lu().solve(u0 - kin.jacobian_dot(q, qd) * qd);
  Matrix2 B = model_.link_inertia(q);
  if (with_rotors) B += model_.rotor_inertia();
  return B * a_d + model_.coriolis(q, qd) * qd + model_.gravity(q) + J.transpose() * h;
}

ElasticImpedanceLaw::Terms ElasticImpedanceLaw::elastic_terms(const State& s, double t, const SmoothSample* fixed) const noexcept {
  const Vector2 h = -s.f_W, z = s.q2 - s.q1, zd = s.q2d - s.q1d;
  const double e = config_.jet_step_s;
  // The links' motion to third order: q̈1 (Eq. 1 at the measured z), q⃛1 (its rate at ż).
  const Vector2 a1 = model_.link_acceleration(s.q1, s.q1d, z, s.f_W);
  const Vector2 j1 = (model_.link_acceleration(s.q1 + e * s.q1d, s.q1d + e * a1, z + e * zd, s.f_W) -
                      model_.link_acceleration(s.q1 - e * s.q1d, s.q1d - e * a1, z - e * zd, s.f_W)) / (2.0 * e);
  auto tau_at = [&](double k) {  // Eq. 9's bracket at t + k ε along the motion
    const Vector2 q = s.q1 + k * e * s.q1d + 0.5 * k * k * e * e * a1;
    const Vector2 qd = s.q1d + k * e * a1 + 0.5 * k * k * e * e * j1;
    return desired_link_torque(q, qd, reference(t + k * e, fixed), h, false);
  };
  const Vector2 f0 = tau_at(0.0), fp = tau_at(1.0), fm = tau_at(-1.0);
  const Vector2 k_inv = config_.model.stiffness_nm_rad.cwiseInverse();
  Terms out;
  out.z_d = k_inv.cwiseProduct(f0);                                       // Eq. 9
  out.zdot_d = k_inv.cwiseProduct(fp - fm) / (2.0 * e);
  out.zddot_d = k_inv.cwiseProduct(fp - 2.0 * f0 + fm) / (e * e);
  out.z_tilde = out.z_d - z;
  const RotorGains& r = config_.rotor;
  const Vector2 gamma = out.zddot_d + r.k_d_1_s.cwiseProduct(out.zdot_d - zd) + r.k_p_1_s2.cwiseProduct(out.z_tilde);  // Eq. 15
  const Vector2 j_rotor = model_.rotor_inertia().diagonal();
  const Vector2 contact = j_rotor.cwiseProduct(
      model_.link_inertia(s.q1).lu().solve(model_.kinematics().jacobian(s.q1).transpose() * s.f_W));
  out.u = j_rotor.cwiseProduct(gamma) + model_.rotor_bz(s.q1, s.q1d) + model_.rotor_gz(s.q1, z) + contact;  // Eq. 13
  return out;
}

ElasticImpedanceLaw::Terms ElasticImpedanceLaw::rigid_terms(const State& s, double t, const SmoothSample* fixed) const noexcept {
  Terms out;
  out.u = desired_link_torque(s.q2, s.q2d, reference(t, fixed), -s.f_W, true);
  return out;
}

ElasticImpedanceLaw::State ElasticImpedanceLaw::predict(const State& s0, const Vector2& u, double dt) const noexcept {
  const bool elastic = config_.mode == ElasticLawMode::kElastic;
  const Vector2 h = -s0.f_W;
  // The accelerations (q̈1, q̈2) at a state, on the law's own model.
  auto accel = [&](const State& s, Vector2& a1, Vector2& a2) {
    if (elastic) {
      const Vector2 z = s.q2 - s.q1;
      a1 = model_.link_acceleration(s.q1, s.q1d, z, s.f_W);
      a2 = a1 + model_.deflection_acceleration(s.q1, s.q1d, z, u, s.f_W);  // Eq. 1-2
      return;
    }
    const Matrix2 B = model_.link_inertia(s.q2) + model_.rotor_inertia();
    a2 = B.lu().solve(u - model_.coriolis(s.q2, s.q2d) * s.q2d - model_.gravity(s.q2) -
                      model_.kinematics().jacobian(s.q2).transpose() * h);
    a1 = a2;
  };
  constexpr int kSteps = 4;
  const double e = dt / kSteps;
  State s = s0;
  for (int k = 0; k < kSteps; ++k) {  // explicit midpoint
    Vector2 a1, a2;
    accel(s, a1, a2);
    State m = s;
    m.q1 += 0.5 * e * s.q1d, m.q1d += 0.5 * e * a1, m.q2 += 0.5 * e * s.q2d, m.q2d += 0.5 * e * a2;
    accel(m, a1, a2);
    s.q1 += e * m.q1d, s.q1d += e * a1, s.q2 += e * m.q2d, s.q2d += e * a2;
  }
  if (!elastic && !s0.load_side) s.q1 = s.q2, s.q1d = s.q2d;
  return s;
}

double ElasticImpedanceLaw::lead_s(const CellMeasurement& m) const noexcept {
  return config_.predict_delay && has_last_u_ && std::isfinite(m.period_s) && m.period_s > 0.0 ? m.period_s : 0.0;
}

ElasticImpedanceLaw::Terms ElasticImpedanceLaw::terms(const State& s, double t, const SmoothSample* fixed) const noexcept {
  return config_.mode == ElasticLawMode::kElastic ? elastic_terms(s, t, fixed) : rigid_terms(s, t, fixed);
}

void ElasticImpedanceLaw::fill_signals(CellCommand& c, const State& s, const SmoothSample& r, const Terms& t) const noexcept {
  const Vector2 x = model_.kinematics().forward(s.q1), z = s.q2 - s.q1, e = r.p_m - x;
  // The path frame the metrics read for every cell: t along the path, n = t
  // turned +90° (the bead's outward normal for a pass along +x).
  const Vector2 t_path = (config_.path_end_m - config_.path_start_m).normalized();
  const Vector2 n_path(-t_path[1], t_path[0]);
  const double v[] = {r.p_m[0],     r.p_m[1],     x[0],         x[1],         e[0],          e[1],          t.z_d[0],
                      t.z_d[1],     z[0],         z[1],         t.z_tilde[0], t.z_tilde[1],  t.zdot_d[0],   t.zdot_d[1],
                      t.zddot_d[0], t.zddot_d[1], t.u[0],       t.u[1],       s.f_W[0],      s.f_W[1],
                      t_path.dot(e), -n_path.dot(e), n_path.dot(s.f_W), t_path.dot(s.f_W)};
  static_assert(std::size(v) == std::size(kSignals));
  for (std::size_t i = 0; i < std::size(v); ++i) c.signals[i] = v[i];
}

CellCommand ElasticImpedanceLaw::step(const CellMeasurement& m) noexcept {
  CellCommand c;
  c.phase = name(last_phase_);
  State s;
  if (!read(m, s)) {
    c.status = LawStatus::kInvalidMeasurement;
    return c;
  }
  const Phase phase = phase_at(m.t_s);
  const double lead = lead_s(m);
  if (lead > 0.0) s = predict(s, last_u_nm_, lead);
  const Terms t = terms(s, m.t_s + lead, nullptr);
  if (!t.u.allFinite()) {
    c.status = LawStatus::kInvalidMeasurement;
    return c;
  }
  last_u_nm_ = t.u;
  has_last_u_ = true;
  c.torque_nm[0] = t.u[0];
  c.torque_nm[1] = t.u[1];
  c.phase = name(phase);
  c.segment = phase == Phase::kMove ? "line" : (phase == Phase::kStart ? "start" : "end");
  if (phase != last_phase_) {
    LawEvent e;
    e.t_s = m.t_s;
    std::snprintf(e.text.data(), e.text.size(), "%s -> %s", name(last_phase_), name(phase));
    c.event = e;
    last_phase_ = phase;
  }
  fill_signals(c, s, reference(m.t_s + lead, nullptr), t);
  return c;
}

std::string ElasticImpedanceLaw::check_start(const CellMeasurement& m) const {
  if (m.joints < kJoints) return "the elastic law needs 2 joints, the measurement has " + std::to_string(m.joints);
  if (config_.mode == ElasticLawMode::kElastic && !m.has_load_side)
    return "I.C. needs the load-side encoders (link positions and velocities; Hypothesis 2.2), the measurement has none";
  State s;
  CellMeasurement mm = m;
  mm.period_s = 1.0;  // check_start may be called outside the cycle
  if (!read(mm, s)) return "the joint state is not finite or the arm is singular";
  const Arm2LinkKinematics& kin = model_.kinematics();
  const Vector2 x = kin.forward(s.q1), p0 = traj_.start_m();
  char buf[240];
  if ((x - p0).norm() > config_.start_tolerance_m) {
    std::snprintf(buf, sizeof buf, "the tool is at (%.4f, %.4f) m, %.1f mm from the path's first point (%.4f, %.4f) m (at most %.1f mm)",
                  x[0], x[1], 1e3 * (x - p0).norm(), p0[0], p0[1], 1e3 * config_.start_tolerance_m);
    return buf;
  }
  const double speed = (kin.jacobian(s.q1) * s.q1d).norm();
  if (speed > config_.start_speed_limit_m_s) {
    std::snprintf(buf, sizeof buf, "the tool moves at %.4f m/s; the task starts at rest (at most %.4f m/s)", speed,
                  config_.start_speed_limit_m_s);
    return buf;
  }
  return {};
}

void ElasticImpedanceLaw::hold(const CellMeasurement& m, std::span<double> torque_nm) noexcept {
  for (double& v : torque_nm) v = 0.0;
  State s;
  CellMeasurement mm = m;
  mm.force_S_n = Vector3::Zero();  // the loop tares the sensor meanwhile
  if (!read(mm, s)) return;
  if (!holding_) {
    hold_ref_ = SmoothSample{};
    hold_ref_.p_m = model_.kinematics().forward(config_.mode == ElasticLawMode::kElastic ? s.q1 : s.q2);
    holding_ = true;
  }
  const double lead = lead_s(m);
  if (lead > 0.0) s = predict(s, last_u_nm_, lead);
  const Terms t = terms(s, m.t_s + lead, &hold_ref_);
  if (t.u.allFinite()) last_u_nm_ = t.u, has_last_u_ = true;
  for (std::size_t j = 0; j < torque_nm.size() && j < kJoints; ++j)
    torque_nm[j] = std::isfinite(t.u[static_cast<Eigen::Index>(j)]) ? t.u[static_cast<Eigen::Index>(j)] : 0.0;
}

}  // namespace hil::control
