// Normal contact law of the tool on the workpiece surface: a stiff spring
// realised as an ODE soft contact, with the restitution of Pagilla & Yu
// (2001), Fig. 1 / Eq. 13–14, made explicit as a hysteresis loop.
//
// Restitution (Fig. 1): post-impact normal speed against pre-impact speed
//   v+ = 0                       for v− <= δ_nv  (no rebound)
//   v+ = e · (v− − δ_nv)         for v− >  δ_nv  (kinetic-energy loss, Eq. 14)
// The figure in the paper has no numbers: the piecewise-linear form, e and
// δ_nv are our choice (docs/plant.md).
//
// Contact force (per episode = from touching until separating):
//   loading   (first compression)     F = k (x − x_ref)
//   unloading (first decompression)   F = k_u (x − x_u), k_u >= k, continuous at
//                                      the turning point; k/k_u sets the
//                                      returned energy, so the rebound speed is
//                                      the Fig. 1 value (k_u found per impact
//                                      by bisection on the discrete model
//                                      below, which is what ODE integrates)
//   settled   (after the tool turned back in, or from the first reload on)
//                                      F = k (x − x_s) + d_s ẋ, d_s = 2 ζ_s √(k m),
//                                      and the set x_s recovers: x_s' = −x_s / T_set
//                                      (so a pressed tool settles at F = k x)
// x is the geometric penetration, ẋ its rate, m the arm's effective mass
// along the normal. The reference offsets (x_ref, x_u, x_s) are the few-µm
// "permanent set" that keeps F continuous; it relaxes back to zero as the
// tool leaves. An episode starts with x_ref = x at the first overlapping step,
// so the discrete detection never injects spring energy.
//
// ODE soft contact: ERP = h k/(h k + d'), CFM = 1/(h k + d'), which makes the
// constraint force λ = k x0 + (h k + d') ẋ1 (implicit). We use
// d' = d − (1 − θ) h k, i.e. λ = k (x0 + θ h ẋ1) + d ẋ1: θ = 1 is backward
// Euler (the textbook formula, d' = d), θ = ½ evaluates the spring at the
// step's midpoint and halves the numerical energy loss while staying
// unconditionally stable.
#pragma once

#include <cstdint>

namespace hil::plant {

/// Fig. 1 of Pagilla & Yu: rebound speed from impact speed.
struct RestitutionLaw {
  double coefficient = 0.6;      ///< e, slope above the threshold [-]
  double threshold_m_s = 0.003;  ///< δ_nv [m/s]

  /// v+ [m/s] for an impact at v− [m/s] (v− >= 0). Cycle-safe.
  double rebound_speed(double v_in_m_s) const noexcept;
  /// Throws PlantConfigError unless 0 <= e <= 1 and δ_nv >= 0.
  void validate() const;
};

struct ContactLawParams {
  double stiffness_n_per_m = 1e8;     ///< k (workpiece and tool in series)
  double settled_damping_ratio = 0.2; ///< ζ_s of the settled contact [-]
  double theta = 0.5;                 ///< spring evaluation point in the step, (0.5 .. 1]
  double max_unloading_ratio = 1e4;   ///< upper bound of k_u / k (the plastic limit)
  double set_recovery_time_s = 0.005; ///< T_set of the settled contact (0: instant)
  RestitutionLaw restitution;
  /// Throws PlantConfigError naming the bad value.
  void validate() const;
};

/// What to hand ODE for this step.
struct SoftContact {
  bool active = false;   ///< create a contact joint this step
  double depth_m = 0.0;  ///< depth passed to ODE (x − offset) [m]
  double erp = 0.0;
  double cfm = 0.0;
  double stiffness_n_per_m = 0.0;  ///< spring of the active branch
};

enum class ContactPhase : std::uint8_t { kFree = 0, kLoading, kUnloading, kSettled };

/// Per-episode state machine of the law above. Deterministic, no allocation.
class ContactLaw {
 public:
  explicit ContactLaw(const ContactLawParams& params);

  /// Advances the state with the geometric penetration x_m (> 0 overlapping)
  /// and its rate xdot_m_s (> 0 approaching) at the start of a step of
  /// h_s, with the effective mass m_kg; returns the ODE contact parameters
  /// for the step. Cycle-safe, noexcept.
  SoftContact update(double x_m, double xdot_m_s, double m_kg, double h_s) noexcept;

  /// Would a step of h_s starting at (x, ẋ) touch the surface, or is an
  /// impact (loading/unloading) under way? The cell sub-steps then.
  bool needs_fine_steps(double x_m, double xdot_m_s, double h_s) const noexcept;

  ContactPhase phase() const noexcept { return phase_; }
  /// Impact speed v− of the current/last episode [m/s].
  double impact_speed_m_s() const noexcept { return v_in_; }
  /// k_u / k chosen for the current/last impact.
  double unloading_ratio() const noexcept { return ratio_; }
  /// Number of episodes (touch-downs) so far.
  std::uint64_t episodes() const noexcept { return episodes_; }
  const ContactLawParams& params() const noexcept { return params_; }

  /// Rebound speed the discrete law produces for a free mass m_kg hitting at
  /// v_in_m_s with unloading ratio k_u/k, step h_s (no other force).
  /// Used for the bisection; exposed for tests. Cycle-safe.
  static double simulate_rebound(const ContactLawParams& params, double m_kg, double v_in_m_s,
                                 double unloading_ratio, double h_s) noexcept;
  /// k_u/k for which simulate_rebound gives the Fig. 1 speed (clamped to
  /// [1, max_unloading_ratio]). Cycle-safe.
  static double find_unloading_ratio(const ContactLawParams& params, double m_kg, double v_in_m_s,
                                     double h_s) noexcept;

 private:
  SoftContact soft(double depth, double k, double d, double h) const noexcept;

  ContactLawParams params_;
  ContactPhase phase_ = ContactPhase::kFree;
  double offset_ = 0.0;  // reference of the active branch (or set when free)
  double ratio_ = 1.0;
  double v_in_ = 0.0;
  std::uint64_t episodes_ = 0;
  std::uint64_t unloading_steps_ = 0;
};

}  // namespace hil::plant
