#pragma once
// Phase switching of the three-phase task, Pagilla & Yu (2001), Sec. 3 / 3.6:
//   free → transition   on the first impact: f_n > impact_force_threshold_n
//                        while the trajectory is before B (C→D, D→A, A→B);
//                        or, if no impact was seen, when the trajectory
//                        reaches A (landing at A: without uncertainty the
//                        tool touches the surface with zero force, so no
//                        impact is ever detected; land_at_A, default on);
//   transition → constrained when |normal velocity| has stayed below
//                        normal_speed_threshold_m_s for dwell_s ("the
//                        transition phase dies down, P_φ q̇ → 0", Sec. 3.4).
//                        The normal velocity is low-pass filtered first
//                        (first order, normal_velocity_filter_s): the sgn term
//                        of Eq. 25 with the bus delay makes it chatter at
//                        ~40 Hz with ±0.02 m/s around a zero mean;
//   constrained → free  when the trajectory reaches B (segment B→C starts);
//   transition → free   likewise at B (contact never settled).
// SwitchingStrategy::kDirectSwitch is the paper's baseline: free →
// constrained at the first impact, no transition phase.
// After B the task never re-enters contact control. Every switch is one
// PhaseEvent, kept in a fixed-capacity log. No allocation; cycle-safe.

#include <array>
#include <cstddef>
#include <optional>
#include <string_view>

#include "control/task_trajectory.hpp"

namespace hil::control {

enum class Phase {
  kFree = 0,     ///< free motion (Eq. 22–23)
  kTransition,   ///< transition with impacts (Eq. 25)
  kConstrained,  ///< force/motion control on the surface (Eq. 32–33)
};

/// "free", "transition", "constrained" (static storage). Cycle-safe.
const char* to_string(Phase phase) noexcept;

enum class SwitchingStrategy {
  kTransitionControl,  ///< free → transition → constrained (the paper's method)
  kDirectSwitch,       ///< free → constrained at the first impact (baseline)
};

struct SupervisorParams {
  SwitchingStrategy strategy = SwitchingStrategy::kTransitionControl;
  /// First impact when the measured f_n exceeds this [N]. The paper gives
  /// no level ("when the robot makes its first impact"); 1 N is 20 times the
  /// sensor's force noise (0.05 N per axis, docs/plant.md) and below what a
  /// first touch shows on the controller's 4 ms samples (up to ~5 N, the
  /// tool body's sub-millisecond impact behind the sensor spring).
  /// docs/results/README.md item 8: 5 N missed 4 of 6 first impacts.
  double impact_force_threshold_n = 1.0;
  double normal_speed_threshold_m_s = 0.01;  ///< "normal velocity zero" band [m/s]
  double normal_velocity_filter_s = 0.02;    ///< low-pass time constant, 0 = none [s]
  double dwell_s = 0.1;                      ///< time inside the band before constrained [s]
  /// "Stable contact" (Sec. 3.2: the transition ends when the robot is in
  /// stable contact): during the dwell the measured f_n must also stay at or
  /// above this [N]. A tool that bounced off and came to rest next to the
  /// part is not in contact. 0 = the normal velocity alone (the paper's
  /// literal test).
  double contact_force_n = 1.0;
  /// Longest transition phase [s]: the sgn term of Eq. 25 chatters (sliding
  /// mode with the bus delay); if the filtered normal velocity has not
  /// settled by then, constrained control takes over anyway (0 = no limit).
  double max_transition_s = 1.0;
  bool land_at_A = true;  ///< enter contact control at A if no impact was seen before

  /// Throws ConfigError unless thresholds > 0 and dwell >= 0, finite.
  void validate() const;
};

/// Why a switch happened.
enum class SwitchCause {
  kFirstImpact,   ///< f_n above the impact threshold
  kLandedAtA,     ///< trajectory reached A without an impact above the threshold
  kSettled,       ///< |normal velocity| below threshold for the dwell time
  kTransitionTimeout,  ///< transition lasted max_transition_s without settling
  kReachedB,      ///< trajectory left the surface at B
};

/// "first_impact", "landed_at_a", "settled", "reached_b". Cycle-safe.
const char* to_string(SwitchCause cause) noexcept;

/// One phase switch. cause is a short human-readable reason with the values
/// that triggered it, e.g. "first impact: f_n 7.31 N > 5.00 N".
struct PhaseEvent {
  double t_s = 0.0;
  Phase from = Phase::kFree;
  Phase to = Phase::kFree;
  SwitchCause kind = SwitchCause::kFirstImpact;
  std::array<char, 96> cause_text{};  ///< NUL-terminated
  std::string_view cause() const noexcept { return std::string_view(cause_text.data()); }
};

/// What the supervisor looks at each cycle.
struct SupervisorInput {
  double t_s = 0.0;
  double f_n_n = 0.0;              ///< measured normal force [N]
  double normal_velocity_m_s = 0.0;///< nᵀ J q̇ [m/s]
  Segment segment = Segment::kHomeToD;  ///< trajectory segment at t_s
};

class PhaseSupervisor {
 public:
  static constexpr std::size_t kEventCapacity = 32;

  /// Throws ConfigError on invalid params.
  explicit PhaseSupervisor(const SupervisorParams& params = {});

  /// Advances the phase logic by one cycle; returns the switch that happened
  /// in this cycle, if any. Cycle-safe, noexcept, no allocation.
  std::optional<PhaseEvent> update(const SupervisorInput& in) noexcept;

  Phase phase() const noexcept { return phase_; }
  /// True once contact control has started (first impact or landing at A).
  bool impact_seen() const noexcept { return impact_seen_; }
  /// Time of the first impact / landing [s] (NaN before).
  double first_impact_t_s() const noexcept { return first_impact_t_s_; }
  /// True once the trajectory has passed B (no further contact phases).
  bool task_left_surface() const noexcept { return left_surface_; }
  /// All switches so far, oldest first (at most kEventCapacity).
  const PhaseEvent* events_begin() const noexcept { return events_.data(); }
  std::size_t event_count() const noexcept { return n_events_; }
  const PhaseEvent& event(std::size_t i) const noexcept { return events_[i]; }
  /// Switches that did not fit in the log.
  std::size_t events_dropped() const noexcept { return n_dropped_; }
  const SupervisorParams& params() const noexcept { return params_; }
  /// Low-pass filtered normal velocity used for the settle test [m/s].
  double filtered_normal_velocity_m_s() const noexcept { return v_n_filtered_; }
  void reset() noexcept;

 private:
  PhaseEvent make_event(double t_s, Phase to, SwitchCause kind, const char* fmt, double a,
                        double b) noexcept;

  SupervisorParams params_;
  Phase phase_ = Phase::kFree;
  bool impact_seen_ = false;
  bool left_surface_ = false;
  double first_impact_t_s_;
  double settled_since_s_;  // NaN when outside the band
  double quiet_since_s_;    // free motion: |filtered v_n| inside the band since (NaN: not)
  double v_n_filtered_ = 0.0;
  double last_t_s_;         // NaN before the first update
  std::array<PhaseEvent, kEventCapacity> events_{};
  std::size_t n_events_ = 0;
  std::size_t n_dropped_ = 0;
};

}  // namespace hil::control
