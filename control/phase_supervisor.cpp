#include "control/phase_supervisor.hpp"

#include <cmath>
#include <cstdio>
#include <limits>

#include "control/gain_checks.hpp"

namespace hil::control {

namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
}

const char* to_string(Phase phase) noexcept {
  switch (phase) {
    case Phase::kFree: return "free";
    case Phase::kTransition: return "transition";
    case Phase::kConstrained: return "constrained";
  }
  return "unknown";
}

const char* to_string(SwitchCause cause) noexcept {
  switch (cause) {
    case SwitchCause::kFirstImpact: return "first_impact";
    case SwitchCause::kLandedAtA: return "landed_at_a";
    case SwitchCause::kSettled: return "settled";
    case SwitchCause::kReachedB: return "reached_b";
    case SwitchCause::kTransitionTimeout: return "transition_timeout";
  }
  return "unknown";
}

void SupervisorParams::validate() const {
  detail::require_positive("SupervisorParams.impact_force_threshold_n", impact_force_threshold_n,
                           "N");
  detail::require_positive("SupervisorParams.normal_speed_threshold_m_s",
                           normal_speed_threshold_m_s, "m/s");
  detail::require_positive("SupervisorParams.dwell_s", dwell_s, "s", true);
  detail::require_positive("SupervisorParams.contact_force_n", contact_force_n, "N", true);
  detail::require_positive("SupervisorParams.max_transition_s", max_transition_s, "s", true);
  detail::require_positive("SupervisorParams.normal_velocity_filter_s", normal_velocity_filter_s,
                           "s", true);
}

PhaseSupervisor::PhaseSupervisor(const SupervisorParams& params) : params_(params) {
  params_.validate();
  reset();
}

void PhaseSupervisor::reset() noexcept {
  phase_ = Phase::kFree;
  impact_seen_ = false;
  left_surface_ = false;
  first_impact_t_s_ = kNaN;
  settled_since_s_ = kNaN;
  quiet_since_s_ = kNaN;
  v_n_filtered_ = 0.0;
  last_t_s_ = kNaN;
  n_events_ = 0;
  n_dropped_ = 0;
}

PhaseEvent PhaseSupervisor::make_event(double t_s, Phase to, SwitchCause kind, const char* fmt,
                                       double a, double b) noexcept {
  PhaseEvent ev;
  ev.t_s = t_s;
  ev.kind = kind;
  ev.from = phase_;
  ev.to = to;
  std::snprintf(ev.cause_text.data(), ev.cause_text.size(), fmt, a, b);
  if (n_events_ < kEventCapacity) {
    events_[n_events_++] = ev;
  } else {
    ++n_dropped_;
  }
  phase_ = to;
  return ev;
}

