#include "plant/material_profile.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <ostream>

#include "plant/plant_error.hpp"

namespace hil::plant {

MaterialProfile::MaterialProfile(double s0_m, double resolution_m, std::vector<double> heights_m,
                                 RemovalModel removal)
    : s0_(s0_m), ds_(resolution_m), h0_(std::move(heights_m)), removal_(removal) {
  if (!(ds_ > 0.0 && std::isfinite(ds_)))
    throw PlantConfigError("process.resolution_m: must be > 0 (got " + std::to_string(ds_) + ")");
  if (!std::isfinite(s0_)) throw PlantConfigError("process.profile_x0_m: must be finite");
  for (std::size_t i = 0; i < h0_.size(); ++i)
    if (!(h0_[i] >= 0.0 && std::isfinite(h0_[i])))
      throw PlantConfigError("process.profile_m[" + std::to_string(i) + "]: heights must be >= 0 (got " +
                             std::to_string(h0_[i]) + ")");
  h_ = h0_;
  worked_.assign(h0_.size(), false);
  a_.assign(h0_.size(), 0.0);
}

double MaterialProfile::height_at(double s) const noexcept {
  if (h_.empty()) return 0.0;
  const double u = (s - s0_) / ds_ - 0.5;  // index coordinate of cell centres
  const double n = static_cast<double>(h_.size());
  if (u < -0.5 || u > n - 0.5) return 0.0;
  if (u <= 0.0) return h_.front();
  if (u >= n - 1.0) return h_.back();
  const auto i = static_cast<std::size_t>(u);
  const double f = u - static_cast<double>(i);
  return (1.0 - f) * h_[i] + f * h_[i + 1];
}

double MaterialProfile::depth_of_cut(double s, double x, double r, double v_t) const noexcept {
  const double h = height_at(v_t >= 0.0 ? s + r : s - r);  // the leading edge, still uncut
  return std::clamp(x + h, 0.0, h);
}

double MaterialProfile::cut(double s, double x, double r, bool working) noexcept {
  if (h_.empty()) return 0.0;
  const double lo = (s - r - s0_) / ds_ - 0.5, hi = (s + r - s0_) / ds_ - 0.5;
  const double n = static_cast<double>(h_.size());
  if (hi < 0.0 || lo > n - 1.0) return 0.0;
  const auto i0 = static_cast<std::size_t>(std::max(0.0, std::ceil(lo)));
  const auto i1 = static_cast<std::size_t>(std::min(n - 1.0, std::floor(hi)));
  double removed = 0.0;
  for (std::size_t i = i0; i <= i1; ++i) {
    const double ds = cell_centre_m(i) - s;
    const double under = r * r - ds * ds;
    if (under < 0.0) continue;
    const double envelope = x - r + std::sqrt(under);  // tool depth below the base surface at s_i
    if (working) worked_[i] = true;
    const double keep = std::max(0.0, -envelope);
    if (h_[i] > keep) {
      removed += (h_[i] - keep) * ds_;
      h_[i] = keep;
    }
  }
  removed_area_ += removed;
  return removed;
}

bool MaterialProfile::covers(double s) const noexcept {
  return !h_.empty() && s >= s0_ && s <= s0_ + static_cast<double>(h_.size()) * ds_;
}

double MaterialProfile::grind_chamfer(double s, double r, double volume_m3) noexcept {
  if (!covers(s) || !(volume_m3 > 0.0)) return 0.0;
  const double n = static_cast<double>(h_.size());
  // The cells with centres under the footprint |s_i − s| < r (contiguous).
  const double lo = std::ceil((s - r - s0_) / ds_ - 0.5), hi = std::floor((s + r - s0_) / ds_ - 0.5);
  std::size_t first = 0, count = 0;
  if (hi >= 0.0 && lo <= n - 1.0) {
    const auto i0 = static_cast<std::size_t>(std::max(0.0, lo));
    const auto i1 = static_cast<std::size_t>(std::min(n - 1.0, hi));
    for (std::size_t i = i0; i <= i1; ++i)
      if (std::abs(cell_centre_m(i) - s) < r) {
        if (count == 0) first = i;
        ++count;
      }
  }
  if (count == 0) {  // no centre under the footprint: the nearest cell
    first = static_cast<std::size_t>(std::clamp(std::floor((s - s0_) / ds_), 0.0, n - 1.0));
    count = 1;
  }
  const double dA = volume_m3 / (static_cast<double>(count) * ds_);
  for (std::size_t i = first; i < first + count; ++i) {
    a_[i] += dA;
    const double h = h0_[i] - std::sqrt(2.0 * a_[i]);  // 45° chamfer: A = w²/2
    removed_area_ += (h_[i] - h) * ds_;
    h_[i] = h;
    worked_[i] = true;
  }
  chamfer_volume_ += volume_m3;
  return volume_m3;
}

double MaterialProfile::chamfer_leg_at(double s) const noexcept {
  if (!covers(s)) return 0.0;
  const double n = static_cast<double>(h_.size());
  const auto i = static_cast<std::size_t>(std::clamp(std::floor((s - s0_) / ds_), 0.0, n - 1.0));
  return std::sqrt(2.0 * a_[i]);
}

void MaterialProfile::write_csv(std::ostream& out, double target_height_m, double width_m) const {
  const bool chamfer = removal_ == RemovalModel::kGrindingEnergy;
  out << "x_m,initial_height_m,final_height_m,target_height_m,worked,width_m" << (chamfer ? ",removed_area_m2" : "")
      << '\n';
  out << std::setprecision(12);
  for (std::size_t i = 0; i < h_.size(); ++i) {
    out << cell_centre_m(i) << ',' << h0_[i] << ',' << h_[i] << ',' << target_height_m << ','
        << (worked_[i] ? 1 : 0) << ',' << width_m;
    if (chamfer) out << ',' << a_[i];
    out << '\n';
  }
}

void MaterialProfile::write_csv(const std::string& path, double target_height_m, double width_m) const {
  std::ofstream f(path);
  if (!f) throw PlantError("cannot write the profile CSV " + path);
  write_csv(f, target_height_m, width_m);
  if (!f) throw PlantError("writing the profile CSV " + path + " failed");
}

}  // namespace hil::plant
