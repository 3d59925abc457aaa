// Speed of the candump text form (print and parse), the path every log and
// tools/ decoder takes. Run: build/bin/bench_can_frame
#include <benchmark/benchmark.h>

#include <vector>

#include "drivers/can/candump_format.hpp"

using namespace hil::can;

namespace {

CanFrame classic8() { return CanFrame::classic(0x181, {0x11, 0x22, 0x33, 0x44, 0x55, 0x66, 0x77, 0x88}); }
CanFrame fd64() {
  std::vector<std::uint8_t> d(64);
  for (std::size_t i = 0; i < d.size(); ++i) d[i] = static_cast<std::uint8_t>(i * 37);
  return CanFrame::fd_frame(0x1ABCDEF0, d, true, true);
}

void BM_ToCompactClassic8(benchmark::State& state) {
  const auto f = classic8();
  for (auto _ : state) benchmark::DoNotOptimize(to_compact(f));
}
BENCHMARK(BM_ToCompactClassic8);

void BM_ToCompactFd64(benchmark::State& state) {
  const auto f = fd64();
  for (auto _ : state) benchmark::DoNotOptimize(to_compact(f));
}
BENCHMARK(BM_ToCompactFd64);

void BM_ParseCompactClassic8(benchmark::State& state) {
  const std::string text = to_compact(classic8());
  for (auto _ : state) benchmark::DoNotOptimize(parse_compact(text));
}
BENCHMARK(BM_ParseCompactClassic8);

void BM_ParseCompactFd64(benchmark::State& state) {
  const std::string text = to_compact(fd64());
  for (auto _ : state) benchmark::DoNotOptimize(parse_compact(text));
}
BENCHMARK(BM_ParseCompactFd64);

void BM_ToLogLine(benchmark::State& state) {
  const LogEntry e{1436509052.249713, "vcan0", classic8()};
  for (auto _ : state) benchmark::DoNotOptimize(to_log_line(e));
}
BENCHMARK(BM_ToLogLine);

void BM_ParseAnyLineLog(benchmark::State& state) {
  const std::string line = "(1436509052.249713) vcan0 181#1122334455667788";
  for (auto _ : state) benchmark::DoNotOptimize(parse_any_line(line));
}
BENCHMARK(BM_ParseAnyLineLog);

void BM_ParseAnyLineScreen(benchmark::State& state) {
  const std::string line = "  vcan0  181   [8]  11 22 33 44 55 66 77 88";
  for (auto _ : state) benchmark::DoNotOptimize(parse_any_line(line));
}
BENCHMARK(BM_ParseAnyLineScreen);

}  // namespace

BENCHMARK_MAIN();
