// The elastic-joint cell's controller settings (robot.model = "elastic2link",
// Barasuol, De Pieri & Barreto): the law's configuration and the process
// values its gain preconditions are checked with. Read by
// elastic_law_config.hpp; keys and defaults: docs/scenarios.md.
#pragma once

#include <cmath>

#include "control/elastic_gain_preconditions.hpp"
#include "control/elastic_impedance_law.hpp"

namespace hil::controller {

/// The paper's task (Sec. 6) as the law's defaults: Table 1 model, Table 5
/// gains, K_D = 400, K_P = 40 000 (docs/elastic.md), and a line from
/// (0.12, 0) to (0.42, 0) m at 20 mm/s (y_d = 0 as the paper's Sec. 6; the
/// bead of Table 2 spans x = 0.15..0.40 m, so the 0.5 s ramp, 5 mm long,
/// ends 25 mm before the contact: the feed is constant when it starts).
inline hil::control::ElasticImpedanceLawConfig elastic_task_law() {
  hil::control::ElasticImpedanceLawConfig c;
  c.path_start_m = hil::control::Vector2(0.12, 0.0);
  c.path_end_m = hil::control::Vector2(0.42, 0.0);
  c.cruise_speed_m_s = 0.02;
  c.ramp_s = 0.5;
  return c;
}

struct ElasticCellConfig {
  hil::control::ElasticImpedanceLawConfig law = elastic_task_law();  ///< I.C. / I.C.R.M., gains, model, path
  /// c_A, α (the plant's [process] keys) and the worst depth δ̄ the gains
  /// are designed for (Eq. 40; defaults 2.2222e5 N·s/m², 30°, 9 mm).
  hil::control::CuttingProcess process;
  /// The scenario's motion ([process] movement, the plant's key); the
  /// preconditions cover both.
  hil::control::CuttingMotion movement = hil::control::CuttingMotion::kConcordant;
  double f_d_n = 40.0;                                  ///< F_d, the task's resultant cutting force (Table 3)
  double f_td_n = f_d_n * std::cos(process.alpha_rad);  ///< F_td = F_d cos α = 34.6 N (Eq. 42), set by the reader
  double f_nd_n = f_d_n * std::sin(process.alpha_rad);  ///< F_nd = F_d sin α = 20.0 N (Eq. 42), set by the reader
};

}  // namespace hil::controller
