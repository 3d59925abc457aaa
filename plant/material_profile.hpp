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
#pragma once

#include <cstddef>
#include <iosfwd>
#include <string>
#include <vector>

namespace hil::plant {

class MaterialProfile {
 public:
  /// Cells of width resolution_m starting at s0_m with heights_m (>= 0).
  /// Empty heights = no stock. Throws PlantConfigError for a non-positive
  /// resolution or a negative/non-finite height (naming its index).
  MaterialProfile(double s0_m, double resolution_m, std::vector<double> heights_m);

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

  std::size_t size() const noexcept { return h_.size(); }
  double s0_m() const noexcept { return s0_; }
  double resolution_m() const noexcept { return ds_; }
  double cell_centre_m(std::size_t i) const noexcept { return s0_ + (static_cast<double>(i) + 0.5) * ds_; }
  const std::vector<double>& initial_heights_m() const noexcept { return h0_; }
  const std::vector<double>& heights_m() const noexcept { return h_; }
  const std::vector<bool>& worked() const noexcept { return worked_; }
  /// Removed cross-section Σ (h0 − h) ds [m²].
  double removed_area_m2() const noexcept { return removed_area_; }

  /// CSV with columns x_m, initial_height_m, final_height_m, target_height_m,
  /// worked, width_m (one row per cell). Setup path; throws PlantError when
  /// the file cannot be written.
  void write_csv(const std::string& path, double target_height_m, double width_m) const;
  void write_csv(std::ostream& out, double target_height_m, double width_m) const;

 private:
  double s0_;
  double ds_;
  std::vector<double> h0_;
  std::vector<double> h_;
  std::vector<bool> worked_;
  double removed_area_ = 0.0;
};

}  // namespace hil::plant
