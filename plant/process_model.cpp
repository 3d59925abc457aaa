#include "plant/process_model.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "plant/plant_error.hpp"

namespace hil::plant {

void ProcessParams::validate() const {
  if (!std::isfinite(xi)) throw PlantConfigError("process.xi: must be finite");
  if (!(cutting_coefficient_n_s_per_m2 >= 0.0 && std::isfinite(cutting_coefficient_n_s_per_m2)))
    throw PlantConfigError("process.cutting_coefficient_n_s_per_m2: must be >= 0 (got " +
                           std::to_string(cutting_coefficient_n_s_per_m2) + ")");
  if (!(alpha_rad >= 0.0 && alpha_rad <= 1.5707963267948966))
    throw PlantConfigError("process.alpha_rad: must be in [0, π/2] (got " + std::to_string(alpha_rad) + ")");
}

ProcessForce grinding_force(const ProcessParams& p, double f_n) noexcept {
  ProcessForce f;
  f.tangential_n = -p.xi * std::max(f_n, 0.0);  // Eq. 17 with t_P = −t: F = ξ f_n t_P = −ξ f_n t
  return f;
}

ProcessForce process_force(const ProcessParams& p, double delta, double v_t, double f_n) noexcept {
  ProcessForce f;
  if (!(delta > 0.0)) return f;
  switch (p.kind) {
    case ProcessKind::kNone:
      break;
    case ProcessKind::kGrinding:
      f = grinding_force(p, f_n);
      break;
    case ProcessKind::kCutting: {
      const double Fc = p.cutting_coefficient_n_s_per_m2 * delta * std::abs(v_t);  // Eq. 18–19
      const double sgn = p.movement == CuttingMovement::kConcordant ? 1.0 : -1.0;
      // Along the feed (concordant) or against it: the feed's own direction
      // on t, so a pass along −t is cut as one along +t (the Pagilla edge's
      // feed is +t).
      const double feed = v_t < 0.0 ? -1.0 : 1.0;
      f.tangential_n = feed * sgn * Fc * std::cos(p.alpha_rad);  // Eq. 21
      f.normal_n = sgn * Fc * std::sin(p.alpha_rad);
      break;
    }
  }
  return f;
}

}  // namespace hil::plant
