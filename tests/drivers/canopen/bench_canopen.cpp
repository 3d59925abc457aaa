// Cost of the device-side cyclic path: one SYNC handled by a LocalNode
// (latch RPDO1 into the OD, run the SYNC callback, pack and send TPDO1 and
// check TPDO2), and the master-side PDO codec. The bus is a counting stub,
// so the numbers are the CANopen layer only.
#include <benchmark/benchmark.h>

#include "test_device.hpp"

namespace hil::canopen {
namespace {

class CountingBus final : public can::CanBus {
 public:
  std::error_code try_send(const can::CanFrame&) noexcept override {
    ++sent;
    return {};
  }
  std::optional<can::BusEvent> receive(std::chrono::microseconds) override { return std::nullopt; }
  void set_filters(std::span<const can::CanFilter>) override {}
  void accept_all() override {}
  std::string name() const override { return "counting"; }
  std::uint64_t sent = 0;
};

void BM_LocalNodeSyncCycle(benchmark::State& state) {
  CountingBus bus;
  LocalNode node(bus, test::make_test_od(), {test::kNode});
  node.start(0);
  node.handle(make_nmt_frame(NmtCommand::kStart, test::kNode), 0);
  std::int32_t position = 0;
  node.set_sync_callback([&](const SyncEvent&) { node.od().put<std::int32_t>(0x6064, 0, ++position); });
  const can::CanFrame sync = can::CanFrame::classic(cob::kSync, std::span<const std::uint8_t>{});
  can::CanFrame rpdo = can::CanFrame::classic(cob::rpdo(1, test::kNode), {0x0F, 0x00, 0x10, 0x00});
  std::uint64_t t = 0;
  for (auto _ : state) {
    t += 4000;
    rpdo.data[2] = static_cast<std::uint8_t>(t);
    node.handle(rpdo, t);
    node.handle(sync, t);
  }
  state.counters["frames_sent_per_cycle"] =
      static_cast<double>(bus.sent) / static_cast<double>(state.iterations());
}
BENCHMARK(BM_LocalNodeSyncCycle);

void BM_PdoPayloadEncodeDecode(benchmark::State& state) {
  PdoPayload tx({{0x6040, 0, 16}, {0x6071, 0, 16}});
  PdoPayload rx({{0x6064, 0, 32}, {0x606C, 0, 32}});
  const std::uint8_t frame[8] = {1, 2, 3, 4, 5, 6, 7, 8};
  std::int16_t torque = 0;
  for (auto _ : state) {
    tx.set<std::uint16_t>(0x6040, 0, 0x000F);
    tx.set<std::int16_t>(0x6071, 0, ++torque);
    benchmark::DoNotOptimize(tx.bytes().data());
    rx.assign(frame);
    benchmark::DoNotOptimize(rx.get<std::int32_t>(0x6064, 0) + rx.get<std::int32_t>(0x606C, 0));
  }
}
BENCHMARK(BM_PdoPayloadEncodeDecode);

}  // namespace
}  // namespace hil::canopen

BENCHMARK_MAIN();
