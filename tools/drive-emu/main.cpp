// drive-emu: one emulated CiA 402 servo drive (Cyclic Synchronous Torque)
// with a simple load J q̈ = τ − B q̇, on a CAN bus, so any CANopen master
// can be tried against it.
//
// Physics (tools/drive-emu/synced_load.hpp): at each SYNC the load is
// advanced over the period that ended there with the torque latched at the
// SYNC before: 0x1006 when a master or --period-s set it, else (0x1006 = 0,
// the default, as real drives ship) the wall-clock time that really passed
// between the two SYNCs. Safety supervision (master heartbeat 0x1016, SYNC
// loss once 0x1006 is set, inhibit/heartbeat timers) runs on the wall
// clock: the receive loop wakes at least every millisecond and calls
// Cia402Drive::process(now).
#include <atomic>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <iostream>
#include <string>

#include <CLI/CLI.hpp>
#include <spdlog/spdlog.h>

#include "drivers/can/bus_factory.hpp"
#include "drivers/canopen/wall_clock.hpp"
#include "drivers/cell/can_id_layout.hpp"
#include "drivers/cia402/cia402_drive.hpp"
#include "tools/drive-emu/load_model.hpp"
#include "tools/drive-emu/synced_load.hpp"

namespace {

std::atomic<bool> g_stop{false};
extern "C" void on_signal(int) { g_stop = true; }

}  // namespace

