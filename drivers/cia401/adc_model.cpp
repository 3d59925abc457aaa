#include "drivers/cia401/adc_model.hpp"

#include <cmath>
#include <string>

namespace hil::cia401 {

namespace {
std::int16_t clamp_code(int code) noexcept {
  if (code < kAdcCodeMin) return kAdcCodeMin;
  if (code > kAdcCodeMax) return kAdcCodeMax;
  return static_cast<std::int16_t>(code);
}
}  // namespace

std::int16_t object_value_from_code(std::int16_t code) noexcept {
  return static_cast<std::int16_t>(clamp_code(code) * (1 << kLeftJustifyShift));
}

std::int16_t code_from_object_value(std::int16_t value) noexcept {
  return static_cast<std::int16_t>(value >> kLeftJustifyShift);
}

void AdcConfig::validate() const {
  if (!std::isfinite(full_scale_v) || full_scale_v <= 0.0) {
    throw canopen::CanopenError("A/D full scale " + std::to_string(full_scale_v) +
                                " V: give a finite positive input range (e.g. 10 for ±10 V)");
  }
}

AdcModel::AdcModel(AdcConfig config) : config_((config.validate(), config)) {}

std::int16_t AdcModel::code(double v) const noexcept {
  if (std::isnan(v)) return kAdcCodeMin;
  const double x = std::round(v / config_.full_scale_v * 2048.0);
  if (x <= kAdcCodeMin) return kAdcCodeMin;
  if (x >= kAdcCodeMax) return kAdcCodeMax;
  return static_cast<std::int16_t>(x);
}

}  // namespace hil::cia401
