// One simulated second of the arm pressing on the workpiece at 15 N while
// feeding at 20 mm/s and grinding 0.5 mm of stock (settled contact after the
// first touch), reported as real-time factor (x_realtime).
// BM_FivebarPlant: the same for the five-bar cell of
// hil/scenarios/fivebar_simulation.toml (vertical plane, gravity, the spring
// balancer, the 1 mm probe 0.5 mm clear of the wall x = 0.30 m) pressed on
// its wall at 5 N by a Cartesian PD stand-in for the controller.
// BM_ElasticPlant: the elastic-joint cell (robot.model = "elastic2link",
// docs/elastic.md "Plant") held still in free motion by its gravity torque
// g1(q1)/N, at the 0.5 ms period its controller needs (2000 periods of 5
// plant steps). No torque lag: with the default 1 ms lag the rotors drop
// while the torque rises and the undamped springs ring (0.1 mm at the tool).
// Per control period (one benchmark iteration = one period, so Time and CPU
// are per period): BM_PagillaPlantPeriod, one 4 ms period of the Pagilla
// arm grinding (as BM_OneSimulatedSecondInContact_Normal: 40 plant steps of
// 0.1 ms), 250 periods after 1 s of settling into the contact;
// BM_ElasticPlantCuttingPeriod, one 0.5 ms period of the elastic cell of
// hil/scenarios/elastic_ic.toml cutting the weld bead at 20 mm/s (5 plant
// steps of 0.1 ms), 20000 periods (10 s, 200 mm of the bead's rippled top)
// after an approach from the scenario's start. Its stand-in controller
// (ElasticCutter) has no model of the springs, so the bench gives them the
// damping D = (300, 100) N·m·s/rad (robot.spring_damping_nm_s_per_rad; the
// paper's arm has none), and the drives no torque lag: undamped, the
// concordant cut (whose F_t grows with the speed) chatters on the springs
// and the tool bounces off the bead. The damping adds no work to a step
// (the spring torque K z + D ż is computed either way).
// x_realtime is simulated seconds per CPU second (Google Benchmark rates use
// CPU time).
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <string>

#include <Eigen/Core>

#include "plant/cell.hpp"
#include "plant/elastic_arm.hpp"
#include "plant/fivebar_arm.hpp"
#include "plant/plant_config.hpp"
#include "cell_test_support.hpp"

namespace {

using namespace hil::plant;

void run(benchmark::State& state, bool high) {
  PlantConfig c = testing::quiet_config(-0.05, 0.0);
  c.workpiece.rigidity = high ? Rigidity::kHigh : Rigidity::kNormal;
  c.tool.kind = ToolKind::kCutter;
  c.tool.radius_m = 0.01;
  c.process.params.kind = ProcessKind::kGrinding;
  c.process.allowance_m = 0.0005;
  double simulated = 0.0;
  for (auto _ : state) {
    state.PauseTiming();
    Cell cell(c);
    state.ResumeTiming();
    for (int k = 0; k < 250; ++k) testing::feed_period(cell, 15.0, 0.02);  // 1 s at 4 ms, feeding at 20 mm/s
    if (cell.normal_contact_force_n() < 5.0) state.SkipWithError("the tool is not in contact");
    benchmark::DoNotOptimize(cell.normal_contact_force_n());
    simulated += 1.0;
  }
  state.counters["x_realtime"] =
      benchmark::Counter(simulated, benchmark::Counter::kIsRate);  // simulated seconds per wall second
}

void BM_OneSimulatedSecondInContact_Normal(benchmark::State& s) { run(s, false); }
void BM_OneSimulatedSecondInContact_High(benchmark::State& s) { run(s, true); }
BENCHMARK(BM_OneSimulatedSecondInContact_Normal)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_OneSimulatedSecondInContact_High)->Unit(benchmark::kMillisecond);

// One period of the stand-in: f_press [N] into the wall (−n = +x), y held at
// y_hold by a PD (it also carries gravity minus the balancer's lift), some
// joint damping; τ = Jᵀ F with the true arm's Jacobian (Eq. 5).
void press_fivebar(Cell& cell, const FivebarArmParams& arm, double f_press, double y_hold) {
  const auto q = cell.robot().joint_positions();
  const auto qd = cell.robot().joint_velocities();
  const auto tool = cell.robot().tool_state();
  const Eigen::Vector2d f(f_press - 20.0 * tool.v_WT_W.x(), 3000.0 * (y_hold - tool.p_WT_W.y()) - 60.0 * tool.v_WT_W.y());
  const Eigen::Vector2d tau = fivebar_jacobian(arm, Eigen::Vector2d(q[0], q[1])).transpose() * f;
  const std::array<double, 2> cmd{tau(0) - 0.02 * qd[0], tau(1) - 0.02 * qd[1]};
  cell.set_torque_commands(cmd);
  cell.advance_period();
}

