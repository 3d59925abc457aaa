#include "drivers/ati/gauge_model.hpp"

#include <cmath>

#include "drivers/ati/ati_error.hpp"

namespace hil::ati {

Matrix6d GaugeModel::si_matrix(const Matrix6f& calibration, CountsPerUnit counts, UnitCodes units) {
  const auto fu = force_unit_in_newton(units.force);
  const auto tu = torque_unit_in_newton_metre(units.torque);
  if (!fu) throw AtiConfigError("unknown ATI force unit code " + std::to_string(units.force) + " (1..6)");
  if (!tu) throw AtiConfigError("unknown ATI torque unit code " + std::to_string(units.torque) + " (1..6)");
  if (counts.counts_per_force == 0 || counts.counts_per_torque == 0)
    throw AtiConfigError("ATI counts per unit must be > 0 (got force " +
                         std::to_string(counts.counts_per_force) + ", torque " +
                         std::to_string(counts.counts_per_torque) + ")");
  Matrix6d k = calibration.cast<double>();
  k.topRows<3>() *= *fu / counts.counts_per_force;
  k.bottomRows<3>() *= *tu / counts.counts_per_torque;
  return k;
}

GaugeModel::GaugeModel(const Matrix6f& calibration, CountsPerUnit counts, UnitCodes units,
                       const Vector6d& offset_counts)
    : calibration_(calibration), counts_(counts), units_(units), offset_counts_(offset_counts) {
  const Matrix6d k = si_matrix(calibration, counts, units);
  Eigen::JacobiSVD<Matrix6d> svd(k);
  const auto& s = svd.singularValues();
  if (!(s(5) > 0.0) || s(0) / s(5) > 1e6)
    throw AtiConfigError("ATI calibration matrix is singular or ill-conditioned (condition number " +
                         std::to_string(s(5) > 0.0 ? s(0) / s(5) : INFINITY) + ")");
  gauges_per_si_ = k.inverse();
}

Vector6d GaugeModel::ideal_gauges(const Wrench& w) const {
  return gauges_per_si_ * w.as_vector() + offset_counts_;
}

GaugeModel GaugeModel::mini45_like() {
  constexpr double kPi = 3.14159265358979323846;
  constexpr double a = 18.0;   // counts per N (in-plane force, tangential gauge)
  constexpr double b = 200.0;  // counts per N·m (Tz on tangential gauge)
  constexpr double c = 18.0;   // counts per N (Fz on vertical gauge)
  constexpr double d = 200.0;  // counts per N·m (Tx/Ty on vertical gauge)
  // S: gauges per SI unit, row = gauge, column = Fx Fy Fz Tx Ty Tz.
  Matrix6d s = Matrix6d::Zero();
  for (int k = 0; k < 3; ++k) {
    const double phi = 2.0 * kPi * k / 3.0;
    const double tx = -std::sin(phi), ty = std::cos(phi);  // spoke tangent
    s.row(2 * k) << a * tx, a * ty, 0.0, 0.0, 0.0, b;
    s.row(2 * k + 1) << 0.0, 0.0, c, d * tx, d * ty, 0.0;
  }
  const double col_scale[6] = {a, a, c, d, d, b};
  for (int i = 0; i < 6; ++i)
    for (int j = 0; j < 6; ++j) s(i, j) += 0.03 * col_scale[j] * std::sin(1.0 + 1.7 * i + 2.3 * j);
  const CountsPerUnit counts{1'000'000, 1'000'000};
  Matrix6d c_units = s.inverse();  // SI per gauge count (N and N-m are the units)
  c_units.topRows<3>() *= counts.counts_per_force;
  c_units.bottomRows<3>() *= counts.counts_per_torque;
  Vector6d offsets;
  offsets << 312.0, -145.0, 87.0, -410.0, 256.0, -33.0;
  return GaugeModel(c_units.cast<float>(), counts, UnitCodes{2, 3}, offsets);
}

}  // namespace hil::ati
