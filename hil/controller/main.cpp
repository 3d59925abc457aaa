// build/bin/controller: Pagilla & Yu's three-phase surface-finishing control
// driving two CiA 402 drives (CST) and an ATI Net CAN OEM F/T sensor.
//
// The same binary drives the emulated cell (build/bin/plant) or a real bus.
// One control cycle follows /work/shared/design/cycle.md (docs/cycle.md):
//   SYNC k -> (READ_SG) -> wait for TPDO1 of both drives + the wrench of
//   sample k -> law -> RPDO k (applied by the drives at SYNC k+1).
#include <signal.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>
#include <thread>

#include <CLI/CLI.hpp>
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include "control/surface_finishing_controller.hpp"
#include "drivers/ati/ft_sensor_master.hpp"
#include "drivers/can/bus_factory.hpp"
#include "drivers/cia402/cia402_group.hpp"
#include "hil/controller/bus_setup.hpp"
#include "hil/controller/controller_config.hpp"
#include "hil/controller/cycle_log.hpp"
#include "hil/controller/sensor_frame.hpp"

namespace {

std::atomic<bool> g_stop{false};
void on_signal(int) { g_stop = true; }

using Clock = std::chrono::steady_clock;
using hil::control::Vector2;

struct Options {
  std::string interface = "vcan0";
  std::string config_path;
  std::string log_path;
  std::string pacing;
  double period_s = 0.0;
  bool progress = false;
  bool check = false;
  std::string log_level = "info";
};

int run(const Options& opt) {
  hil::controller::ControllerProgramConfig cfg;
  try {
    cfg = hil::controller::load_controller_config(opt.config_path);
    if (!opt.pacing.empty()) cfg.pacing.realtime = opt.pacing == "realtime";
    if (opt.period_s > 0) cfg.pacing.period_s = opt.period_s;
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
    return 2;
  }
  std::unique_ptr<hil::control::SurfaceFinishingController> law;
  try {
    law = std::make_unique<hil::control::SurfaceFinishingController>(cfg.control);
  } catch (const std::exception& e) {
    spdlog::error("{}: {}", opt.config_path, e.what());
    return 2;
  }
  if (opt.check) {
    std::printf("controller: %s is valid (task %.2f s, period %.4f s, %s pacing)\n",
                opt.config_path.c_str(), law->trajectory().total_duration_s(), cfg.pacing.period_s,
                cfg.pacing.realtime ? "realtime" : "lockstep");
    return 0;
  }
  const double T = cfg.pacing.period_s;
  const auto period = std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(T));
  const auto feedback_budget = std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(
      cfg.pacing.realtime ? cfg.pacing.deadline_fraction * T : cfg.pacing.lockstep_timeout_s));

  std::unique_ptr<hil::can::CanBus> bus;
  try {
    bus = hil::can::open_bus(opt.interface);
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
    return 2;
  }
  hil::controller::CycleLog log(opt.log_path);

  // ---- bring-up (may throw; nothing is enabled yet) ----------------------
  const auto setup = hil::controller::bus_setup(cfg);
  const auto& sensor_cfg = setup.sensor;
  hil::ati::FtSensorMaster sensor(*bus, sensor_cfg);
  std::unique_ptr<hil::cia402::Cia402Group> group;
  try {
    group = std::make_unique<hil::cia402::Cia402Group>(*bus, setup.drives, setup.group);
    group->set_frame_sink([&](const hil::can::ReceivedFrame& f) { sensor.handle(f.frame); });
    group->start_heartbeat();
    const auto& info = sensor.start();
    spdlog::info("F/T sensor base 0x{:02X}: serial '{}', firmware {}.{}.{}, calibration {}", sensor_cfg.base,
                 info.serial, info.firmware.major, info.firmware.minor, info.firmware.build,
                 info.calibration_index);
    group->bring_up();
    spdlog::info("drives {} and {} in Operation enabled (CST), SYNC period {:.1f} ms, {} pacing",
                 cfg.devices.drive_node_ids[0], cfg.devices.drive_node_ids[1], T * 1e3,
                 cfg.pacing.realtime ? "realtime" : "lockstep");
  } catch (const std::exception& e) {
    spdlog::error("bring-up failed: {}", e.what());
    if (group) group->shutdown();
    return 1;
  }

  // ---- cyclic operation (nothing below throws) --------------------------
  const int tare_cycles = cfg.devices.tare_samples;
  if (tare_cycles > 0) sensor.tare_average(tare_cycles);
  const double task_s = law->trajectory().total_duration_s() + cfg.pacing.extra_time_s;
  const long task_cycles = static_cast<long>(std::ceil(task_s / T));
  const long total_cycles = tare_cycles + task_cycles;
  const auto start = Clock::now();
  auto next_sync = start;
  int exit_code = 0;
  std::string fault;
  long overruns = 0;
  long late_cycles = 0;
  int consecutive_late = 0;
  int longest_late_run = 0;  // most late cycles in a row (against pacing.max_late_cycles)
  std::array<hil::cia402::DriveCommand, 2> command{};
  hil::ati::FtSample last_sample;
  double next_progress_s = 0.0;
  const Vector2 home = law->trajectory().point_C();

  for (long k = 0; k < total_cycles; ++k) {
    if (g_stop) {
      fault = "interrupted (SIGINT/SIGTERM)";
      exit_code = 130;
      break;
    }
    if (cfg.pacing.realtime) {
      std::this_thread::sleep_until(next_sync);
    }
    const auto sync_time = Clock::now();
    const auto sync_number = group->send_sync();  // 1 for the first SYNC ever (bring-up included)
    if (!sync_number) {
      fault = "cannot send SYNC on " + opt.interface;
      exit_code = 1;
      break;
    }
    if (!sensor.request()) {
      fault = "cannot send the F/T sensor request";
      exit_code = 1;
      break;
    }
    std::optional<hil::ati::FtSample> sample;
    // The sensor's results, skipping the markers of samples already handled
    // as late in an earlier cycle (missing) and of streamed samples whose
    // second frame was lost (out of order): this cycle's sample may follow.
    auto next_sample = [&] {
      auto r = sensor.poll_result();
      while (r && (r->status == hil::ati::SampleStatus::kMissing ||
                   r->status == hil::ati::SampleStatus::kOutOfOrder))
        r = sensor.poll_result();
      return r;
    };
    const auto deadline = sync_time + feedback_budget;
    const auto st = group->wait_for_cycle(deadline, [&] {
      if (!sample) sample = next_sample();
      return sample.has_value();
    });
    if (!sample) sample = next_sample();
    bool late = false;
    if (!st.complete || !sample) {
      const double budget_ms = std::chrono::duration<double, std::milli>(feedback_budget).count();
      std::string what;
      // st.complete also waits for the sensor: a cycle whose drives all
      // answered is missing the sensor's reply.
      if (!st.complete && st.missing_mask != 0) {
        what = "no TPDO from drive(s)";
        for (std::size_t i = 0; i < 2; ++i)
          if (st.missing_mask & (1u << i)) what += " " + std::to_string(cfg.devices.drive_node_ids[i]);
      } else {
        what = "no F/T sensor reply (base 0x" + fmt::format("{:02X}", cfg.devices.sensor_base) + ")";
      }
      if (!sample) sensor.missing();
      // A late frame is tolerated for a few cycles in a row (the last
      // measurement is held, the cycle counts as an overrun); more is a fault.
      if (++consecutive_late > cfg.pacing.max_late_cycles) {
        fault = fmt::format("cycle {}: {} within {:.1f} ms of SYNC, {} cycles in a row; is the plant "
                            "(or the drive) running on {}?",
                            k, what, budget_ms, consecutive_late, opt.interface);
        exit_code = 1;
        break;
      }
      late = true;
      ++late_cycles;
      longest_late_run = std::max(longest_late_run, consecutive_late);
      if (!sample) {
        sample = last_sample;
        if (!sample->usable()) {  // late in the very first cycle: no force yet
          sample->status = hil::ati::SampleStatus::kOk;
          sample->wrench = hil::ati::Wrench{};
        }
      }
    } else {
      consecutive_late = 0;
    }
    if (st.any_fault) {
      for (std::size_t i = 0; i < 2; ++i) {
        const auto& s = group->state(i);
        if (s.fault || s.heartbeat_lost)
          fault = fmt::format("drive node {} reports {} (statusword 0x{:04X}, error code 0x{:04X})",
                              cfg.devices.drive_node_ids[i], s.heartbeat_lost ? "a lost heartbeat" : "a fault",
                              s.statusword, s.fault_code);
      }
      exit_code = 1;
      break;
    }
    if (!sample->usable()) {
      fault = "F/T sensor: " + sample->describe();
      exit_code = 1;
      break;
    }
    last_sample = *sample;
    const auto compute_start = Clock::now();

    hil::control::Measurement m;
    m.period_s = T;
    m.t_s = k < tare_cycles ? 0.0 : static_cast<double>(k - tare_cycles) * T;
    m.q_rad = Vector2(group->state(0).position_rad, group->state(1).position_rad);
    m.qdot_rad_s = Vector2(group->state(0).velocity_rad_s, group->state(1).velocity_rad_s);
    const Vector2 f_world = hil::controller::wrench_to_world(sample->wrench, m.q_rad, cfg.devices.sensor_mount_angle_rad);
    m.f_n_n = law->constraint().n().dot(f_world);
    m.f_t_n = law->constraint().t().dot(f_world);
    if (k == 0) {
      const Vector2 x0 = law->trajectory().kinematics().forward(m.q_rad);
      if ((x0 - home).norm() > 0.02) {
        fault = fmt::format("the tool is at ({:.3f}, {:.3f}) m, {:.0f} mm from home C ({:.3f}, {:.3f}); "
                            "move the arm to C or set trajectory.home_m", x0[0], x0[1],
                            1e3 * (x0 - home).norm(), home[0], home[1]);
        exit_code = 1;
        break;
      }
    }
    const auto out = law->step(m);
    command[0].torque_nm = out.tau_nm[0];
    command[1].torque_nm = out.tau_nm[1];
    if (k < tare_cycles) command = {};  // hold still while the sensor is tared
    group->send_commands(command);
    const auto done = Clock::now();
    if (out.event)
      spdlog::info("t = {:.3f} s: {} -> {} ({})", out.event->t_s, hil::control::to_string(out.event->from),
                   hil::control::to_string(out.event->to), out.event->cause());

    int overrun = late ? 1 : 0;
    if (late) ++overruns;
    if (cfg.pacing.realtime) {
      next_sync += period;
      if (done > next_sync) {
        if (!overrun) ++overruns;
        overrun = 1;
        // Do not try to catch up with a burst of SYNCs: skip to the next slot.
        while (next_sync < done) next_sync += period;
      }
    }
    hil::controller::CycleRecord r;
    r.k = k;
    // The plant's clock: it starts at the first SYNC (of the bring-up) and
    // advances T per SYNC, so the sample of SYNC j is at (j - 1)·T.
    r.t_s = static_cast<double>(*sync_number - 1) * T;
    r.phase = k < tare_cycles ? "tare" : hil::control::to_string(out.phase);
    r.segment = hil::control::to_string(out.segment);
    for (int i = 0; i < 2; ++i) {
      r.q[i] = m.q_rad[i];
      r.dq[i] = m.qdot_rad_s[i];
      r.qd[i] = out.q_d_rad[i];
      r.dqd[i] = out.qdot_d_rad_s[i];
      r.x[i] = out.x_m[i];
      r.xd[i] = out.x_d_m[i];
      r.f_world_n[i] = f_world[i];
      r.tau_nm[i] = command[i].torque_nm;
    }
    r.e_t_m = out.e_tangential_m;
    r.e_n_m = out.e_normal_m;
    r.f_n_n = m.f_n_n;
    r.f_t_n = m.f_t_n;
    for (int i = 0; i < 3; ++i) r.p_hat[i] = out.beta_hat[i];
    r.xi_hat = out.xi_hat;
    r.compute_us = std::chrono::duration<double, std::micro>(done - compute_start).count();
    r.cycle_us = std::chrono::duration<double, std::micro>(done - sync_time).count();
    r.overrun = overrun;
    r.wall_s = std::chrono::duration<double>(done - start).count();
    log.write(r);
    if (opt.progress && m.t_s >= next_progress_s) {
      std::printf("progress t=%.2f/%.2f s phase=%s f_n=%.1f N\n", m.t_s, task_s, r.phase, m.f_n_n);
      std::fflush(stdout);
      next_progress_s += 0.25;
    }
  }
  // ---- stop: zero torque, quick stop, disable, NMT stop ------------------
  group->send_commands(std::array<hil::cia402::DriveCommand, 2>{});
  group->shutdown();
  group->stop_heartbeat();
  // The drives are safe; now the log's writer may take its time.
  try {
    log.close();
  } catch (const std::exception& e) {
    if (fault.empty()) {
      fault = e.what();
      exit_code = 1;
    } else {
      spdlog::error("{}", e.what());
    }
  }
  const double wall_s = std::chrono::duration<double>(Clock::now() - start).count();
  if (!fault.empty()) {
    spdlog::error("{}; torque set to zero, drives disabled", fault);
    return exit_code;
  }
  spdlog::info("task done: {} cycles in {:.2f} s wall ({:.1f}x real time), {} overruns ({} with late feedback, "
               "at most {} in a row of the {} allowed)",
               total_cycles, wall_s, static_cast<double>(total_cycles) * T / wall_s, overruns, late_cycles,
               longest_late_run, cfg.pacing.max_late_cycles);
  if (cfg.pacing.realtime) std::printf("overruns %ld of %ld cycles\n", overruns, total_cycles);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Surface-finishing controller (Pagilla & Yu 2001): brings up two CiA 402 drives in "
               "cyclic synchronous torque mode and an ATI Net CAN OEM F/T sensor, then runs the "
               "three-phase task as the SYNC producer."};
  Options opt;
  app.add_option("--can", opt.interface, "CAN interface (vcan0, can0) or bus spec (see drivers/can/bus_factory.hpp)")
      ->capture_default_str();
  app.add_option("--config", opt.config_path, "Scenario file (TOML); the controller reads [trajectory] "
                 "[controller] [pacing] and the geometry/node IDs from [robot] [workpiece] [devices]")
      ->required()->check(CLI::ExistingFile);
  app.add_option("--log", opt.log_path, "Per-cycle CSV log (time, phase, q, desired, errors, f_n, f_t, "
                 "estimates, torques, timing)");
  app.add_option("--pacing", opt.pacing, "Override [pacing] mode: realtime (SYNC every period on the "
                 "monotonic clock) or lockstep (next SYNC as soon as the torques are out)")
      ->check(CLI::IsMember({"lockstep", "realtime"}));
  app.add_option("--period-s", opt.period_s, "Override [pacing] period_s, the control period [s]");
  app.add_flag("--progress", opt.progress, "Print 'progress t=... phase=...' lines on stdout (for hil run)");
  app.add_flag("--check", opt.check, "Only check the configuration and exit");
  app.add_option("--log-level", opt.log_level, "trace, debug, info, warn, error")->capture_default_str();
  CLI11_PARSE(app, argc, argv);
  // Logs on stderr; stdout carries only the --progress lines and results.
  spdlog::set_default_logger(spdlog::stderr_color_mt("controller"));
  spdlog::set_level(spdlog::level::from_str(opt.log_level));
  spdlog::set_pattern("[controller] %^%l%$ %v");
  struct sigaction sa {};
  sa.sa_handler = on_signal;
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
  return run(opt);
}
