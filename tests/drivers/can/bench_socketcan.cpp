// Latency through kernel SocketCAN (needs vcan; run in the VM):
//   tools/vcan-vm --ifaces vcan0 -- build/bin/bench_socketcan
// The interface is $HIL_BENCH_IFACE or vcan0.
//   BM_OneWay:   send on one socket, receive on another, same thread.
//   BM_RoundTrip: send, an echo thread receives and answers, receive the
//                 answer (two kernel deliveries and two thread wake-ups).
//   BM_BareLockstepCycle/vcan:0|1, BM_BareLockstepCycle/loopback:0|1: one
//       lockstep cycle of the Pagilla cell with no computation, the floor
//       of the cycle's communication (docs/performance.md; run with
//       tools/cycle_split.py). The master thread sends SYNC and READ_SG,
//       waits for the device thread's 2 TPDO1 (8 B), 2 TPDO2 (4 B, every
//       SYNC in lockstep, docs/bus.md "Bus load") and the sensor's two
//       READ_SG replies (8 B, 6 B), then sends 2 RPDO1 (4 B) and the next
//       SYNC at once. The device answers SYNC and READ_SG as the plant does
//       and takes the RPDOs. Over vcan each side has its own socket; in
//       process each its LoopbackNetwork endpoint. listener:1 adds a third
//       socket / endpoint drained by a thread that only counts (the bus
//       recorder without its file). One iteration = one cycle (10 frames);
//       its CPU time is the process's (all threads).
#include <benchmark/benchmark.h>

#include <atomic>
#include <cstdlib>
#include <thread>

#include "drivers/can/loopback_bus.hpp"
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

// The Pagilla cell's frames of one lockstep cycle (ATI sensor at base 0x01:
// READ_SG is 0x010 DLC 0, its replies 0x010 (8 B) and 0x011 (6 B)).
const CanFrame kSync = CanFrame::classic(0x080, {});
const CanFrame kReadSg = CanFrame::classic(0x010, {});
const CanFrame kTpdo1[2] = {CanFrame::classic(0x181, {1, 2, 3, 4, 5, 6, 7, 8}),
                            CanFrame::classic(0x182, {1, 2, 3, 4, 5, 6, 7, 8})};
const CanFrame kTpdo2[2] = {CanFrame::classic(0x281, {0x37, 0x16, 0xA7, 0}), CanFrame::classic(0x282, {0x37, 0x16, 0x34, 0})};
const CanFrame kSgReply[2] = {CanFrame::classic(0x010, {0, 0, 1, 0x38, 0, 0x57, 1, 0}),
                              CanFrame::classic(0x011, {0xFF, 0x6F, 0xFE, 0x65, 0xFF, 0xDF})};
const CanFrame kRpdo1[2] = {CanFrame::classic(0x201, {0x0F, 0, 0xA7, 0}), CanFrame::classic(0x202, {0x0F, 0, 0x3E, 0})};
constexpr int kRepliesPerCycle = 6;  // 2 TPDO1 + 2 TPDO2 + 2 sensor replies

// The plant's side: SYNC -> the four TPDOs, READ_SG -> the two replies.
void serve_device(CanBus& device, const std::atomic<bool>& stop) {
  while (!stop.load(std::memory_order_relaxed)) {
    const auto rf = device.receive_frame(20ms);
    if (!rf) continue;
    if (rf->frame.id == 0x080) {
      for (const auto& f : kTpdo1) device.send(f);
      for (const auto& f : kTpdo2) device.send(f);
    } else if (rf->frame.id == 0x010 && rf->frame.length == 0) {
      for (const auto& f : kSgReply) device.send(f);
    }
  }
}

// The recorder's part without the file: every frame received and counted.
void drain(CanBus& listener, const std::atomic<bool>& stop, std::atomic<long>& frames) {
  while (!stop.load(std::memory_order_relaxed))
    if (listener.receive_frame(20ms)) frames.fetch_add(1, std::memory_order_relaxed);
}

// The master's side of one cycle; false when a reply did not come within 1 s.
bool master_cycle(CanBus& master) {
  master.send(kSync);
  master.send(kReadSg);
  for (int got = 0; got < kRepliesPerCycle;) {
    const auto rf = master.receive_frame(1s);
    if (!rf) return false;
    if (rf->frame.id != 0x080 && !(rf->frame.id == 0x010 && rf->frame.length == 0) && rf->frame.id != 0x201 &&
        rf->frame.id != 0x202)
      ++got;
  }
  for (const auto& f : kRpdo1) master.send(f);
  return true;
}

void run_bare_cycles(benchmark::State& state, CanBus& master, CanBus& device, CanBus* listener) {
  std::atomic<bool> stop{false};
  std::atomic<long> heard{0};
  std::thread plant([&] { serve_device(device, stop); });
  std::thread recorder;
  if (listener) recorder = std::thread([&] { drain(*listener, stop, heard); });
  for (int i = 0; i < 50; ++i) master_cycle(master);  // warm-up: threads scheduled, caches warm
  for (auto _ : state)
    if (!master_cycle(master)) {
      state.SkipWithError("a reply was lost");
      break;
    }
  stop = true;
  plant.join();
  if (recorder.joinable()) recorder.join();
  state.counters["frames_per_cycle"] = 10;
  if (listener) state.counters["listener_frames"] = static_cast<double>(heard.load());
}

void BM_BareLockstepCycleVcan(benchmark::State& state) {
  try {
    SocketCanBus master(iface()), device(iface());
    std::unique_ptr<SocketCanBus> listener;
    if (state.range(0)) listener = std::make_unique<SocketCanBus>(iface());
    run_bare_cycles(state, master, device, listener.get());
  } catch (const CanBusError& e) {
    state.SkipWithError(e.what());
  }
}
BENCHMARK(BM_BareLockstepCycleVcan)
    ->ArgName("listener")->Arg(0)->Arg(1)->UseRealTime()->MeasureProcessCPUTime()->Unit(benchmark::kMicrosecond);

void BM_BareLockstepCycleLoopback(benchmark::State& state) {
  auto net = LoopbackNetwork::create("bench");
  net->set_history_limit(0);
  auto master = net->endpoint(), device = net->endpoint();
  std::unique_ptr<LoopbackBus> listener;
  if (state.range(0)) listener = net->endpoint();
  run_bare_cycles(state, *master, *device, listener.get());
}
BENCHMARK(BM_BareLockstepCycleLoopback)
    ->ArgName("listener")->Arg(0)->Arg(1)->UseRealTime()->MeasureProcessCPUTime()->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