int main(int argc, char** argv) {
  using namespace hil;
  CLI::App app{
      "drive-emu: one emulated CiA 402 servo drive in Cyclic Synchronous Torque mode (CST, mode 10)\n"
      "driving an inertia with viscous friction (J q'' = tau - B q'). CANopen node: boot-up, NMT,\n"
      "SDO server, RPDO1 {0x6040 controlword, 0x6071 target torque}, TPDO1 {0x6064 position,\n"
      "0x606C velocity} every SYNC, TPDO2 {0x6041 statusword, 0x6077 torque actual} on change,\n"
      "heartbeat, EMCY. 0x1006 starts at 0, as on real drives: then no SYNC period is assumed and\n"
      "the load integrates the time that passed between SYNCs; once a master (or --period-s) sets\n"
      "0x1006, one 0x1006 is integrated per SYNC. The drive faults (torque zero, EMCY) on a master\n"
      "heartbeat timeout (0x1016), on NMT stop, or, once 0x1006 is set, when no SYNC arrives for\n"
      "more than 0x2000 x 0x1006 while enabled. Object dictionary: drivers/cia402/drive.eds."};
  std::string can_spec;
  unsigned node_id = 1, master_node_id = 0x7F;
  double period_s = 0.0;  // 0x1006 = 0: none
  double inertia = 0.01, viscous = 0.001;
  double rated_torque_nm = 100.0;
  unsigned max_torque_permille = 1000;
  unsigned counts_per_rev = 156400;
  unsigned sync_timeout_factor = 3;
  unsigned heartbeat_ms = 0;
  double initial_position_rad = 0.0;
  std::string log_level = "info";
  bool print_eds = false;
  bool can_fd = false;

  app.add_option("--can", can_spec,
                 "CAN bus: a SocketCAN interface (vcan0, can0; options as vcan0,own) or "
                 "loopback:NAME (in-process; only useful in tests)");
  app.add_option("--node-id", node_id, "CANopen node ID of this drive, 1..127")
      ->check(CLI::Range(1u, 127u))
      ->capture_default_str();
  app.add_option("--master-node", master_node_id,
                 "CANopen node ID of the master on the bus; a --node-id equal to it is refused (the two "
                 "would share every COB-ID, the heartbeat 0x700 + id among them)")
      ->check(CLI::Range(1u, 127u))
      ->capture_default_str();
  app.add_option("--period-s", period_s,
                 "default communication cycle period 0x1006 in seconds, 1e-4..4000, or 0 for none "
                 "(0x1006 = 0, as real drives ship: no SYNC supervision, and the load integrates the "
                 "time that really passed between SYNCs). A master may write 0x1006; while it is set "
                 "the load integrates 0x1006 per SYNC and a SYNC gap over 0x2000 x 0x1006 faults")
      ->check(CLI::Range(0.0, 4000.0))
      ->check(CLI::Validator(
          [](std::string& text) -> std::string {
            double v = -1.0;
            try {
              v = std::stod(text);
            } catch (const std::exception&) {
            }
            return v == 0.0 || (v >= 1e-4 && v <= 4000.0)
                       ? std::string()
                       : "--period-s " + text + " s: give 0 (none) or a period from 1e-4 to 4000 s";
          },
          "0 or 1e-4..4000"))
      ->default_str("0 (none)");
  app.add_option("--inertia-kgm2", inertia, "load inertia J in kg·m² (> 0)")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app.add_option("--viscous-nms", viscous, "viscous friction B in N·m·s/rad (>= 0)")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  app.add_option("--rated-torque-nm", rated_torque_nm,
                 "motor rated torque 0x6076 in N·m (stored as mN·m); torques on the bus are "
                 "per mille of it")
      ->check(CLI::Range(0.001, 4.0e6))
      ->capture_default_str();
  app.add_option("--max-torque-permille", max_torque_permille,
                 "max torque 0x6072 in per mille of the rated torque (target torques above are "
                 "clamped and flagged in statusword bit 11)")
      ->check(CLI::Range(0u, 32767u))
      ->capture_default_str();
  app.add_option("--counts-per-rev", counts_per_rev,
                 "encoder increments per revolution 0x608F:01 (position 0x6064 and velocity "
                 "0x606C are in these increments)")
      ->check(CLI::Range(1u, 0x7FFFFFFFu))
      ->capture_default_str();
  app.add_option("--sync-timeout-factor", sync_timeout_factor,
                 "0x2000: fault when no SYNC for more than this many 0x1006 periods while enabled "
                 "(0 = off; no effect while 0x1006 = 0)")
      ->check(CLI::Range(0u, 255u))
      ->capture_default_str();
  app.add_option("--heartbeat-ms", heartbeat_ms,
                 "default producer heartbeat time 0x1017 in ms (0 = off until a master sets it)")
      ->check(CLI::Range(0u, 65535u))
      ->capture_default_str();
  app.add_option("--initial-position-rad", initial_position_rad, "load position at start, rad")
      ->capture_default_str();
  app.add_option("--log-level", log_level, "trace, debug, info, warn, error, off")
      ->check(CLI::IsMember({"trace", "debug", "info", "warn", "error", "critical", "off"}))
      ->capture_default_str();
  app.add_flag("--fd", can_fd,
               "CAN FD (CiA 1301): open the bus with CAN FD frames (the interface needs MTU 72) and send the "
               "PDOs as FD frames with bit-rate switching; mappings may then hold up to 64 bytes");
  app.add_flag("--print-eds", print_eds,
               "print the EDS of the drive with these parameters to stdout and exit (with the "
               "defaults this is drivers/cia402/drive.eds)");
  CLI11_PARSE(app, argc, argv);

  cia402::DriveParameters params;
  params.node_id = static_cast<canopen::NodeId>(node_id);
  params.communication_cycle_period_us = static_cast<std::uint32_t>(std::lround(period_s * 1e6));
  params.rated_torque_mnm = static_cast<std::uint32_t>(std::lround(rated_torque_nm * 1000.0));
  params.max_torque_permille = static_cast<std::uint16_t>(max_torque_permille);
  params.encoder_increments = counts_per_rev;
  params.sync_timeout_factor = static_cast<std::uint8_t>(sync_timeout_factor);
  params.producer_heartbeat_ms = static_cast<std::uint16_t>(heartbeat_ms);
  params.can_fd = can_fd;

  try {
    if (print_eds) {
      std::cout << cia402::generate_drive_eds(params);
      return 0;
    }
    if (can_spec.empty()) {
      std::cerr << "drive-emu: --can IFACE is required (e.g. --can vcan0); see --help\n";
      return 2;
    }
    cell::require_free_can_id_layout(cell::CanIdLayout{
        {{static_cast<std::uint8_t>(master_node_id), "master", "", "--master-node"},
         {static_cast<std::uint8_t>(node_id), "drive", "this drive", "--node-id", can_fd}}, std::nullopt});
    spdlog::set_level(spdlog::level::from_str(log_level));
    spdlog::set_pattern("[%H:%M:%S.%e] [drive-emu " + std::to_string(node_id) + "] [%l] %v");

    drive_emu::SyncedLoad load(drive_emu::Load{inertia, viscous},
                               drive_emu::LoadState{initial_position_rad, 0.0});

    can::BusSpec spec = can::parse_bus_spec(can_spec);
    if (can_fd && spec.kind == can::BusSpec::Kind::kSocketCan) spec.socketcan.fd = true;
    std::unique_ptr<can::CanBus> bus = can::open_bus(spec);
    cia402::Cia402Drive drive(*bus, params);
    drive.set_state_callback([](cia402::PowerState from, cia402::PowerState to, int transition) {
      spdlog::info("power state {} -> {} (transition {})", cia402::to_string(from),
                   cia402::to_string(to), transition);
    });
    drive.set_fault_callback([](std::uint16_t code, cia402::PowerState before) {
      spdlog::warn("fault 0x{:04X} in state '{}': torque zero, EMCY sent", code,
                   cia402::to_string(before));
    });
    drive.set_cycle_callback([&](cia402::Cia402Drive& d, const canopen::SyncEvent&) {
      load.on_sync(d);  // [t_k-1, t_k] integrated, the state at t_k reported
      if (load.syncs() % 1000 == 0) {
        spdlog::debug("cycle {}: q = {:.6f} rad, qd = {:.6f} rad/s, tau = {:.4f} N·m, dt = {:.6f} s",
                      load.syncs(), load.state().position_rad, load.state().velocity_rad_s,
                      load.held_torque_nm(), d.sync_period_s());
      }
    });

    std::signal(SIGINT, on_signal);
    std::signal(SIGTERM, on_signal);
    canopen::WallClock clock;
    drive.start(clock.now_us());
    spdlog::info("node {} on {}: rated {} N·m, max {} per mille, {} counts/rev, J = {} kg·m², "
                 "B = {} N·m·s/rad, 0x1006 = {} us{}",
                 node_id, bus->name(), rated_torque_nm, max_torque_permille, counts_per_rev,
                 inertia, viscous, params.communication_cycle_period_us,
                 params.communication_cycle_period_us == 0
                     ? " (none: no SYNC supervision, the time between SYNCs is integrated)"
                     : "");
    canopen::NmtState last_nmt = drive.nmt_state();
    while (!g_stop) {
      can::BusErrorEvent error;
      const auto rf = bus->receive_frame(std::chrono::microseconds(1000), &error);
      if (rf) drive.handle(rf->frame, clock.now_us());
      if (!error.description.empty()) spdlog::warn("bus error: {}", error.description);
      drive.process(clock.now_us());
      if (drive.nmt_state() != last_nmt) {
        spdlog::info("NMT {} -> {}", canopen::to_string(last_nmt),
                     canopen::to_string(drive.nmt_state()));
        last_nmt = drive.nmt_state();
      }
    }
    spdlog::info("stopping after {} SYNCs (signal)", drive.statistics().syncs);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "drive-emu: %s\n", e.what());
    return 1;
  }
  return 0;
}
