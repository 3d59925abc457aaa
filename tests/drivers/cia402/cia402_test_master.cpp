// cia402_test_master: a minimal CiA 402 master for the vcan integration
// tests (run as a child process so a test can kill it). Brings the drives
// up with Cia402Group, prints "READY" on stdout, then runs the cyclic
// exchange with an open-loop torque τ_i(t) = offset + A sin(2π f t) until --cycles
// are done (0 = until SIGINT/SIGTERM), then shuts down cleanly (quick stop,
// disable voltage, NMT stop). Exit 0 on success, 1 on a DriveError (the
// message goes to stderr), 2 on bad arguments.
#include <atomic>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <string>
#include <thread>
#include <vector>

#include <CLI/CLI.hpp>

#include "drivers/can/bus_factory.hpp"
#include "drivers/cia402/cia402_group.hpp"

namespace {
std::atomic<bool> g_stop{false};
extern "C" void on_signal(int) { g_stop = true; }
}  // namespace

int main(int argc, char** argv) {
  using namespace hil;
  CLI::App app{"cia402_test_master: bring CiA 402 drives to Operation enabled and run a torque cycle"};
  std::string can_spec = "vcan0";
  std::vector<unsigned> nodes = {1, 2};
  unsigned cycles = 0;
  double period_s = 0.004, amplitude_nm = 1.0, frequency_hz = 1.0, offset_nm = 0.0;
  unsigned hb_timeout_ms = 300, drive_hb_ms = 50, step_timeout_ms = 2000;
  app.add_option("--can", can_spec, "bus (vcan0, loopback:NAME)")->capture_default_str();
  app.add_option("--nodes", nodes, "drive node IDs")->delimiter(',')->capture_default_str();
  app.add_option("--cycles", cycles, "cycles to run after bring-up (0 = until a signal)")
      ->capture_default_str();
  app.add_option("--period-s", period_s, "SYNC period, s")->capture_default_str();
  app.add_option("--amplitude-nm", amplitude_nm, "torque amplitude, N·m")->capture_default_str();
  app.add_option("--offset-nm", offset_nm, "constant torque added, N·m")->capture_default_str();
  app.add_option("--frequency-hz", frequency_hz, "torque frequency, Hz")->capture_default_str();
  app.add_option("--heartbeat-timeout-ms", hb_timeout_ms,
                 "0x1016 time the drives give the master heartbeat, ms")
      ->capture_default_str();
  app.add_option("--drive-heartbeat-ms", drive_hb_ms, "0x1017 of the drives, ms")->capture_default_str();
  app.add_option("--step-timeout-ms", step_timeout_ms, "enable walk timeout per state, ms")
      ->capture_default_str();
  CLI11_PARSE(app, argc, argv);

  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  try {
    auto bus = can::open_bus(can_spec);
    std::vector<cia402::DriveMasterConfig> configs;
    for (unsigned n : nodes) {
      cia402::DriveMasterConfig c;
      c.node_id = static_cast<canopen::NodeId>(n);
      c.master_heartbeat_timeout_ms = static_cast<std::uint16_t>(hb_timeout_ms);
      c.drive_heartbeat_ms = static_cast<std::uint16_t>(drive_hb_ms);
      c.step_timeout = std::chrono::milliseconds(step_timeout_ms);
      c.sdo_timeout = std::chrono::milliseconds(2000);
      c.boot_timeout = std::chrono::milliseconds(10000);
      configs.push_back(c);
    }
    cia402::GroupConfig g;
    g.cycle_period_us = static_cast<std::uint32_t>(std::lround(period_s * 1e6));
    g.drive_heartbeat_timeout_ms = static_cast<std::uint16_t>(std::max(3 * drive_hb_ms, 500u));
    cia402::Cia402Group group(*bus, configs, g);
    group.bring_up();
    std::printf("READY\n");
    std::fflush(stdout);

    const auto period = std::chrono::microseconds(g.cycle_period_us);
    auto next = std::chrono::steady_clock::now();
    std::vector<cia402::DriveCommand> commands(group.size());
    unsigned incomplete = 0;
    for (unsigned k = 0; !g_stop && (cycles == 0 || k < cycles); ++k) {
      group.send_sync();
      const auto st = group.wait_for_cycle(next + period * 8 / 10);
      if (!st.complete) ++incomplete;
      if (st.any_fault) {
        for (std::size_t i = 0; i < group.size(); ++i) {
          const auto& s = group.state(i);
          if (s.fault) {
            std::fprintf(stderr, "drive node %u fault 0x%04X (statusword 0x%04X)\n",
                         group.drive(i).node_id(), s.fault_code, s.statusword);
          }
        }
        group.shutdown();
        return 1;
      }
      const double t = k * period_s;
      for (auto& c : commands) c.torque_nm = offset_nm + amplitude_nm * std::sin(2.0 * M_PI * frequency_hz * t);
      group.send_commands(commands);
      next += period;
      std::this_thread::sleep_until(next);
    }
    group.shutdown();
    std::printf("DONE incomplete_cycles=%u\n", incomplete);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "cia402_test_master: %s\n", e.what());
    return 1;
  }
  return 0;
}
