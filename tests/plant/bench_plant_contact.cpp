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
// x_realtime is simulated seconds per CPU second (Google Benchmark rates use
// CPU time).
#include <benchmark/benchmark.h>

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

}  // namespace

BENCHMARK_MAIN();
