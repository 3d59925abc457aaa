// The Cell as a whole: determinism, torque path, sensor frame.
#include <cmath>
#include <cstring>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "plant/cell.hpp"
#include "cell_test_support.hpp"

namespace hil::plant {
namespace {

using testing::quiet_config;
using testing::torque_for_tool_force;

struct Collect : TruthSink {
  std::vector<std::string> rows;
  void record(const TruthSample& s) noexcept override { rows.push_back(TruthCsvWriter::format(s, 2)); }
};

// A run with impacts, contact, process and sensor noise: returns every truth
// row and every device sample as text (17 significant digits).
std::vector<std::string> run_once() {
  PlantConfig c = quiet_config(-0.05, 0.002);
  c.devices.sensor.noise_n = 0.2;
  c.devices.sensor.noise_nm = 0.01;
  c.tool.kind = ToolKind::kCutter;
  c.tool.radius_m = 0.01;
  c.process.params.kind = ProcessKind::kGrinding;
  c.process.allowance_m = 0.0005;
  Cell cell(c);
  Collect sink;
  cell.set_truth_sink(&sink);
  std::vector<std::string> out;
  char buf[256];
  for (int k = 0; k < 250; ++k) {  // 1 s
    auto tau = torque_for_tool_force(cell, 5.0, 20.0);
    const auto qd = cell.robot().joint_velocities();
    tau[0] -= 1.0 * qd[0];
    tau[1] -= 0.5 * qd[1];
    cell.set_torque_commands(tau);
    cell.advance_period();
    const auto& f = cell.ft_sample();
    std::snprintf(buf, sizeof buf, "%lld %lld %.17g %.17g %.17g %.17g %d", (long long)cell.drive_sample(0).position_counts,
                  (long long)cell.drive_sample(1).position_counts, cell.drive_sample(0).velocity_counts_per_s,
                  f.wrench[0], f.wrench[1], f.wrench[5], f.overload ? 1 : 0);
    out.emplace_back(buf);
  }
  out.insert(out.end(), sink.rows.begin(), sink.rows.end());
  EXPECT_GT(cell.contact_law().episodes(), 0u) << "the run must touch the surface";
  EXPECT_GT(cell.removed_volume_m3(), 0.0) << "and cut";
  return out;
}

TEST(Cell, TwoRunsWithTheSameInputsAreBitIdentical) {
  const auto a = run_once(), b = run_once();
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) ASSERT_EQ(a[i], b[i]) << "row " << i;
}

TEST(Cell, PeriodThatIsNotAWholeNumberOfStepsIsRejected) {
  Cell cell(quiet_config(0.0, 0.01));
  EXPECT_EQ(cell.advance_period(0.00415), AdvanceStatus::kBadPeriod);
  EXPECT_EQ(cell.steps(), 0u);
  EXPECT_EQ(cell.advance_period(0.004), AdvanceStatus::kOk);
  EXPECT_EQ(cell.steps(), 40u);
}

TEST(Cell, SaturatedTorqueIsWhatMovesTheArm) {
  PlantConfig c = quiet_config(0.0, 0.05);
  c.devices.torque_time_constant_s = 0.0;
  Cell a(c), b(c);
  const std::array<double, 2> big{400.0, 0.0}, limit{245.0, 0.0};
  a.set_torque_commands(big);
  b.set_torque_commands(limit);
  a.advance_period();
  b.advance_period();
  EXPECT_TRUE(a.drive(0).saturated());
  EXPECT_EQ(a.robot().joint_velocities()[0], b.robot().joint_velocities()[0]);
}

TEST(Cell, SensorMeasuresTheContactForceInTheLinkFrame) {
  PlantConfig c = quiet_config(0.0, 0.0);
  c.workpiece.friction_mu = 0.0;
  Cell cell(c);
  for (int k = 0; k < 125; ++k) {
    auto tau = torque_for_tool_force(cell, 0.0, 30.0);
    const auto qd = cell.robot().joint_velocities();
    tau[0] -= 2.0 * qd[0];
    tau[1] -= 1.0 * qd[1];
    cell.set_torque_commands(tau);
    cell.advance_period();
  }
  // Force on the tool in W is (0, −f_n); S is rotated by q1 + q2 about z.
  const auto q = cell.robot().joint_positions();
  const double a = q[0] + q[1];
  const double fn = cell.normal_contact_force_n();
  ASSERT_NEAR(fn, 30.0, 0.5);
  const auto& w = cell.ft_sample().wrench;
  EXPECT_NEAR(w[0], std::cos(a) * 0.0 + std::sin(a) * (-fn), 0.2);
  EXPECT_NEAR(w[1], -std::sin(a) * 0.0 + std::cos(a) * (-fn), 0.2);
  EXPECT_NEAR(w[2], 0.0, 1e-9);
}

// The truth's sensor_normal_force_n is the largest F/T output of its row's
// window, each output's force turned from S into W by q1 + q2 (as above)
// and taken along n = (0, −1): computed here from ft_sample() itself.
TEST(Cell, TruthSensorNormalForceIsTheLargestOutputOfTheRowWindow) {
  PlantConfig c = quiet_config(0.0, 0.0);
  c.workpiece.friction_mu = 0.0;
  c.devices.sensor.noise_n = 0.5;  // outputs differ within a window
  c.sim.truth_period_s = 0.002;    // 4 outputs of 0.5 ms per row
  Cell cell(c);
  struct LastRow : TruthSink {
    std::vector<TruthSample> rows;
    void record(const TruthSample& s) noexcept override { rows.push_back(s); }
  } sink;
  cell.set_truth_sink(&sink);
  const auto steps_per_output = static_cast<std::uint64_t>(std::lround(0.0005 / c.sim.step_s));
  double window_max_n = -1e300;
  std::vector<double> expected_n;
  for (int k = 0; k < 400; ++k) {  // 0.2 s of outputs
    auto tau = torque_for_tool_force(cell, 0.0, 30.0 * std::min(1.0, k / 100.0));
    const auto qd = cell.robot().joint_velocities();
    tau[0] -= 2.0 * qd[0];
    tau[1] -= 1.0 * qd[1];
    cell.set_torque_commands(tau);
    const std::size_t rows_before = sink.rows.size();
    cell.advance_steps(steps_per_output);
    const auto q = cell.robot().joint_positions();
    const double a = q[0] + q[1];
    const auto& w = cell.ft_sample().wrench;
    const double fy_W = std::sin(a) * w[0] + std::cos(a) * w[1];
    window_max_n = std::max(window_max_n, -fy_W);
    if (sink.rows.size() > rows_before) {
      expected_n.push_back(window_max_n);
      window_max_n = -1e300;
    }
  }
  ASSERT_EQ(sink.rows.size(), expected_n.size());
  ASSERT_GE(sink.rows.size(), 90u);
  for (std::size_t i = 0; i < sink.rows.size(); ++i)
    EXPECT_NEAR(sink.rows[i].sensor_normal_force_n, expected_n[i], 1e-9) << "row " << i;
  EXPECT_NEAR(sink.rows.back().sensor_normal_force_n, 30.0, 2.0);  // the press, plus the noise's largest of 4
}

}  // namespace
}  // namespace hil::plant
