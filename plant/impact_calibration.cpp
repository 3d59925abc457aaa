#include "plant/impact_calibration.hpp"

#include <algorithm>
#include <cmath>

namespace hil::plant {

double quintic_approach_speed(double zeta, double d, double T) noexcept {
  if (!(zeta > 0.0) || !(d > 0.0) || !(T > 0.0)) return 0.0;
  if (zeta >= d) return 0.0;
  // s(τ) = 10τ³ − 15τ⁴ + 6τ⁵; find τ with d (1 − s) = ζ.
  double lo = 0.0, hi = 1.0;
  for (int i = 0; i < 200; ++i) {
    const double m = 0.5 * (lo + hi);
    const double sm = m * m * m * (10.0 - 15.0 * m + 6.0 * m * m);
    (d * (1.0 - sm) > zeta ? lo : hi) = m;
  }
  const double t = 0.5 * (lo + hi);
  return d * 30.0 * t * t * (1.0 - t) * (1.0 - t) / T;
}

double impact_peak_force(const ImpactScenario& s, const ContactLawParams& c, double h, double t_end) noexcept {
  const double k = c.stiffness_n_per_m, m = s.effective_mass_kg;
  double x = 0.0, peak = 0.0;
  double u = s.approach_speed_m_s >= 0.0 ? s.approach_speed_m_s
                                         : quintic_approach_speed(s.zeta_m, s.standoff_m, s.approach_time_s);
  for (double t = 0.0; t < t_end; t += h) {
    const double F = std::max(0.0, k * x);
    const double push = s.pressing_force_n + s.controller_stiffness_n_per_m * (s.zeta_m - x) -
                        s.controller_damping_n_s_per_m * u;
    u += h * (push - F) / m;  // semi-implicit Euler, h << contact period
    x += h * u;
    peak = std::max(peak, F);
  }
  return peak;
}

}  // namespace hil::plant
