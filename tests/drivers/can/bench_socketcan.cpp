// Latency through kernel SocketCAN (needs vcan; run in the VM):
//   tools/vcan-vm --ifaces vcan0 -- build/bin/bench_socketcan
// The interface is $HIL_BENCH_IFACE or vcan0.
//   BM_OneWay:   send on one socket, receive on another, same thread.
//   BM_RoundTrip: send, an echo thread receives and answers, receive the
//                 answer (two kernel deliveries and two thread wake-ups).
#include <benchmark/benchmark.h>

#include <atomic>
#include <cstdlib>
#include <thread>

#include "drivers/can/socketcan_bus.hpp"

using namespace hil::can;
using namespace std::chrono_literals;

namespace {

std::string iface() {
  const char* e = std::getenv("HIL_BENCH_IFACE");
  return e ? e : "vcan0";
}

void BM_OneWay(benchmark::State& state) {
  try {
    SocketCanBus tx(iface()), rx(iface());
    const auto frame = CanFrame::classic(0x181, {1, 2, 3, 4, 5, 6, 7, 8});
    for (auto _ : state) {
      tx.send(frame);
      auto got = rx.receive_frame(1s);
      if (!got) {
        state.SkipWithError("frame lost");
        break;
      }
    }
  } catch (const CanBusError& e) {
    state.SkipWithError(e.what());
  }
}
BENCHMARK(BM_OneWay)->UseRealTime()->Unit(benchmark::kMicrosecond);

void BM_RoundTrip(benchmark::State& state) {
  try {
    SocketCanBus master(iface()), device(iface());
    const CanFilter only_reply = CanFilter::exact(0x182);
    master.set_filters(std::span<const CanFilter>(&only_reply, 1));
    const CanFilter only_request = CanFilter::exact(0x181);
    device.set_filters(std::span<const CanFilter>(&only_request, 1));
    std::atomic<bool> stop{false};
    std::thread echo([&] {
      while (!stop) {
        if (auto f = device.receive_frame(20ms)) {
          auto reply = f->frame;
          reply.id = 0x182;
          device.send(reply);
        }
      }
    });
    double worst_us = 0.0;
    const auto request = CanFrame::classic(0x181, {1, 2, 3, 4, 5, 6, 7, 8});
    for (auto _ : state) {
      const auto t0 = std::chrono::steady_clock::now();
      master.send(request);
      auto got = master.receive_frame(1s);
      const double us = std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count();
      worst_us = std::max(worst_us, us);
      if (!got) {
        state.SkipWithError("reply lost");
        break;
      }
    }
    stop = true;
    echo.join();
    state.counters["max_us"] = worst_us;
  } catch (const CanBusError& e) {
    state.SkipWithError(e.what());
  }
}
BENCHMARK(BM_RoundTrip)->UseRealTime()->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
