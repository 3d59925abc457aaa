// The weld bead of Barasuol et al., Table 2 / Fig. 4b: a strip of solder on
// a plane, projected on the robot's work plane as a trapezoid with ripples.
// It becomes the initial stock profile (MaterialProfile, process.profile_m)
// of the cell: process.bead = "barasuol" with the Table 2 values below,
// each overridable by its [process] key (docs/scenarios.md).
//
// Along the edge coordinate s (s = pᵀt, t the feed direction; s = x for the
// default workpiece normal (0, −1), s = −x for n = (0, 1)):
//   T(s) = H min(1, (s − x0)/F, (x0 + L − s)/F)        the trapezoid (F = 0: a rectangle)
//   R(s) = H − A (1 − cos(2π (s − x0)/λ))              the rippled top
//   h(s) = max(0, min(T(s), R(s)))  on [x0, x0 + L], 0 elsewhere
// Readings (docs/elastic.md, "Plant"): the height H is the crest's, the
// ripples hang below it (H − 2A .. H), so Eq. 40's "profile height −
// remaining height" (10 − 1 = 9 mm) is the largest depth of cut; the 0.25 m
// length includes the flanks; the flank width F is not in the paper (10 mm,
// a 45° flank for the 10 mm bead, one ripple wavelength so the first crest
// tops the flank); a crest sits at x0 + kλ.
#pragma once

#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace hil::plant {

struct WeldBead {
  double x0_m = 0.15;                  ///< x_E0: where the bead starts (edge coordinate s)
  double length_m = 0.25;              ///< along s, flanks included
  double height_m = 0.010;             ///< H, the crests' height above the plane
  double flank_m = 0.010;              ///< F, width of each sloping flank (not in the paper)
  double ripple_wavelength_m = 0.010;  ///< λ_cs
  double ripple_amplitude_m = 0.003;   ///< A_cs (half the crest-to-trough height)

  /// h(s) [m] of the header. Cycle-safe.
  double height_at(double s_m) const noexcept;
  /// The heights at the cell centres x0 + (i + ½) ds, i < round(L / ds):
  /// process.profile_m with profile_x0_m = x0. Setup path.
  std::vector<double> cells(double resolution_m) const;
  /// The first bad value: its [process] key (e.g. "bead_length_m") and why;
  /// nullopt if all are good. Setup path.
  std::optional<std::pair<std::string, std::string>> problem() const;
  /// Throws PlantConfigError("process.<key>: <why>") for problem().
  void validate() const;
};

}  // namespace hil::plant