void BM_FivebarPlant(benchmark::State& state) {
  const PlantConfig c = load_plant_config(std::string(HIL_SOURCE_DIR) + "/hil/scenarios/fivebar_simulation.toml");
  double simulated = 0.0, f_n = 0.0;
  for (auto _ : state) {
    state.PauseTiming();
    Cell cell(c);
    const double y0 = cell.robot().tool_state().p_WT_W.y();
    state.ResumeTiming();
    for (int k = 0; k < 250; ++k) press_fivebar(cell, c.robot.fivebar, 5.0, y0);  // 1 s at 4 ms
    f_n = cell.normal_contact_force_n();
    if (f_n < 2.0) state.SkipWithError("the probe is not pressed on the wall");
    benchmark::DoNotOptimize(f_n);
    simulated += 1.0;
  }
  state.counters["x_realtime"] = benchmark::Counter(simulated, benchmark::Counter::kIsRate);
  state.counters["f_n_N"] = f_n;  // the normal force after the last second (5 N pressed, plus what the PD adds)
}
BENCHMARK(BM_FivebarPlant)->Unit(benchmark::kMillisecond);

void BM_ElasticPlant(benchmark::State& state) {
  const PlantConfig c = parse_plant_config("[robot]\nmodel = \"elastic2link\"\n[pacing]\nperiod_s = 0.0005\n"
                                       "[devices]\ntorque_time_constant_s = 0.0\n", "bench");
  double simulated = 0.0, drift = 0.0;
  for (auto _ : state) {
    state.PauseTiming();
    Cell cell(c);
    const Eigen::Vector3d p0 = cell.robot().tool_state().p_WT_W;
    state.ResumeTiming();
    for (int k = 0; k < 2000; ++k) {  // 1 s at 0.5 ms
      const auto q1 = cell.robot().load_positions();
      const Eigen::Vector2d g = elastic_gravity_torque(c.robot.elastic, Eigen::Vector2d(q1[0], q1[1]));
      const std::array<double, 2> tau{g(0) / c.robot.elastic.reduction, g(1) / c.robot.elastic.reduction};
      cell.set_torque_commands(tau);
      cell.advance_period();
    }
    drift = (cell.robot().tool_state().p_WT_W - p0).norm();
    if (drift > 1e-6) state.SkipWithError("the arm did not hold still");
    benchmark::DoNotOptimize(drift);
    simulated += 1.0;
  }
  state.counters["x_realtime"] = benchmark::Counter(simulated, benchmark::Counter::kIsRate);
  state.counters["drift_m"] = drift;
}
BENCHMARK(BM_ElasticPlant)->Unit(benchmark::kMillisecond);

void BM_PagillaPlantPeriod(benchmark::State& state) {
  PlantConfig c = testing::quiet_config(-0.05, 0.0);
  c.tool.kind = ToolKind::kCutter;
  c.tool.radius_m = 0.01;
  c.process.params.kind = ProcessKind::kGrinding;
  c.process.allowance_m = 0.0005;
  Cell cell(c);
  for (int k = 0; k < 250; ++k) testing::feed_period(cell, 15.0, 0.02);  // 1 s into the contact
  long periods = 0, in_contact = 0;
  for (auto _ : state) {
    testing::feed_period(cell, 15.0, 0.02);
    in_contact += cell.normal_contact_force_n() > 5.0;
    ++periods;
  }
  if (in_contact < periods) state.SkipWithError("the tool left the contact");
  state.counters["x_realtime"] = benchmark::Counter(0.004 * static_cast<double>(periods), benchmark::Counter::kIsRate);
  state.counters["contact_fraction"] = static_cast<double>(in_contact) / static_cast<double>(std::max(periods, 1L));
}
BENCHMARK(BM_PagillaPlantPeriod)->Iterations(250)->Unit(benchmark::kMicrosecond);  // 1 s

