// The 12-bit A/D converter of the emulated CiA 401 analogue input module.
//
// Bipolar input range ±full_scale_v (default ±10 V), two's-complement code
//   code = clamp(round(v / full_scale_v · 2048), −2048, +2047)
// so one count is full_scale_v / 2048 (4.883 mV at ±10 V). CiA 401 object
// 0x6401 (INTEGER16) carries the code LEFT-justified: value = code · 16
// (the 4 low bits are 0), so a 16-bit master reads the full range without
// knowing the converter's resolution; code = value >> 4 (arithmetic).
// The rails are code −2048 (value −32768) and +2047 (value +32752).
#pragma once

#include <cstdint>

#include "drivers/canopen/common.hpp"

namespace hil::cia401 {

inline constexpr int kAdcBits = 12;
inline constexpr std::int16_t kAdcCodeMin = -2048;  ///< lower rail
inline constexpr std::int16_t kAdcCodeMax = 2047;   ///< upper rail
inline constexpr int kLeftJustifyShift = 16 - kAdcBits;  ///< 4

/// 0x6401 value of an A/D code (left-justified; code clamped to 12 bits
/// first). Never throws; cycle-safe.
std::int16_t object_value_from_code(std::int16_t code) noexcept;
/// A/D code of a 0x6401 value (arithmetic shift right by 4; the 4 low bits
/// are dropped). Never throws; cycle-safe.
std::int16_t code_from_object_value(std::int16_t value) noexcept;

struct AdcConfig {
  double full_scale_v = 10.0;  ///< input range ±full_scale_v, V

  /// Throws canopen::CanopenError unless full_scale_v is finite and > 0.
  void validate() const;
};

class AdcModel {
 public:
  /// Throws canopen::CanopenError from config.validate().
  explicit AdcModel(AdcConfig config = {});

  /// The code of input voltage `v` (V): quantised to the nearest count and
  /// clamped to the rails; +inf gives +2047, −inf and NaN (an open input)
  /// −2048. Never throws; cycle-safe.
  std::int16_t code(double v) const noexcept;
  /// Volts of one count (full_scale_v / 2048).
  double volts_per_count() const noexcept { return config_.full_scale_v / 2048.0; }
  const AdcConfig& config() const { return config_; }

 private:
  AdcConfig config_;
};

}  // namespace hil::cia401
