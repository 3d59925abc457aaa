#include "hil/controller/drive_torque_check.hpp"

#include <algorithm>

namespace hil::controller {

bool torque_actual_plausible(double tau_actual_nm, std::span<const double> commands_nm, double tolerance_nm) noexcept {
  if (commands_nm.empty()) return true;
  const auto [lo, hi] = std::minmax_element(commands_nm.begin(), commands_nm.end());
  return tau_actual_nm >= *lo - tolerance_nm && tau_actual_nm <= *hi + tolerance_nm;
}

}  // namespace hil::controller
