// The "physically motivated impact" used ONCE to calibrate the normal and
// high rigidity presets (docs/plant.md, "Calibration"). Not used at run time.
//
// Assumptions (written down, not tuned to the transition-control columns):
//   - the nominal approach D→A of the controller's task trajectory
//     (control/task_trajectory.hpp): a rest-to-rest quintic in y over the
//     standoff d = 0.05 m in T_DA = 3 s, ending at the nominal surface; the
//     true surface is ζ before it, so the tool meets it at the normal speed
//     the quintic has ζ before its end;
//   - the arm at A = (−0.25, 0.55) m, elbow q2 > 0, as a point mass equal to
//     its effective mass along n at the tool (0.774 kg);
//   - direct switching: on contact the controller presses with f_nd = 45 N
//     plus its free-motion stiffness toward the nominal point, the Cartesian
//     image of F_v Λ_p = diag(200, 150) N·m/rad along n, and damps with the
//     image of F_v = diag(10, 10) N·m·s/rad;
//   - the contact law of contact_law.hpp (loading branch k).
#pragma once

#include "plant/contact_law.hpp"

namespace hil::plant {

struct ImpactScenario {
  double zeta_m = 0.0;
  double approach_speed_m_s = -1.0;  ///< >= 0: use this impact speed instead of the quintic's at ζ
  double standoff_m = 0.05;
  double approach_time_s = 3.0;
  double effective_mass_kg = 0.774;
  double pressing_force_n = 45.0;
  double controller_stiffness_n_per_m = 1174.0;
  double controller_damping_n_s_per_m = 77.9;
};

/// Normal speed [m/s] of the quintic approach ζ before its end.
double quintic_approach_speed(double zeta_m, double standoff_m, double approach_time_s) noexcept;

/// Peak contact force [N] of the 1-DOF impact (fine step h_s, continuous
/// spring k of `contact`, loading branch until the first separation or
/// t_end_s). Setup/test use.
double impact_peak_force(const ImpactScenario& s, const ContactLawParams& contact, double h_s = 1e-6,
                         double t_end_s = 0.3) noexcept;

}  // namespace hil::plant
