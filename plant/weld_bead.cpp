#include "plant/weld_bead.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "drivers/config/toml_section.hpp"
#include "plant/plant_error.hpp"

namespace hil::plant {
namespace {

constexpr double kTwoPi = 6.283185307179586476925;

std::string got(double v) { return " (got " + config::toml_detail::fmt(v) + ")"; }

}  // namespace

double WeldBead::height_at(double s) const noexcept {
  const double u = s - x0_m;
  if (!(u >= 0.0 && u <= length_m)) return 0.0;
  const double H = height_m;
  const double T = flank_m > 0.0 ? H * std::min({1.0, u / flank_m, (length_m - u) / flank_m}) : H;
  const double R = H - ripple_amplitude_m * (1.0 - std::cos(kTwoPi * u / ripple_wavelength_m));
  return std::max(0.0, std::min(T, R));
}

std::vector<double> WeldBead::cells(double ds) const {
  const auto n = static_cast<std::size_t>(std::max<long long>(1, std::llround(length_m / ds)));
  std::vector<double> h(n);
  for (std::size_t i = 0; i < n; ++i) h[i] = height_at(x0_m + (static_cast<double>(i) + 0.5) * ds);
  return h;
}

std::optional<std::pair<std::string, std::string>> WeldBead::problem() const {
  using config::toml_detail::fmt;
  using P = std::pair<std::string, std::string>;
  if (!std::isfinite(x0_m)) return P{"bead_x0_m", "must be finite" + got(x0_m)};
  if (!(std::isfinite(length_m) && length_m > 0.0)) return P{"bead_length_m", "must be > 0" + got(length_m)};
  if (!(std::isfinite(height_m) && height_m > 0.0)) return P{"bead_height_m", "must be > 0" + got(height_m)};
  if (height_m > 0.1)
    return P{"bead_height_m", "is implausible for a weld bead (<= 0.1 m; the unit is metres)" + got(height_m)};
  if (!(std::isfinite(flank_m) && flank_m >= 0.0)) return P{"bead_flank_m", "must be >= 0" + got(flank_m)};
  if (2.0 * flank_m > length_m)
    return P{"bead_flank_m", "two flanks must fit in bead_length_m (" + fmt(length_m) + " m)" + got(flank_m)};
  if (!(std::isfinite(ripple_wavelength_m) && ripple_wavelength_m > 0.0))
    return P{"ripple_wavelength_m", "must be > 0" + got(ripple_wavelength_m)};
  if (!(std::isfinite(ripple_amplitude_m) && ripple_amplitude_m >= 0.0))
    return P{"ripple_amplitude_m", "must be >= 0" + got(ripple_amplitude_m)};
  if (2.0 * ripple_amplitude_m > height_m)
    return P{"ripple_amplitude_m",
             "the troughs (bead_height_m − 2 × amplitude) must stay on or above the plane: at most bead_height_m / 2 = " +
                 fmt(height_m / 2.0) + " m" + got(ripple_amplitude_m)};
  return std::nullopt;
}

void WeldBead::validate() const {
  if (const auto p = problem()) throw PlantConfigError("process." + p->first + ": " + p->second);
}

}  // namespace hil::plant
