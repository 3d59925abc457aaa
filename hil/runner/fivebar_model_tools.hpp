// Model-only figures of the five-bar cell (Uddin & Nasu), no bus, no plant:
// the controller's own model (control::FivebarLawConfig: FivebarDynamics,
// the blend trajectory, f_d, the wall normal, the torque limits).
//
// Fig. 7, the characteristic graph (lift band): along the task path, sampled
// every sample_dt_s of the blend trajectory, with q from the inverse
// kinematics and q̇ = J⁻¹ ṗ,
//   τ(t; F_b) = M J⁻¹ (p̈ − J̇ q̇) + H + G + F_f − Jᵀ (0, F_b) + Jᵀ (−n f_d)
// (Eq. 13 on the reference with zero errors and the force loop at f_d), and
// per F_b the peak |τ_i| over the path. τ is affine in F_b, so each peak is
// convex in F_b and the set where both peaks fit the limits is an interval:
// the lift band.
//
// Fig. 5, the workspaces: a (q1, q2) grid, E from Eq. 1–2; a point "holds"
// when the static torque τ = G − Jᵀ (0, F_b) fits the limits, and holds a
// force f along the wall normal when τ = G − Jᵀ (0, F_b) + Jᵀ (−n f) does.
// Setup-path code (allocates); the computations throw control::ConfigError
// on a bad configuration or option.
#pragma once

#include <string>
#include <vector>

#include "control/fivebar_law.hpp"

namespace hil::runner {

// ---- Fig. 7 -------------------------------------------------------------

struct LiftBandOptions {
  double speed_m_s = 0.0;      ///< cruise speed; <= 0: the config's t_f, t_b as they are
  double lift_min_n = 0.0;     ///< first F_b [N]
  double lift_max_n = 20.0;    ///< last F_b [N] (included)
  double lift_step_n = 0.1;    ///< F_b step [N]
  double sample_dt_s = 0.004;  ///< trajectory sampling period [s]
};

/// One point of the path: the joint torque without the balancer (tau0) and
/// the torque per newton of lift (Jᵀ (0, 1)), so τ(F_b) = tau0 − F_b b.
struct PathTorqueSample {
  double t_s = 0.0;
  hil::control::Vector2 q_rad = hil::control::Vector2::Zero();
  hil::control::Vector2 tau0_nm = hil::control::Vector2::Zero();
  hil::control::Vector2 lift_nm_per_n = hil::control::Vector2::Zero();
};

struct LiftBandRow {
  double lift_n = 0.0;
  double peak_tau1_nm = 0.0;  ///< max over the path of |τ1|
  double peak_tau2_nm = 0.0;  ///< max over the path of |τ2|
  bool within = false;        ///< both peaks <= their limits
};

struct LiftBand {
  std::vector<LiftBandRow> rows;
  bool found = false;       ///< some F_b of the range keeps both motors within
  double min_n = 0.0;       ///< first F_b within [N] (when found)
  double max_n = 0.0;       ///< last F_b within [N] (when found)
  double t_f_s = 0.0;       ///< the motion time used
  double cruise_speed_m_s = 0.0;
  hil::control::Vector2 torque_limit_nm = hil::control::Vector2::Zero();
};

/// The blend trajectory of `cfg`, re-timed to `speed_m_s` (keeping t_b)
/// when speed_m_s > 0. Throws control::ConfigError.
hil::control::BlendTrajectory task_trajectory(const hil::control::FivebarLawConfig& cfg, double speed_m_s);
/// τ0 and Jᵀ (0, 1) along the path, ends included. Throws
/// control::ConfigError naming a path point the arm cannot reach.
std::vector<PathTorqueSample> path_torques(const hil::control::FivebarLawConfig& cfg,
                                           const LiftBandOptions& options);
/// Peak |τ_i| over the samples for a lift F_b [N].
hil::control::Vector2 peak_torques(const std::vector<PathTorqueSample>& samples, double lift_n);
/// The characteristic graph and the band. Throws control::ConfigError.
LiftBand compute_lift_band(const hil::control::FivebarLawConfig& cfg, const LiftBandOptions& options);

// ---- Fig. 5 -------------------------------------------------------------

struct WorkspaceOptions {
  double q1_min_deg = 0.0, q1_max_deg = 180.0;
  double q2_min_deg = 180.0, q2_max_deg = 360.0;
  double step_deg = 2.0;
  double lift_n = 9.81;                  ///< F_b of the figure [N]
  std::vector<double> forces_n{5.0, 10.0};  ///< |f| of the force workspaces [N]
};

struct WorkspacePoint {
  double q1_rad = 0.0, q2_rad = 0.0;
  hil::control::Vector2 p_m = hil::control::Vector2::Zero();     ///< E, Eq. 1–2
  hil::control::Vector2 hold_tau_nm = hil::control::Vector2::Zero();  ///< G − Jᵀ (0, F_b)
  bool holds = false;              ///< hold_tau within the limits
  std::vector<bool> holds_force;   ///< per WorkspaceOptions::forces_n
};

struct Workspace {
  WorkspaceOptions options;
  hil::control::Vector2 normal = hil::control::Vector2::Zero();
  std::vector<WorkspacePoint> points;
};

/// The grid, ends included. Throws control::ConfigError on a bad option.
Workspace compute_workspace(const hil::control::FivebarLawConfig& cfg, const WorkspaceOptions& options);

// ---- Files --------------------------------------------------------------

/// lift_band.csv: lift_n,peak_tau1_nm,peak_tau2_nm,within.
std::string lift_band_csv(const LiftBand& band);
/// workspace.csv: q1_deg,q2_deg,x_m,y_m,tau1_hold_nm,tau2_hold_nm,holds,holds_<f>n...
std::string workspace_csv(const Workspace& ws);
/// "lift band: A..B N" (one decimal), or "lift band: none in A..B N".
std::string lift_band_line(const LiftBand& band, const LiftBandOptions& options);

}  // namespace hil::runner
