#include "drivers/ati/gauge_model.hpp"

#include <gtest/gtest.h>

#include "drivers/ati/ati_error.hpp"

using namespace hil::ati;

namespace {
Wrench w(double fx, double fy, double fz, double tx, double ty, double tz) {
  return Wrench{Eigen::Vector3d(fx, fy, fz), Eigen::Vector3d(tx, ty, tz)};
}
}  // namespace

TEST(AtiGaugeModel, Mini45LikeFullScaleFitsSixteenBitGauges) {
  const auto m = GaugeModel::mini45_like();
  // Every sign combination of ±660 N, ±60 N·m on all six axes at once.
  double worst = 0.0;
  for (int signs = 0; signs < 64; ++signs) {
    Eigen::Matrix<double, 6, 1> v;
    for (int i = 0; i < 6; ++i) v(i) = ((signs >> i) & 1 ? -1.0 : 1.0) * (i < 3 ? 660.0 : 60.0);
    worst = std::max(worst, m.ideal_gauges(Wrench::from_vector(v)).cwiseAbs().maxCoeff());
  }
  EXPECT_LT(worst, 32767.0);
  // One axis at full scale uses a good part of the range (resolution).
  const double fx = (m.ideal_gauges(w(660, 0, 0, 0, 0, 0)) - m.offset_counts()).cwiseAbs().maxCoeff();
  const double tz = (m.ideal_gauges(w(0, 0, 0, 0, 0, 60)) - m.offset_counts()).cwiseAbs().maxCoeff();
  EXPECT_GT(fx, 8000.0);
  EXPECT_GT(tz, 8000.0);
}

TEST(AtiGaugeModel, BoardFormulaInvertsTheGaugeModel) {
  // K·(ideal − offset) must give back the wrench (no rounding here).
  const auto m = GaugeModel::mini45_like();
  const Matrix6d k = GaugeModel::si_matrix(m.calibration(), m.counts(), m.units());
  const Wrench in = w(12.5, -300.0, 640.0, 1.25, -33.0, 59.0);
  const Vector6d out = k * (m.ideal_gauges(in) - m.offset_counts());
  EXPECT_LT((out - in.as_vector()).cwiseAbs().maxCoeff(), 1e-6);
}

TEST(AtiGaugeModel, SiMatrixAppliesCountsAndUnitsPerRow) {
  Matrix6f c = Matrix6f::Identity() * 1000.0f;
  const Matrix6d k = GaugeModel::si_matrix(c, {500, 250}, {1, 1});  // lbf, lbf-in
  EXPECT_NEAR(k(0, 0), 1000.0 / 500.0 * 4.4482216152605, 1e-9);
  EXPECT_NEAR(k(5, 5), 1000.0 / 250.0 * 0.112984829027617, 1e-12);
}

TEST(AtiGaugeModel, SingularCalibrationIsRefused) {
  Matrix6f c = Matrix6f::Identity();
  c.row(5).setZero();
  EXPECT_THROW(GaugeModel(c, {1, 1}, {2, 3}, Vector6d::Zero()), AtiConfigError);
  EXPECT_THROW(GaugeModel(Matrix6f::Identity(), {0, 1}, {2, 3}, Vector6d::Zero()), AtiConfigError);
  EXPECT_THROW(GaugeModel(Matrix6f::Identity(), {1, 1}, {9, 3}, Vector6d::Zero()), AtiConfigError);
}
