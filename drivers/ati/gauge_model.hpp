// Strain-gauge model of the emulated transducer: the board's calibration
// matrix C (float32, as sent by MATRIX_ROW), counts per unit, unit codes
// and per-gauge zero offsets.
//
//   board convention (ATI manual §10):  w_units · counts = C · (sg − bias)
//   emulator (inverse):                  sg = round(C⁻¹ · (w_units ⊙ counts)) + offset (+ noise)
//   with w_units = w_SI ⊘ unit (N or N·m per force/torque unit) and counts =
//   [cpf cpf cpf cpt cpt cpt].
#pragma once

#include <Eigen/Dense>

#include "drivers/ati/protocol.hpp"
#include "drivers/ati/wrench.hpp"

namespace hil::ati {

using Matrix6f = Eigen::Matrix<float, 6, 6>;
using Matrix6d = Eigen::Matrix<double, 6, 6>;
using Vector6d = Eigen::Matrix<double, 6, 1>;

class GaugeModel {
 public:
  /// Throws AtiConfigError if C is singular/ill-conditioned (condition >
  /// 1e6), a count is 0 or a unit code is unknown.
  GaugeModel(const Matrix6f& calibration, CountsPerUnit counts, UnitCodes units,
             const Vector6d& offset_counts);

  /// A Mini45-class 6-axis transducer (our invention, documented in
  /// docs/ati-protocol.md): three spokes at 0°, 120°, 240°, each with a
  /// tangential gauge (Fx/Fy along the spoke's tangent, Tz) and a vertical
  /// gauge (Fz, moment about the tangent), 3 % deterministic cross-talk.
  /// Sensitivity 18 counts/N and 200 counts/(N·m): ±660 N / ±60 N·m on one
  /// axis gives about ±12,000 counts per gauge, all axes at full scale at
  /// once about ±30,000, inside i16. Resolution ≈ 0.06 N, 0.005 N·m.
  /// Counts per unit 1,000,000 / 1,000,000, units N and N-m, gauge offsets
  /// of a few hundred counts.
  static GaugeModel mini45_like();

  const Matrix6f& calibration() const { return calibration_; }
  const CountsPerUnit& counts() const { return counts_; }
  const UnitCodes& units() const { return units_; }
  const Vector6d& offset_counts() const { return offset_counts_; }

  /// Gauge values before rounding, noise and clamping: C⁻¹·(w_units ⊙
  /// counts) + offset. Allocation-free; may run in the cycle.
  Vector6d ideal_gauges(const Wrench& wrench_sensor_frame) const;

  /// The master's conversion matrix K = diag(unit/counts)·C (SI per gauge
  /// count), so that w_SI = K·(sg − bias).
  static Matrix6d si_matrix(const Matrix6f& calibration, CountsPerUnit counts, UnitCodes units);

 private:
  Matrix6f calibration_;
  CountsPerUnit counts_;
  UnitCodes units_;
  Vector6d offset_counts_;
  Matrix6d gauges_per_si_;  // (diag(unit/counts)·C)⁻¹
};

}  // namespace hil::ati
