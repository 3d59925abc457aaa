// build/bin/plant --can IFACE --config FILE [--truth FILE] [--profile FILE]
//
// The emulated cell: the ODE physics of plant/ behind two CiA 402 drives and
// one ATI F/T sensor on one CAN interface (plant_host.hpp). It integrates one
// control period per SYNC and never reads a clock for the physics; a wall
// clock only feeds the drives' safety supervision (SYNC loss, heartbeat).
// Ends on SIGINT/SIGTERM (exit 0, after flushing the ground truth and the
// finished profile) and, with --exit-on-nmt-stop, when both drives have been
// put in NMT Stopped. SIGUSR1 says the master is gone under realtime pacing
// (`hil run` sends it when the controller died): from then the cell keeps
// time on the wall clock, so the truth shows the drives' fault reaction
// (docs/safety.md). --check validates the configuration and exits.
#include <atomic>
#include <csignal>
#include <cstdio>
#include <memory>
#include <string>

#include <CLI/CLI.hpp>
#include <spdlog/spdlog.h>

#include "drivers/can/bus_factory.hpp"
#include "drivers/cell/cell_bus.hpp"
#include "plant/plant_config.hpp"
#include "plant/plant_session.hpp"

namespace {
std::atomic<bool> g_stop{false};
std::atomic<bool> g_master_lost{false};
extern "C" void on_signal(int) { g_stop = true; }
extern "C" void on_master_lost(int) { g_master_lost = true; }
}  // namespace

int main(int argc, char** argv) {
  using namespace hil;
  CLI::App app{
      "plant: the emulated surface-finishing cell. ODE model of the Pagilla & Yu arm, the workpiece\n"
      "(contact, impacts, restitution), the grinding/cutting process with material removal, behind two\n"
      "emulated CiA 402 drives (CST) and an emulated ATI Net CAN OEM F/T sensor on one CAN interface.\n"
      "One control period is integrated per SYNC: the drives' 0x1006 once a master wrote it, else\n"
      "[pacing] period_s (the drives start with 0x1006 = 0: no SYNC supervision until a master sets\n"
      "it). Signals: SIGINT/SIGTERM end it (truth and profile flushed, exit 0); SIGUSR1 says the master\n"
      "is gone under realtime pacing: the cell then keeps time on the wall clock so the truth shows the\n"
      "drives' own fault reaction (docs/safety.md). Model and every configuration key: docs/plant.md."};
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
  std::unique_ptr<can::CanBus> bus;
  try {
    bus = hil::cell::open_cell_bus(can_spec, config.devices.list.can_fd);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "plant: %s\n", e.what());
    return 1;
  }
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  std::signal(SIGUSR1, on_master_lost);
  const plant::PlantSessionOptions options{truth_path,       profile_path, truth_decimation,
                                           exit_on_nmt_stop, nullptr,      &g_master_lost};
  const plant::PlantSessionResult result = plant::run_plant_session(*bus, config, options, g_stop);
  if (result.exit_status != 0) {
    std::fprintf(stderr, "plant: %s\n", result.error.c_str());
    return result.exit_status;
  }
  return 0;
}
