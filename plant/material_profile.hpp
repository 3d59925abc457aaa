// The machining allowance (burr or chamfer stock) along the workpiece edge,
// as a height profile h(s) >= 0 standing out of the base surface toward the
// robot (along the outward normal n), sampled every `resolution` along the
// edge coordinate s (s = x for docs/cells/pagilla.md's surface, whose tangent is +x).
//
// Removal: where the tool passes, the stock above the tool's envelope is
// removed geometrically (a disc of radius r centred at depth x_c below... see
// cut()); the finished profile is what is left. Depth of cut for the process
// models: the stock the tool's deepest point is below, read at the tool's
// leading edge in the direction of the feed velocity v_t along t, where the
// material is still uncut: s_l = s + r for v_t >= 0, s − r for v_t < 0,
//   δ = clamp(x + h(s_l), 0, h(s_l))
// with x the tool's penetration of the base surface (negative in free space).
//
// Chamfer removal (removal = "grinding_energy", plant/removal_model.hpp):
// there is no stock off the surface; the wheel grinds the edge's corner at
// 45°. Each cell accumulates the removed cross-section A_i [m²] (across the
// edge) the grinding power allows; its chamfer leg is w_i = √(2 A_i) (a 45°
// chamfer with leg w has the area w²/2) and its height h0_i − w_i, which goes
// below 0. The removed volume is Σ A_i ds (grind_chamfer()).
#pragma once

#include <cstddef>
#include <iosfwd>
#include <string>
#include <vector>

#include "plant/removal_model.hpp"

namespace hil::plant {

class MaterialProfile {
 public:
  /// Cells of width resolution_m starting at s0_m with initial heights_m
  /// (>= 0), removed by `removal` (cut() for kGeometric, grind_chamfer() for
  /// kGrindingEnergy). Empty heights = no stock. Throws PlantConfigError for
  /// a non-positive resolution or a negative/non-finite initial height
  /// (naming its index).
  MaterialProfile(double s0_m, double resolution_m, std::vector<double> heights_m,
                  RemovalModel removal = RemovalModel::kGeometric);

  /// Height [m] at s by linear interpolation of the cell centres; 0 outside.
  double height_at(double s_m) const noexcept;

  /// Depth of cut [m] for a tool of radius r_m with centre at edge position
  /// s_m and base penetration x_m moving with feed velocity v_t [m/s] along
  /// t: the stock at the leading edge s + r (v_t >= 0) or s − r (v_t < 0),
  /// see the header. Cycle-safe.
  double depth_of_cut(double s_m, double x_m, double r_m, double feed_velocity_m_s) const noexcept;

  /// Removes the stock above the tool's circular envelope (centre s_m,
  /// penetration x_m, radius r_m): each cell centre s_i with |s_i − s| < r
  /// keeps at most max(0, −(x − r + √(r² − (s_i − s)²))). Marks the cells
  /// under the tool as worked when `working` (in contact with material or
  /// the base). Returns the removed cross-section area [m²]. Cycle-safe.
  double cut(double s_m, double x_m, double r_m, bool working) noexcept;

  /// Whether the edge position s_m lies on the profile's cells [s0, s0 + N ds].
  bool covers(double s_m) const noexcept;
  /// 45° chamfer removal (removal = "grinding_energy"): spreads volume_m3
  /// over the k cells under the tool's footprint |s_i − s| < r_m (the cell
  /// nearest s if none) as removed cross-section ΔA_i = V / (k ds), and sets
  /// each such cell's height to h0_i − √(2 A_i) and marks it worked. Nothing
  /// when s is not on the profile (covers()) or V <= 0. Returns the volume
  /// removed [m³]. Cycle-safe.
  double grind_chamfer(double s_m, double r_m, double volume_m3) noexcept;
  /// Removed cross-section A_i [m²] per cell (chamfer removal; zeros else).
  const std::vector<double>& chamfer_area_m2() const noexcept { return a_; }
  /// Chamfer leg √(2 A_i) [m] of the cell nearest s_m on the profile, 0 off it.
  double chamfer_leg_at(double s_m) const noexcept;

  std::size_t size() const noexcept { return h_.size(); }
  double s0_m() const noexcept { return s0_; }
  double resolution_m() const noexcept { return ds_; }
  double cell_centre_m(std::size_t i) const noexcept { return s0_ + (static_cast<double>(i) + 0.5) * ds_; }
  const std::vector<double>& initial_heights_m() const noexcept { return h0_; }
  const std::vector<double>& heights_m() const noexcept { return h_; }
  const std::vector<bool>& worked() const noexcept { return worked_; }
  /// Removed cross-section Σ (h0 − h) ds [m²] (in the plane of the edge).
  double removed_area_m2() const noexcept { return removed_area_; }
  /// Removed volume [m³]: geometric Σ (h0 − h) ds × the sheet thickness
  /// thickness_m; chamfer Σ A_i ds (the chamfer's cross-section is across
  /// the sheet; thickness_m is not used).
  double removed_volume_m3(double thickness_m) const noexcept {
    return removal_ == RemovalModel::kGrindingEnergy ? chamfer_volume_ : removed_area_ * thickness_m;
  }
  RemovalModel removal() const noexcept { return removal_; }

  /// CSV with columns x_m, initial_height_m, final_height_m, target_height_m,
  /// worked, width_m (one row per cell), and for the chamfer removal a last
  /// column removed_area_m2 (A_i; the summary's removed volume is then
  /// Σ A_i dx, hil/lib/metrics.cpp). Setup path; throws PlantError when the
  /// file cannot be written.
  void write_csv(const std::string& path, double target_height_m, double width_m) const;
  void write_csv(std::ostream& out, double target_height_m, double width_m) const;

 private:
  double s0_;
  double ds_;
  std::vector<double> h0_;
  std::vector<double> h_;
  std::vector<bool> worked_;
  std::vector<double> a_;  // chamfer cross-section A_i [m²]
  RemovalModel removal_;
  double removed_area_ = 0.0;
  double chamfer_volume_ = 0.0;
};

}  // namespace hil::plant
