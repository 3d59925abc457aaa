// build/bin/plant --can IFACE --config FILE [--truth FILE] [--profile FILE]
//
// The emulated cell: the ODE physics of plant/ behind two CiA 402 drives and
// one ATI F/T sensor on one CAN interface (plant_host.hpp). It integrates one
// control period per SYNC and never reads a clock for the physics; a wall
// clock only feeds the drives' safety supervision (SYNC loss, heartbeat).
// Ends on SIGINT/SIGTERM (exit 0, after flushing the ground truth and the
// finished profile) and, with --exit-on-nmt-stop, when both drives have been
// put in NMT Stopped. --check validates the configuration and exits.
#include <atomic>
#include <csignal>
#include <cstdio>
#include <iostream>
#include <memory>
#include <string>

#include <CLI/CLI.hpp>
#include <spdlog/spdlog.h>

#include "drivers/can/bus_factory.hpp"
#include "plant/ground_truth.hpp"
#include "plant/warm_up.hpp"
#include "plant/plant_config.hpp"
#include "plant/plant_host.hpp"
#include "plant/plant_loop.hpp"

namespace {
std::atomic<bool> g_stop{false};
extern "C" void on_signal(int) { g_stop = true; }
}  // namespace

int main(int argc, char** argv) {
  using namespace hil;
  CLI::App app{
      "plant: the emulated surface-finishing cell. ODE model of the Pagilla & Yu arm, the workpiece\n"
      "(contact, impacts, restitution), the grinding/cutting process with material removal, behind two\n"
      "emulated CiA 402 drives (CST) and an emulated ATI Net CAN OEM F/T sensor on one CAN interface.\n"
      "One control period (0x1006) is integrated per SYNC. Model and every configuration key:\n"
      "docs/plant.md."};
  std::string can_spec, config_path, truth_path, profile_path, log_level = "info";
  bool check = false, exit_on_nmt_stop = false;
  int truth_decimation = 1;
  app.add_option("--can", can_spec, "CAN interface (vcan0, can0) or loopback:NAME");
  app.add_option("--config", config_path, "scenario file (TOML): [robot] [tool] [workpiece] [process] [devices] [plant]")
      ->required();
  app.add_option("--truth", truth_path, "write the ground truth CSV here (one row per plant.truth_period_s)");
  app.add_option("--truth-decimation", truth_decimation, "write every n-th truth row")
      ->check(CLI::Range(1, 1000000))
      ->capture_default_str();
  app.add_option("--profile", profile_path, "write the finished stock profile CSV here at the end");
  app.add_flag("--check", check, "validate the configuration and exit (0: valid)");
  app.add_flag("--exit-on-nmt-stop", exit_on_nmt_stop, "exit when both drives are put in NMT Stopped");
  app.add_option("--log-level", log_level, "trace, debug, info, warn, error, off")
      ->check(CLI::IsMember({"trace", "debug", "info", "warn", "error", "critical", "off"}))
      ->capture_default_str();
  CLI11_PARSE(app, argc, argv);
  spdlog::set_level(spdlog::level::from_str(log_level));
  spdlog::set_pattern("[%H:%M:%S.%e] [plant] [%l] %v");

  plant::PlantConfig config;
  try {
    config = plant::load_plant_config(config_path);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "plant: %s\n", e.what());
    return 2;
  }
  if (check) {
    std::printf("plant: %s is valid\n", config_path.c_str());
    return 0;
  }
  if (can_spec.empty()) {
    std::fprintf(stderr, "plant: --can IFACE is required (e.g. --can vcan0); see --help\n");
    return 2;
  }
  try {
    std::unique_ptr<can::CanBus> bus = can::open_bus(can_spec);
    // Before the bus is served: the first periods' one-off costs (page
    // faults, cold caches, an emulator's code translation) on a scratch cell.
    const plant::WarmUpReport warm = plant::warm_up(config);
    spdlog::info("warmed up: {} periods ({}) in {:.1f} ms", warm.periods,
                 warm.contact ? "free motion and contact" : "free motion; the surface is out of reach",
                 warm.wall_s * 1e3);
    plant::PlantHost host(*bus, config);
    std::unique_ptr<plant::TruthCsvWriter> truth;
    if (!truth_path.empty()) {
      truth = std::make_unique<plant::TruthCsvWriter>(truth_path, host.cell().joint_count(), truth_decimation);
      host.cell().set_truth_sink(truth.get());
    }
    std::signal(SIGINT, on_signal);
    std::signal(SIGTERM, on_signal);
    std::string drives;
    for (const auto& d : config.devices.list.drives) drives += (drives.empty() ? "" : ", ") + std::to_string(d.node_id);
    spdlog::info("{} cell on {}: drives {}, sensor {} base 0x{:02X}, zeta {} m, rigidity k = {:.3g} N/m, step {} s",
                 config.robot.model, bus->name(), drives, hil::cell::to_string(config.devices.list.sensor.kind),
                 config.devices.list.sensor.base, config.workpiece.zeta_m,
                 config.workpiece.workpiece_stiffness_n_per_m(), config.sim.step_s);
    const plant::PhysicsTiming timing =
        plant::serve_bus(host, *bus, g_stop, plant::PlantLoopOptions{exit_on_nmt_stop});
    if (!profile_path.empty())
      host.cell().profile().write_csv(profile_path, config.process.target_height_m, config.workpiece.thickness_m);
    if (timing.periods > 0) {
      const double mean_s = timing.mean_s();
      const double period_s = config.sim.period_s;
      spdlog::info("physics per period: mean {:.3f} ms, max {:.3f} ms (period ending t = {:.3f} s), first {:.3f} ms "
                   "wall for {:.1f} ms simulated ({:.1f}x real time)",
                   mean_s * 1e3, timing.max_s * 1e3, timing.max_at_s, timing.first_s * 1e3, period_s * 1e3,
                   period_s / mean_s);
      if (mean_s > 0.8 * period_s)
        spdlog::warn("the physics alone takes {:.0f} % of the period on this machine: realtime pacing cannot be "
                     "held here (use lockstep, a larger plant.step_s or a faster machine)", 100.0 * mean_s / period_s);
    }
    spdlog::info("stopped after {} SYNCs, t = {:.3f} s, removed {:.4g} m³", host.stats().syncs,
                 host.cell().time_s(), host.cell().removed_volume_m3());
    if (truth) truth->close();  // throws if a row was lost: a run must not pass with a gap in its truth
  } catch (const std::exception& e) {
    std::fprintf(stderr, "plant: %s\n", e.what());
    return 1;
  }
  return 0;
}
