#include "control/task_trajectory.hpp"

#include <cmath>
#include <cstdio>
#include <string>

#include "control/control_error.hpp"

namespace hil::control {

namespace {

/// Position, velocity and acceleration of a quintic Hermite segment from
/// (p0, v0, a0) to (p1, v1, a1) over duration T, evaluated at time s.
struct Pva {
  double p, v, a;
};

Pva quintic(double p0, double v0, double a0, double p1, double v1, double a1,
            double T, double s) noexcept {
  if (s <= 0.0) return {p0, v0, a0};
  if (s >= T) return {p1, v1, a1};
  const double T2 = T * T, T3 = T2 * T, T4 = T3 * T, T5 = T4 * T;
  const double h = p1 - p0;
  const double c0 = p0, c1 = v0, c2 = 0.5 * a0;
  const double c3 = (20.0 * h - (8.0 * v1 + 12.0 * v0) * T - (3.0 * a0 - a1) * T2) / (2.0 * T3);
  const double c4 = (-30.0 * h + (14.0 * v1 + 16.0 * v0) * T + (3.0 * a0 - 2.0 * a1) * T2) / (2.0 * T4);
  const double c5 = (12.0 * h - 6.0 * (v1 + v0) * T - (a0 - a1) * T2) / (2.0 * T5);
  const double p = c0 + s * (c1 + s * (c2 + s * (c3 + s * (c4 + s * c5))));
  const double v = c1 + s * (2.0 * c2 + s * (3.0 * c3 + s * (4.0 * c4 + s * 5.0 * c5)));
  const double a = 2.0 * c2 + s * (6.0 * c3 + s * (12.0 * c4 + s * 20.0 * c5));
  return {p, v, a};
}

void check_positive(const char* name, double value, const char* unit) {
  if (!std::isfinite(value) || value <= 0.0) {
    throw ConfigError(std::string("TrajectoryParams.") + name + " = " +
                      std::to_string(value) + " " + unit +
                      " is invalid: it must be finite and > 0");
  }
}

}  // namespace

const char* to_string(Segment segment) noexcept {
  switch (segment) {
    case Segment::kHomeToD: return "home_to_d";
    case Segment::kApproachDA: return "approach_da";
    case Segment::kFeedAB: return "feed_ab";
    case Segment::kRetreatBC: return "retreat_bc";
    case Segment::kDone: return "done";
  }
  return "unknown";
}

void TrajectoryParams::validate() const {
  check_positive("t_CD_s", t_CD_s, "s");
  check_positive("t_DA_s", t_DA_s, "s");
  check_positive("t_AB_s", t_AB_s, "s");
  check_positive("t_BC_s", t_BC_s, "s");
  check_positive("standoff_D_m", standoff_D_m, "m");
  check_positive("feed_speed_m_s", feed_speed_m_s, "m/s");
  if (feed_speed_m_s > 2.0) {
    throw ConfigError("TrajectoryParams.feed_speed_m_s = " + std::to_string(feed_speed_m_s) +
                      " m/s is invalid: it must be <= 2 m/s (paper: 0.07 or 0.14)");
  }
  if (!std::isfinite(surface_y_m) || !std::isfinite(start_A_x_m)) {
    throw ConfigError("TrajectoryParams.surface_y_m / start_A_x_m must be finite (got " +
                      std::to_string(surface_y_m) + ", " + std::to_string(start_A_x_m) + ")");
  }
  if (!home_C_m.allFinite() || home_C_m(1) >= surface_y_m) {
    throw ConfigError("TrajectoryParams.home_C_m = (" + std::to_string(home_C_m(0)) + ", " +
                      std::to_string(home_C_m(1)) +
                      ") m is invalid: it must be finite and on the free side y < surface_y_m = " +
                      std::to_string(surface_y_m) + " m");
  }
}

TaskTrajectory::TaskTrajectory(const TrajectoryParams& params, const Arm2LinkGeometry& geometry)
    : params_(params), kin_(geometry) {
  params_.validate();
  const double v = params_.feed_speed_m_s;
  A_ = Vector2(params_.start_A_x_m, params_.surface_y_m);
  B_ = Vector2(params_.start_A_x_m + v * params_.t_AB_s, params_.surface_y_m);
  D_ = Vector2(params_.start_A_x_m - 0.5 * v * params_.t_DA_s,
               params_.surface_y_m - params_.standoff_D_m);
  t_end_[0] = params_.t_CD_s;
  t_end_[1] = t_end_[0] + params_.t_DA_s;
  t_end_[2] = t_end_[1] + params_.t_AB_s;
  t_end_[3] = t_end_[2] + params_.t_BC_s;

  // Every point reachable and away from the elbow singularity.
  const int n = 2000;
  for (int i = 0; i <= n; ++i) {
    const double t = t_end_[3] * i / n;
    const TaskSample s = sample(t);
    Vector2 q;
    if (!kin_.inverse(s.x_d_m, params_.elbow, q) || std::fabs(std::sin(q(1))) < 0.05) {
      char buf[400];
      std::snprintf(buf, sizeof buf,
                    "TaskTrajectory: point (%.4f, %.4f) m at t = %.3f s (segment %s) is not "
                    "reachable away from the singularity with l1 = %.3f m, l2 = %.3f m; move "
                    "home_C_m / start_A_x_m / surface_y_m or shorten the feed",
                    s.x_d_m(0), s.x_d_m(1), t, to_string(s.segment), geometry.l1_m,
                    geometry.l2_m);
      throw ConfigError(buf);
    }
  }
}

double TaskTrajectory::segment_start_s(Segment segment) const noexcept {
  switch (segment) {
    case Segment::kHomeToD: return 0.0;
    case Segment::kApproachDA: return t_end_[0];
    case Segment::kFeedAB: return t_end_[1];
    case Segment::kRetreatBC: return t_end_[2];
    case Segment::kDone: return t_end_[3];
  }
  return t_end_[3];
}

TaskSample TaskTrajectory::sample(double t) const noexcept {
  TaskSample out;
  const Vector2 C = params_.home_C_m;
  const double v = params_.feed_speed_m_s;
  if (!(t >= 0.0) || t >= t_end_[3]) {  // also NaN
    out.segment = Segment::kDone;
    out.segment_time_s = t >= t_end_[3] ? t - t_end_[3] : 0.0;
    out.x_d_m = C;
    return out;
  }
  auto set = [&out](const Pva& x, const Pva& y) {
    out.x_d_m = Vector2(x.p, y.p);
    out.xdot_d_m_s = Vector2(x.v, y.v);
    out.xddot_d_m_s2 = Vector2(x.a, y.a);
  };
  if (t < t_end_[0]) {
    const double s = t, T = params_.t_CD_s;
    out.segment = Segment::kHomeToD;
    out.segment_time_s = s;
    set(quintic(C(0), 0, 0, D_(0), 0, 0, T, s), quintic(C(1), 0, 0, D_(1), 0, 0, T, s));
  } else if (t < t_end_[1]) {
    const double s = t - t_end_[0], T = params_.t_DA_s;
    out.segment = Segment::kApproachDA;
    out.segment_time_s = s;
    set(quintic(D_(0), 0, 0, A_(0), v, 0, T, s), quintic(D_(1), 0, 0, A_(1), 0, 0, T, s));
  } else if (t < t_end_[2]) {
    const double s = t - t_end_[1];
    out.segment = Segment::kFeedAB;
    out.segment_time_s = s;
    set(Pva{A_(0) + v * s, v, 0.0}, Pva{A_(1), 0.0, 0.0});
  } else {
    const double s = t - t_end_[2], T = params_.t_BC_s;
    out.segment = Segment::kRetreatBC;
    out.segment_time_s = s;
    set(quintic(B_(0), v, 0, C(0), 0, 0, T, s), quintic(B_(1), 0, 0, C(1), 0, 0, T, s));
  }
  return out;
}

bool TaskTrajectory::joint_reference(const TaskSample& s, JointReference& out) const noexcept {
  return kin_.joint_reference(s.x_d_m, s.xdot_d_m_s, s.xddot_d_m_s2, params_.elbow, out);
}

}  // namespace hil::control
