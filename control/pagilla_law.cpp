#include "control/pagilla_law.hpp"

#include <cmath>
#include <cstdio>

#include "control/control_error.hpp"

namespace hil::control {
namespace {

// controller.csv's columns between the joint states and the torques, as
// they have been since the first Pagilla runs (metrics and reports read them).
constexpr LawSignal kSignals[] = {
    {"qd1_rad", 9},    {"qd2_rad", 9}, {"dqd1_rad_s", 9}, {"dqd2_rad_s", 9}, {"x_m", 9},    {"y_m", 9},
    {"xd_m", 9},       {"yd_m", 9},    {"e_t_m", 9},      {"e_n_m", 9},      {"f_n_n", 6},  {"f_t_n", 6},
    {"fx_n", 6},       {"fy_n", 6},    {"p1_hat", 6},     {"p2_hat", 6},     {"p3_hat", 6}, {"xi_hat", 6},
};
static_assert(std::size(kSignals) <= kMaxLawSignals);

void fill_signals(const Output& out, const Vector2& f_W, double f_n, double f_t, std::array<double, kMaxLawSignals>& s) {
  const double v[] = {out.q_d_rad[0],   out.q_d_rad[1],  out.qdot_d_rad_s[0], out.qdot_d_rad_s[1], out.x_m[0],
                      out.x_m[1],       out.x_d_m[0],    out.x_d_m[1],        out.e_tangential_m,  out.e_normal_m,
                      f_n,              f_t,             f_W[0],              f_W[1],              out.beta_hat[0],
                      out.beta_hat[1],  out.beta_hat[2], out.xi_hat};
  static_assert(std::size(v) == std::size(kSignals));
  for (std::size_t i = 0; i < std::size(v); ++i) s[i] = v[i];
}

LawStatus status_of(StepStatus s) noexcept {
  switch (s) {
    case StepStatus::kOk: return LawStatus::kOk;
    case StepStatus::kInvalidMeasurement: return LawStatus::kInvalidMeasurement;
    case StepStatus::kReferenceUnreachable: return LawStatus::kReferenceUnreachable;
  }
  return LawStatus::kInvalidMeasurement;
}

}  // namespace

Vector2 planar_force_in_world(const Vector3& f_S, double q1_rad, double q2_rad, double mount_rad) noexcept {
  const double th = q1_rad + q2_rad + mount_rad;
  const double c = std::cos(th), s = std::sin(th);
  return {c * f_S[0] - s * f_S[1], s * f_S[0] + c * f_S[1]};
}

ControllerConfig PagillaLaw::centre_config(const PagillaLawConfig& config) {
  if (!(std::isfinite(config.tool_radius_m) && config.tool_radius_m >= 0.0))
    throw ConfigError("control_model.tool_radius_m: must be finite and >= 0");
  ControllerConfig c = config.controller;
  c.trajectory.surface_y_m -= config.tool_radius_m;
  return c;
}

PagillaLaw::PagillaLaw(const PagillaLawConfig& config) : config_(config), controller_(centre_config(config)) {}

std::span<const LawSignal> PagillaLaw::signals() const noexcept { return kSignals; }

double PagillaLaw::task_duration_s() const noexcept {
  return controller_.config().laps_duration_s() + controller_.trajectory().total_duration_s();
}

CellCommand PagillaLaw::step(const CellMeasurement& cm) noexcept {
  Measurement m;
  m.t_s = cm.t_s;
  m.period_s = cm.period_s;
  m.q_rad = Vector2(cm.q_rad[0], cm.q_rad[1]);
  m.qdot_rad_s = Vector2(cm.qdot_rad_s[0], cm.qdot_rad_s[1]);
  const Vector2 f_W = planar_force_in_world(cm.force_S_n, cm.q_rad[0], cm.q_rad[1], config_.sensor_mount_angle_rad);
  m.f_n_n = controller_.constraint().n().dot(f_W);
  m.f_t_n = controller_.constraint().t().dot(f_W);
  const Output out = controller_.step(m);
  CellCommand c;
  c.status = status_of(out.status);
  c.torque_nm[0] = out.tau_nm[0];
  c.torque_nm[1] = out.tau_nm[1];
  c.phase = to_string(out.phase);
  c.segment = out.lap > 0 ? "free_motion_lap" : to_string(out.segment);
  fill_signals(out, f_W, m.f_n_n, m.f_t_n, c.signals);
  if (out.event) {
    LawEvent e;
    e.t_s = out.event->t_s;
    const auto cause = out.event->cause();
    std::snprintf(e.text.data(), e.text.size(), "%s -> %s (%.*s)", to_string(out.event->from),
                  to_string(out.event->to), static_cast<int>(cause.size()), cause.data());
    c.event = e;
  }
  return c;
}

std::string PagillaLaw::check_start(const CellMeasurement& m) const {
  const Vector2 home = controller_.trajectory().point_C();
  const Vector2 x0 = controller_.trajectory().kinematics().forward(Vector2(m.q_rad[0], m.q_rad[1]));
  if ((x0 - home).norm() <= 0.02) return {};
  char buf[200];
  std::snprintf(buf, sizeof buf,
                "the tool is at (%.3f, %.3f) m, %.0f mm from home C (%.3f, %.3f); move the arm to C or set "
                "trajectory.home_m",
                x0[0], x0[1], 1e3 * (x0 - home).norm(), home[0], home[1]);
  return buf;
}

const char* to_string(LawStatus status) noexcept {
  switch (status) {
    case LawStatus::kOk: return "ok";
    case LawStatus::kInvalidMeasurement: return "invalid measurement";
    case LawStatus::kReferenceUnreachable: return "reference unreachable";
    case LawStatus::kSaturationStop: return "saturation stop";
  }
  return "?";
}

}  // namespace hil::control
