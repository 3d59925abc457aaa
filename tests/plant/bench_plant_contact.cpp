// One simulated second of the arm pressing on the workpiece (settled
// contact, grinding stock), reported as real-time factor.
#include <benchmark/benchmark.h>

#include "plant/cell.hpp"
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
    for (int k = 0; k < 250; ++k) {  // 1 s at 4 ms
      auto tau = testing::torque_for_tool_force(cell, 2.0, 15.0);
      cell.set_torque_commands(tau);
      cell.advance_period();
    }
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

}  // namespace

BENCHMARK_MAIN();