std::optional<PhaseEvent> PhaseSupervisor::update(const SupervisorInput& in) noexcept {
  const bool past_B = in.segment == Segment::kRetreatBC || in.segment == Segment::kDone;
  if (past_B) left_surface_ = true;

  // First-order low-pass of the normal velocity (exact discretisation).
  if (std::isfinite(in.normal_velocity_m_s)) {
    const double dt = std::isnan(last_t_s_) ? 0.0 : in.t_s - last_t_s_;
    if (params_.normal_velocity_filter_s <= 0.0 || std::isnan(last_t_s_)) {
      v_n_filtered_ = in.normal_velocity_m_s;
    } else if (dt > 0.0) {
      const double a = 1.0 - std::exp(-dt / params_.normal_velocity_filter_s);
      v_n_filtered_ += a * (in.normal_velocity_m_s - v_n_filtered_);
    }
  }
  last_t_s_ = in.t_s;

  switch (phase_) {
    case Phase::kFree: {
      if (left_surface_ || impact_seen_) return std::nullopt;
      const Phase to = params_.strategy == SwitchingStrategy::kDirectSwitch
                           ? Phase::kConstrained
                           : Phase::kTransition;
      const double vn_abs = std::fabs(v_n_filtered_);
      if (std::isfinite(vn_abs) && vn_abs < params_.normal_speed_threshold_m_s) {
        if (std::isnan(quiet_since_s_)) quiet_since_s_ = in.t_s;
      } else {
        quiet_since_s_ = kNaN;
      }
      if (std::isfinite(in.f_n_n) && in.f_n_n > params_.impact_force_threshold_n) {
        impact_seen_ = true;
        first_impact_t_s_ = in.t_s;
        settled_since_s_ = kNaN;
        // The force rose while the tool was at rest (its impacts, if any,
        // were too short for the sensor samples, or it was pressed on slowly):
        // the transition's exit condition already holds, as for landing at A.
        if (to == Phase::kTransition && !std::isnan(quiet_since_s_) &&
            in.t_s - quiet_since_s_ >= params_.dwell_s - 1e-9)
          return make_event(in.t_s, Phase::kConstrained, SwitchCause::kFirstImpact,
                            "first impact: f_n %.2f N > %.2f N with the tool at rest: already settled",
                            in.f_n_n, params_.impact_force_threshold_n);
        return make_event(in.t_s, to, SwitchCause::kFirstImpact,
                          "first impact: f_n %.2f N > %.2f N", in.f_n_n,
                          params_.impact_force_threshold_n);
      }
      if (params_.land_at_A && in.segment == Segment::kFeedAB) {
        impact_seen_ = true;
        first_impact_t_s_ = in.t_s;
        settled_since_s_ = kNaN;
        // Landed without an impact: if the normal velocity is already in the
        // "zero" band, the transition's exit condition holds and there is no
        // impact energy to dissipate, so force control starts at once.
        const double vn = std::fabs(v_n_filtered_);
        if (std::isfinite(vn) && vn < params_.normal_speed_threshold_m_s)
          return make_event(in.t_s, Phase::kConstrained, SwitchCause::kLandedAtA,
                            "trajectory reached A without impact (f_n %.2f N), |v_n| %.4f m/s: "
                            "already settled",
                            in.f_n_n, vn);
        return make_event(in.t_s, to, SwitchCause::kLandedAtA,
                          "trajectory reached A without impact (f_n %.2f N <= %.2f N)",
                          in.f_n_n, params_.impact_force_threshold_n);
      }
      return std::nullopt;
    }
    case Phase::kTransition: {
      if (left_surface_) {
        return make_event(in.t_s, Phase::kFree, SwitchCause::kReachedB,
                          "trajectory reached B (t %.3f s) before contact settled, f_n %.2f N",
                          in.t_s, in.f_n_n);
      }
      const double vn = std::fabs(v_n_filtered_);
      const bool in_contact = params_.contact_force_n <= 0.0 || in.f_n_n >= params_.contact_force_n;
      if (std::isfinite(vn) && vn < params_.normal_speed_threshold_m_s && in_contact) {
        if (std::isnan(settled_since_s_)) settled_since_s_ = in.t_s;
        if (in.t_s - settled_since_s_ >= params_.dwell_s - 1e-9) {
          return make_event(in.t_s, Phase::kConstrained, SwitchCause::kSettled,
                            "|v_n| below %.4f m/s and f_n at least %.2f N for the dwell",
                            params_.normal_speed_threshold_m_s, params_.contact_force_n);
        }
      } else {
        settled_since_s_ = kNaN;
      }
      if (params_.max_transition_s > 0.0 && std::isfinite(first_impact_t_s_) &&
          in.t_s - first_impact_t_s_ >= params_.max_transition_s - 1e-9) {
        return make_event(in.t_s, Phase::kConstrained, SwitchCause::kTransitionTimeout,
                          "transition lasted %.3f s without settling (|filtered v_n| %.4f m/s)",
                          params_.max_transition_s, vn);
      }
      return std::nullopt;
    }
    case Phase::kConstrained: {
      if (left_surface_) {
        return make_event(in.t_s, Phase::kFree, SwitchCause::kReachedB,
                          "trajectory reached B (t %.3f s), f_n %.2f N",
                          in.t_s, in.f_n_n);
      }
      return std::nullopt;
    }
  }
  return std::nullopt;
}

}  // namespace hil::control
