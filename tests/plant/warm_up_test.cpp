// warm_up(): exercises free motion and contact on a scratch cell and leaves
// the run that follows bit for bit as it would have been.
#include "plant/warm_up.hpp"

#include <cstdio>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "plant/cell.hpp"
#include "cell_test_support.hpp"

namespace hil::plant {
namespace {

// 0.4 s of the task's start with the tool driven toward the surface: every
// joint state and contact force, as text with 17 significant digits.
std::vector<std::string> short_run(const PlantConfig& c) {
  Cell cell(c);
  std::vector<std::string> out;
  char buf[200];
  for (int k = 0; k < 100; ++k) {
    const auto tau = testing::torque_for_tool_force(cell, 0.0, 30.0);
    cell.set_torque_commands(tau);
    cell.advance_period(c.sim.period_s);
    const auto q = cell.robot().joint_positions();
    std::snprintf(buf, sizeof buf, "%.17g %.17g %.17g", q[0], q[1], cell.normal_contact_force_n());
    out.emplace_back(buf);
  }
  return out;
}

TEST(WarmUp, RunsFreeMotionAndContact) {
  const PlantConfig c = testing::quiet_config(-0.05, 0.002);
  const WarmUpReport r = warm_up(c, 3);
  EXPECT_EQ(r.periods, 6);
  EXPECT_TRUE(r.contact);
  EXPECT_GT(r.max_contact_force_n, 1.0);  // 20 µm into a 1e8 N/m part: the contact law ran
  EXPECT_GT(r.wall_s, 0.0);
}

TEST(WarmUp, LeavesTheFollowingRunUnchanged) {
  const PlantConfig c = testing::quiet_config(-0.05, 0.002);
  const auto cold = short_run(c);
  warm_up(c, 3);
  const auto warm = short_run(c);
  ASSERT_EQ(cold.size(), warm.size());
  for (std::size_t i = 0; i < cold.size(); ++i) ASSERT_EQ(cold[i], warm[i]) << "period " << i;
}

TEST(WarmUp, AnUnreachableSurfaceWarmsFreeMotionOnly) {
  PlantConfig c = testing::quiet_config(-0.05, 0.002);
  c.workpiece.surface_y_m = 5.0;  // beyond the 0.9 m reach
  const WarmUpReport r = warm_up(c, 2);
  EXPECT_EQ(r.periods, 2);
  EXPECT_FALSE(r.contact);
}

}  // namespace
}  // namespace hil::plant
