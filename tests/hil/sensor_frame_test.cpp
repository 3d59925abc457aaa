// hil/controller/sensor_frame.hpp: the sensor's force in the world frame.
#include "hil/controller/sensor_frame.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace hil::controller {
namespace {

TEST(SensorFrame, TheForceTurnsWithLinkTwoAndTheMount) {
  hil::ati::Wrench w;
  w.force_n = Eigen::Vector3d(2.0, 0.0, 7.0);  // along the sensor's x; z is out of the plane
  // q1 + q2 = 60°, mount 30°: the sensor's x points along world y.
  const auto f = wrench_to_world(w, hil::control::Vector2(M_PI / 6, M_PI / 6), M_PI / 6);
  EXPECT_NEAR(f[0], 0.0, 1e-12);
  EXPECT_NEAR(f[1], 2.0, 1e-12);
  w.force_n = Eigen::Vector3d(0.0, 3.0, 0.0);  // sensor y at θ = 0 stays world y
  const auto g = wrench_to_world(w, hil::control::Vector2(0.4, -0.4), 0.0);
  EXPECT_NEAR(g[0], 0.0, 1e-12);
  EXPECT_NEAR(g[1], 3.0, 1e-12);
}

}  // namespace
}  // namespace hil::controller
