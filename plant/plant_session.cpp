#include "plant/plant_session.hpp"

#include <algorithm>
#include <memory>

#include <spdlog/spdlog.h>

#include "drivers/cell/can_id_layout.hpp"
#include "plant/ground_truth.hpp"
#include "plant/plant_host.hpp"
#include "plant/warm_up.hpp"

namespace hil::plant {
namespace {

void log_timing(spdlog::logger& log, const PhysicsTiming& timing, double period_s) {
  if (timing.periods == 0) return;
  const double mean_s = timing.mean_s();
  log.info("physics per period: mean {:.3f} ms, max {:.3f} ms (period ending t = {:.3f} s), first {:.3f} ms "
           "wall for {:.1f} ms simulated ({:.1f}x real time)",
           mean_s * 1e3, timing.max_s * 1e3, timing.max_at_s, timing.first_s * 1e3, period_s * 1e3,
           period_s / mean_s);
  if (mean_s > 0.8 * period_s)
    log.warn("the physics alone takes {:.0f} % of the period on this machine: realtime pacing cannot be "
             "held here (use lockstep, a larger plant.step_s or a faster machine)", 100.0 * mean_s / period_s);
}

// What the loop recorded instead of logging in the cycle: the drives' fault
// reactions, a bad 0x1006, bus errors, why it ended.
void log_events(spdlog::logger& log, const PlantHost& host, const PhysicsTiming& timing, const PlantConfig& config) {
  const auto& st = host.stats();
  for (std::size_t i = 0; i < std::min(st.fault_count, PlantHostStats::kMaxFaultEvents); ++i)
    log.warn("t = {:.3f} s: drive node {} faulted (EMCY 0x{:04X}), torque zero", st.faults[i].t_s,
             st.faults[i].node_id, st.faults[i].code);
  if (st.fault_count > PlantHostStats::kMaxFaultEvents)
    log.warn("{} more drive faults not listed", st.fault_count - PlantHostStats::kMaxFaultEvents);
  if (st.bad_periods > 0)
    log.error("0x1006 = {} s is not a whole number of plant steps ({} s) in {} periods; used {} s",
              st.bad_period_s, config.sim.step_s, st.bad_periods, config.sim.period_s);
  if (timing.bus_errors > 0)
    log.warn("{} bus error event(s), the first: {}", timing.bus_errors, timing.first_bus_error);
  if (timing.ended_on_nmt_stop) log.info("both drives NMT Stopped: ended");
  if (st.periods_without_sync > 0)
    log.warn("the master was lost: {} periods integrated on the wall clock after its last SYNC", st.periods_without_sync);
}

PlantSessionResult serve(can::CanBus& bus, const PlantConfig& config, const PlantSessionOptions& options,
                         const std::atomic<bool>& stop, spdlog::logger& log) {
  hil::cell::require_free_can_id_layout(config.devices.list);  // no shared CAN ID, before anything is sent
  // Before the bus is served: the first periods' one-off costs (page
  // faults, cold caches, an emulator's code translation) on a scratch cell.
  const WarmUpReport warm = warm_up(config);
  log.info("warmed up: {} periods ({}) in {:.1f} ms", warm.periods,
           warm.contact ? "free motion and contact" : "free motion; the surface is out of reach",
           warm.wall_s * 1e3);
  PlantHost host(bus, config);
  std::unique_ptr<TruthCsvWriter> truth;
  if (!options.truth_path.empty()) {
    truth = std::make_unique<TruthCsvWriter>(options.truth_path, host.cell().joint_count(), options.truth_decimation,
                                             host.cell().robot().has_external_lift());
    host.cell().set_truth_sink(truth.get());
  }
  std::string drives;
  for (const auto& d : config.devices.list.drives) drives += (drives.empty() ? "" : ", ") + std::to_string(d.node_id);
  const auto& sensor = config.devices.list.sensor;
  const bool cia401 = sensor.kind == hil::cell::ForceSensorKind::kCia401AnalogInput;
  log.info("{} cell on {}: drives {}, sensor {} {} 0x{:02X}, zeta {} m, rigidity k = {:.3g} N/m, step {} s",
           config.robot.model, bus.name(), drives, hil::cell::to_string(sensor.kind), cia401 ? "node" : "base",
           cia401 ? sensor.node_id : sensor.base, config.workpiece.zeta_m,
           config.workpiece.workpiece_stiffness_n_per_m(), config.sim.step_s);
  PlantSessionResult result;
  result.timing = serve_bus(host, bus, stop, PlantLoopOptions{options.exit_on_nmt_stop, options.master_lost});
  if (!options.profile_path.empty())
    host.cell().profile().write_csv(options.profile_path, config.process.target_height_m,
                                    config.workpiece.thickness_m);
  log_events(log, host, result.timing, config);
  log_timing(log, result.timing, config.sim.period_s);
  result.syncs = host.stats().syncs;
  result.sim_time_s = host.cell().time_s();
  result.removed_volume_m3 = host.cell().removed_volume_m3();
  log.info("stopped after {} SYNCs, t = {:.3f} s, removed {:.4g} m³", result.syncs, result.sim_time_s,
           result.removed_volume_m3);
  host.cell().set_truth_sink(nullptr);
  if (truth) truth->close();  // throws if a row was lost: a run must not pass with a gap in its truth
  return result;
}

}  // namespace

PlantSessionResult run_plant_session(can::CanBus& bus, const PlantConfig& config,
                                     const PlantSessionOptions& options, const std::atomic<bool>& stop) {
  spdlog::logger& log = options.log ? *options.log : *spdlog::default_logger_raw();
  try {
    return serve(bus, config, options, stop, log);
  } catch (const std::exception& e) {
    PlantSessionResult failed;
    failed.exit_status = 1;
    failed.error = e.what();
    return failed;
  }
}

}  // namespace hil::plant
