// The elastic-joint cell's gain preconditions (Barasuol et al. Sec. 5) as
// `hil gains` shows them and `hil run` enforces them, from the scenario's
// controller configuration (hil/controller/elastic_law_config.hpp), no bus:
//  - the eigenvalues of A (Eq. 30–31) at the worst cutting depth δ̄, per
//    motion (concordant, discordant) at the feed direction β where that
//    motion's largest real part is (a sweep of β), split into A1 (the
//    Cartesian impedance with the process, Eq. 33–38) and A2 (the rotor
//    loops, Eq. 32), plus the closed forms of Eq. 37–38, and the verdict of
//    control::PreconditionReport;
//  - a map: two gains swept over ranges, the verdict and the closed forms
//    per cell (CSV; tools/plot_gains.py draws the stability region);
//  - the refusal `hil run` gives a scenario whose gains fail.
// Setup-path code (allocates); throws control::ConfigError on bad options.
#pragma once

#include <array>
#include <string>
#include <vector>

#include "control/elastic_gain_preconditions.hpp"
#include "hil/controller/elastic_cell_config.hpp"

namespace hil::runner {

/// Feed directions β of the sweep in [0, 2π) (every 5°).
inline constexpr int kGainBetaSteps = 72;

/// A's eigenvalues for one motion at its worst β.
struct MotionEigenvalues {
  hil::control::CuttingMotion motion = hil::control::CuttingMotion::kConcordant;
  double beta_rad = 0.0;                              ///< where the largest real part is
  std::array<hil::control::Complex, 8> eigenvalues{};  ///< sorted: A1's four (by real part, descending), then A2's
  std::array<bool, 8> impedance{};                     ///< true: A1 (x̃), false: A2 (z̃, Eq. 32)
  double max_real_part = 0.0;
};

struct GainTable {
  hil::control::PreconditionReport report;      ///< the verdict (every β, Eq. 37–38)
  std::array<MotionEigenvalues, 2> motions{};   ///< concordant, discordant
  double damping_threshold_n_s_m = 0.0;         ///< c_A δ̄ cos α: Eq. 37–38 need D_m above it, each axis
};

/// The table for `cfg` (gains, process, δ̄; the coupling at the path start).
GainTable compute_gain_table(const hil::controller::ElasticCellConfig& cfg);
/// The table as text: the settings, A's eigenvalues per motion, the
/// closed forms of Eq. 37–38, and as the last line the verdict
/// "stable: yes|no (max real part X ...)". Ends with a newline.
std::string gain_table_text(const hil::controller::ElasticCellConfig& cfg, const GainTable& table);

// ---- the map -------------------------------------------------------------

/// One swept axis: KEY (gain_map_keys()), from min to max in `steps` values.
struct GainAxis {
  std::string key;
  double min = 0.0, max = 0.0;
  int steps = 0;
};

struct GainMapOptions {
  GainAxis x{"d_m", 500.0, 4000.0, 36};
  GainAxis y{"k_m", 5000.0, 40000.0, 36};
};

/// The keys a map can sweep: b_m, d_m, k_m (both axes), b_m_x, b_m_y,
/// d_m_x, d_m_y, k_m_x, k_m_y, k_d, k_p (both joints), depth_max_m,
/// cutting_coefficient, alpha_deg.
const std::vector<std::string>& gain_map_keys();
/// `cfg` with `key` set to `value`. Throws control::ConfigError for an unknown key.
hil::controller::ElasticCellConfig with_gain(hil::controller::ElasticCellConfig cfg, const std::string& key,
                                             double value);

struct GainMapCell {
  double x = 0.0, y = 0.0;
  bool stable = false;      ///< the verdict (every β of A and Eq. 37–38)
  bool eq37_ok = false;     ///< all four Eq. 37 checks (x axis)
  bool eq38_ok = false;     ///< all four Eq. 38 checks (y axis)
  double max_real_part = 0.0;
  hil::control::CuttingMotion worst_motion = hil::control::CuttingMotion::kConcordant;
};

struct GainMap {
  GainMapOptions options;
  std::vector<GainMapCell> cells;  ///< x fastest
  int stable_cells = 0;
};

/// Throws control::ConfigError for an unknown key, steps < 2, min >= max or
/// a value the gains refuse (<= 0).
GainMap compute_gain_map(const hil::controller::ElasticCellConfig& cfg, const GainMapOptions& options);
/// gain_map.csv: <x key>,<y key>,stable,eq37_ok,eq38_ok,max_real_part_1_s,worst_motion.
std::string gain_map_csv(const GainMap& map);

// ---- hil run -------------------------------------------------------------

/// Empty when `cfg`'s gains meet the preconditions; else the refusal: the
/// eigenvalue and the condition (Eq. 37/38) it breaks, how to fix it and
/// `--force`.
std::string gain_refusal(const hil::controller::ElasticCellConfig& cfg, const std::string& source);

}  // namespace hil::runner