// The stand-in for the elastic cell's controller, one 0.5 ms period: a
// Cartesian PD on the rotors' side (positions x(q2), velocities J_A q̇2,
// q2 = θ/N) toward x_d = (x0 + v t, 1 mm) at the feed v, cancelling the
// process force the plant applies (as testing::feed_period does), with
// gravity g1(q1) from the links: τ_m = (g1 + J_Aᵀ F) / N. The cutter's edge
// then runs about 1 mm above the plane and cuts the bead's crests and
// troughs (F_c 15–30 N).
struct ElasticCutter {
  const ElasticArmParams& arm;
  double x0_m, feed_m_s;
  double t_s = 0.0, max_abs_torque_nm = 0.0;
  static constexpr double kStiffness_n_m = 20000.0, kDamping_n_s_m = 2500.0, kPeriod_s = 0.0005;
  static constexpr double kEdgeAbovePlane_m = 0.001;  ///< y_d of the centre: the 5 mm cutter's edge 1 mm above y = −5 mm

  void period(Cell& cell) {
    const auto theta = cell.robot().joint_positions(), theta_dot = cell.robot().joint_velocities();
    const auto q1_load = cell.robot().load_positions();
    const Eigen::Vector2d q1(q1_load[0], q1_load[1]);
    const Eigen::Vector2d q2 = Eigen::Vector2d(theta[0], theta[1]) / arm.reduction;
    const Eigen::Vector2d q2d = Eigen::Vector2d(theta_dot[0], theta_dot[1]) / arm.reduction;
    const Eigen::Matrix2d J = elastic_jacobian(arm, q1);
    const Eigen::Vector2d x_d(x0_m + feed_m_s * t_s, kEdgeAbovePlane_m), v_d(feed_m_s, 0.0);
    const Eigen::Vector3d& f_process = cell.process_force_W();
    const Eigen::Vector2d F = kStiffness_n_m * (x_d - elastic_tool_position(arm, q2)) +
                              kDamping_n_s_m * (v_d - J * q2d) - Eigen::Vector2d(f_process.x(), f_process.y());
    const Eigen::Vector2d tau = (elastic_gravity_torque(arm, q1) + J.transpose() * F) / arm.reduction;
    const std::array<double, 2> cmd{tau(0), tau(1)};
    max_abs_torque_nm = std::max({max_abs_torque_nm, std::abs(tau(0)), std::abs(tau(1))});
    cell.set_torque_commands(cmd);
    cell.advance_period();
    t_s += kPeriod_s;
  }
};

void BM_ElasticPlantCuttingPeriod(benchmark::State& state) {
  PlantConfig c = load_plant_config(std::string(HIL_SOURCE_DIR) + "/hil/scenarios/elastic_ic.toml");
  c.devices.torque_time_constant_s = 0.0;
  c.robot.elastic.spring_damping_nm_s_per_rad = {300.0, 100.0};
  Cell cell(c);
  ElasticCutter cutter{c.robot.elastic, cell.robot().tool_state().p_WT_W.x(), 0.02};
  // The approach, from the scenario's start (0.12, 0) m to x = 0.16 m, past the bead's first flank.
  for (int k = 0; k < 8000 && cell.robot().tool_state().p_WT_W.x() < 0.16; ++k) cutter.period(cell);
  if (cell.process_force_W().norm() < 1.0) {
    state.SkipWithError("the tool is not cutting the bead after the approach");
    return;
  }
  long periods = 0, cutting = 0;
  for (auto _ : state) {
    cutter.period(cell);
    cutting += cell.process_force_W().norm() > 1.0;
    ++periods;
  }
  if (cutting < periods) state.SkipWithError("the tool stopped cutting (chatter, or past the bead)");
  if (cutter.max_abs_torque_nm > c.devices.list.drives[0].torque_limit_nm)
    state.SkipWithError("the stand-in saturated the drives");
  state.counters["x_realtime"] = benchmark::Counter(0.0005 * static_cast<double>(periods), benchmark::Counter::kIsRate);
  state.counters["cutting_fraction"] = static_cast<double>(cutting) / static_cast<double>(std::max(periods, 1L));
  state.counters["process_force_N"] = cell.process_force_W().norm();  // |F_c| at the last period
}
BENCHMARK(BM_ElasticPlantCuttingPeriod)->Iterations(20000)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
