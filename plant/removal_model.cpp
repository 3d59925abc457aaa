#include "plant/removal_model.hpp"

#include <cmath>
#include <numbers>
#include <string>

#include "plant/plant_error.hpp"

namespace hil::plant {
namespace {

void require_positive(const char* key, double v, const char* hint) {
  if (!(v > 0.0 && std::isfinite(v)))
    throw PlantConfigError(std::string("process.") + key + ": must be > 0 (got " + std::to_string(v) + "); " + hint);
}

}  // namespace

double GrindingEnergyParams::surface_speed_m_s() const noexcept {
  return std::numbers::pi * wheel_diameter_m * wheel_speed_rpm / 60.0;
}

double GrindingEnergyParams::removal_rate_m3_per_s(double f_t) const noexcept {
  return std::abs(f_t) * surface_speed_m_s() / specific_energy_j_per_m3;
}

void GrindingEnergyParams::validate() const {
  require_positive("wheel_diameter_m", wheel_diameter_m, "the wheel's diameter in metres (0.016 for 16 mm)");
  require_positive("wheel_speed_rpm", wheel_speed_rpm, "the wheel's speed in revolutions per minute");
  require_positive("specific_energy_j_per_m3", specific_energy_j_per_m3,
                   "the material's specific grinding energy in J/m³ (4.0e10 = 40 J/mm³ for steel)");
}

}  // namespace hil::plant
