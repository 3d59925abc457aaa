// One simulated second of the arm pressing on the workpiece at 15 N while
// feeding at 20 mm/s and grinding 0.5 mm of stock (settled contact after the
// first touch), reported as real-time factor (x_realtime).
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

}  // namespace

BENCHMARK_MAIN();
