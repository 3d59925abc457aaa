// Process forces on the tool while it works material (Cell adds them to the
// tool body as external forces at the contact point; the base surface stays
// an ODE contact).
//
// Directions: n = outward normal of the workpiece (toward the robot, docs/cells/pagilla.md
// (0, −1)), t = feed direction (+x). Forces are those ON THE TOOL.
//
// Grinding, Pagilla & Yu (2001) Eq. 17: f_t = ξ f_n, f_n the normal contact
// force. The paper states (Sec. 5.2) that in mode 1 (ξ = −0.8) f_t acts
// along the motion and in mode 2 (ξ = 1.5) against it; so the paper's
// tangent in Eq. 3/17/18 is t_P = −t (opposite to the feed), and the plant
// applies
//     F_tool = −ξ f_n t    ( = ξ f_n t_P )
// while the tool is in material (depth of cut δ > 0). A controller that
// estimates ξ with v'(q) = Jᵀ t_P converges to the configured ξ; with
// v' = Jᵀ t it converges to −ξ.
//
// Cutting, Barasuol et al. Eq. 18–21: F_c = (b u / w) δ v = c_A δ v with v the
// feed speed |ẋ·t|, F_t = F_c cos α, F_n = F_c sin α. Concordant movement
// (Sec. 4: the reaction pushes the tool away and drives it along the feed):
//     F_tool = +F_t t + F_n n;
// discordant (pulls the tool into the workpiece, resists the feed):
//     F_tool = −F_t t − F_n n,
// t standing for the feed's direction sign(v_t) t (t for the Pagilla edge,
// whose feed is +t; −t for a pass the other way).
// (Mode 1 of Pagilla ↔ concordant, mode 2 ↔ discordant.)
#pragma once

#include <Eigen/Core>

namespace hil::plant {

enum class ProcessKind { kNone, kGrinding, kCutting };
enum class CuttingMovement { kConcordant, kDiscordant };

struct ProcessParams {
  ProcessKind kind = ProcessKind::kNone;
  double xi = -0.8;  ///< grinding coefficient ξ (Pagilla: −0.8 mode 1, 1.5 mode 2)
  CuttingMovement movement = CuttingMovement::kConcordant;
  double cutting_coefficient_n_s_per_m2 = 2.2222e5;  ///< c_A = b u / w (Barasuol Eq. 41)
  double alpha_rad = 0.5235987755982988;             ///< α (Barasuol: 30°)
  /// Throws PlantConfigError naming the bad value.
  void validate() const;
};

struct ProcessForce {
  double tangential_n = 0.0;  ///< along t (the feed) [N]
  double normal_n = 0.0;      ///< along n (away from the workpiece) [N]
  /// World force on the tool for the given n, t.
  Eigen::Vector3d world(const Eigen::Vector3d& n_W, const Eigen::Vector3d& t_W) const noexcept {
    return tangential_n * t_W + normal_n * n_W;
  }
};

/// The grinding force of Eq. 17 on a tool that is grinding: tangential
/// −ξ max(f_n, 0) along t, no normal part. Cycle-safe, pure.
ProcessForce grinding_force(const ProcessParams& p, double normal_contact_force_n) noexcept;

/// Process force for depth of cut δ [m] >= 0, feed velocity v_t [m/s] (along
/// t) and normal contact force f_n [N] >= 0 (grinding). Cycle-safe, pure.
ProcessForce process_force(const ProcessParams& p, double depth_of_cut_m, double feed_velocity_m_s,
                           double normal_contact_force_n) noexcept;

}  // namespace hil::plant
