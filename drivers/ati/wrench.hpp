// A force/torque sample in SI units and the raw strain-gauge vector.
#pragma once

#include <array>
#include <cstdint>

#include <Eigen/Core>

namespace hil::ati {

/// Wrench expressed in the sensor frame S: force in N, torque in N·m
/// (about the sensor origin). Plain data; used by the device (input) and the
/// master (output).
struct Wrench {
  Eigen::Vector3d force_n = Eigen::Vector3d::Zero();    ///< Fx, Fy, Fz in N
  Eigen::Vector3d torque_nm = Eigen::Vector3d::Zero();  ///< Tx, Ty, Tz in N·m

  /// [Fx Fy Fz Tx Ty Tz] (N, N·m), the order of the calibration matrix rows.
  Eigen::Matrix<double, 6, 1> as_vector() const {
    Eigen::Matrix<double, 6, 1> v;
    v << force_n, torque_nm;
    return v;
  }
  static Wrench from_vector(const Eigen::Matrix<double, 6, 1>& v) {
    return Wrench{v.head<3>(), v.tail<3>()};
  }
};

/// Strain-gauge readings sg0..sg5 in gauge counts (already reordered from
/// the wire order sg0, sg2, sg4 / sg1, sg3, sg5).
using Gauges = std::array<std::int16_t, 6>;

}  // namespace hil::ati
