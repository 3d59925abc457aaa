#include "hil/controller/control_loop.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <optional>
#include <thread>

#include <spdlog/spdlog.h>

#include "hil/controller/bus_setup.hpp"
#include "hil/controller/sensor_frame.hpp"

namespace hil::controller {

namespace {
using Clock = std::chrono::steady_clock;
using control::Vector2;
}  // namespace

ControlLoop::ControlLoop(can::CanBus& bus, const ControllerProgramConfig& cfg, std::string interface_name)
    : bus_(bus),
      cfg_(cfg),
      interface_(std::move(interface_name)),
      law_(std::make_unique<control::SurfaceFinishingController>(cfg.control)),
      sensor_(bus, bus_setup(cfg).sensor) {}

ControlLoop::~ControlLoop() = default;

void ControlLoop::bring_up() {
  const auto setup = bus_setup(cfg_);
  try {
    group_ = std::make_unique<cia402::Cia402Group>(bus_, setup.drives, setup.group);
    group_->set_frame_sink([this](const can::ReceivedFrame& f) { sensor_.handle(f.frame); });
    group_->start_heartbeat();
    sensor_.start();
    group_->bring_up();
  } catch (...) {
    if (group_) group_->shutdown();
    group_.reset();
    throw;
  }
}

const ati::SensorInfo& ControlLoop::sensor_info() const { return sensor_.info(); }

LoopResult ControlLoop::run(const std::atomic<bool>& stop, CycleLog* log, const CycleObserver& on_cycle) {
  LoopResult result;
  if (!group_) {
    result.exit_code = 1;
    result.fault = "the drives were not brought up (ControlLoop::bring_up)";
    return result;
  }
  const double T = cfg_.pacing.period_s;
  const auto period = std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(T));
  const auto feedback_budget = std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(
      cfg_.pacing.realtime ? cfg_.pacing.deadline_fraction * T : cfg_.pacing.lockstep_timeout_s));

  // ---- lockstep: the task starts at a fixed SYNC number -----------------
  if (!cfg_.pacing.realtime) {
    const auto first_task_sync = static_cast<std::uint64_t>(cfg_.pacing.lockstep_start_sync);
    if (group_->cycle() + 1 > first_task_sync)
      spdlog::warn("bring-up took {} SYNCs, more than pacing.lockstep_start_sync = {}: this run starts later "
                   "than others of the scenario and is not reproducible; raise lockstep_start_sync",
                   group_->cycle(), first_task_sync);
    const std::array<cia402::DriveCommand, 2> zero{};
    while (group_->cycle() + 1 < first_task_sync && !stop.load(std::memory_order_relaxed)) {
      if (!group_->send_sync()) {
        result.exit_code = 1;
        result.fault = "cannot send SYNC on " + interface_;
        break;
      }
      const auto st = group_->wait_for_cycle(Clock::now() + feedback_budget);
      if (!st.complete || st.any_fault) {
        result.exit_code = 1;
        result.fault = st.any_fault ? "a drive reports a fault before the task started"
                                    : fmt::format("no TPDO from the drives within {:.3g} s of SYNC before "
                                                  "the task started; is the plant (or the drive) running on {}?",
                                                  cfg_.pacing.lockstep_timeout_s, interface_);
        break;
      }
      group_->send_commands(zero);
    }
    if (!result.fault.empty()) {
      stop_drives_and_close(log, result);
      return result;
    }
  }

  // ---- cyclic operation (nothing below throws) --------------------------
  const int tare_cycles = cfg_.devices.tare_samples;
  if (tare_cycles > 0) sensor_.tare_average(tare_cycles);
  const double task_s = law_->trajectory().total_duration_s() + cfg_.pacing.extra_time_s;
  const long task_cycles = static_cast<long>(std::ceil(task_s / T));
  const auto start = Clock::now();
  auto next_sync = start;
  result.total_cycles = tare_cycles + task_cycles;
  int consecutive_late = 0;
  std::array<hil::cia402::DriveCommand, 2> command{};
  hil::ati::FtSample last_sample;
  const Vector2 home = law_->trajectory().point_C();

  for (long k = 0; k < result.total_cycles; ++k) {
    if (stop.load(std::memory_order_relaxed)) {
      result.fault = "interrupted (SIGINT/SIGTERM)";
      result.exit_code = 130;
      break;
    }
    if (cfg_.pacing.realtime) {
      std::this_thread::sleep_until(next_sync);
    }
    const auto sync_time = Clock::now();
    const auto sync_number = group_->send_sync();  // 1 for the first SYNC ever (bring-up included)
    if (!sync_number) {
      result.fault = "cannot send SYNC on " + interface_;
      result.exit_code = 1;
      break;
    }
    if (!sensor_.request()) {
      result.fault = "cannot send the F/T sensor request";
      result.exit_code = 1;
      break;
    }
    std::optional<hil::ati::FtSample> sample;
    // The sensor's results, skipping the markers of samples already handled
    // as late in an earlier cycle (missing) and of streamed samples whose
    // second frame was lost (out of order): this cycle's sample may follow.
    auto next_sample = [&] {
      auto r = sensor_.poll_result();
      while (r && (r->status == hil::ati::SampleStatus::kMissing ||
                   r->status == hil::ati::SampleStatus::kOutOfOrder))
        r = sensor_.poll_result();
      return r;
    };
    const auto deadline = sync_time + feedback_budget;
    const auto st = group_->wait_for_cycle(deadline, [&] {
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
          if (st.missing_mask & (1u << i)) what += " " + std::to_string(cfg_.devices.drive_node_ids[i]);
      } else {
        what = "no F/T sensor reply (base 0x" + fmt::format("{:02X}", cfg_.devices.sensor_base) + ")";
      }
      if (!sample) sensor_.missing();
      // A late frame is tolerated for a few cycles in a row (the last
      // measurement is held, the cycle counts as an overrun); more is a fault.
      if (++consecutive_late > cfg_.pacing.max_late_cycles) {
        result.fault = fmt::format("cycle {}: {} within {:.1f} ms of SYNC, {} cycles in a row; is the plant "
                            "(or the drive) running on {}?",
                            k, what, budget_ms, consecutive_late, interface_);
        result.exit_code = 1;
        break;
      }
      late = true;
      ++result.late_cycles;
      result.longest_late_run = std::max(result.longest_late_run, consecutive_late);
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
        const auto& s = group_->state(i);
        if (s.fault || s.heartbeat_lost)
          result.fault = fmt::format("drive node {} reports {} (statusword 0x{:04X}, error code 0x{:04X})",
                              cfg_.devices.drive_node_ids[i], s.heartbeat_lost ? "a lost heartbeat" : "a fault",
                              s.statusword, s.fault_code);
      }
      result.exit_code = 1;
      break;
    }
    if (!sample->usable()) {
      result.fault = "F/T sensor: " + sample->describe();
      result.exit_code = 1;
      break;
    }
    last_sample = *sample;
    const auto compute_start = Clock::now();

    hil::control::Measurement m;
    m.period_s = T;
    m.t_s = k < tare_cycles ? 0.0 : static_cast<double>(k - tare_cycles) * T;
    m.q_rad = Vector2(group_->state(0).position_rad, group_->state(1).position_rad);
    m.qdot_rad_s = Vector2(group_->state(0).velocity_rad_s, group_->state(1).velocity_rad_s);
    const Vector2 f_world = hil::controller::wrench_to_world(sample->wrench, m.q_rad, cfg_.devices.sensor_mount_angle_rad);
    m.f_n_n = law_->constraint().n().dot(f_world);
    m.f_t_n = law_->constraint().t().dot(f_world);
    if (k == 0) {
      const Vector2 x0 = law_->trajectory().kinematics().forward(m.q_rad);
      if ((x0 - home).norm() > 0.02) {
        result.fault = fmt::format("the tool is at ({:.3f}, {:.3f}) m, {:.0f} mm from home C ({:.3f}, {:.3f}); "
                            "move the arm to C or set trajectory.home_m", x0[0], x0[1],
                            1e3 * (x0 - home).norm(), home[0], home[1]);
        result.exit_code = 1;
        break;
      }
    }
    const auto out = law_->step(m);
    command[0].torque_nm = out.tau_nm[0];
    command[1].torque_nm = out.tau_nm[1];
    if (k < tare_cycles) command = {};  // hold still while the sensor is tared
    group_->send_commands(command);
    const auto done = Clock::now();
    if (out.event)
      spdlog::info("t = {:.3f} s: {} -> {} ({})", out.event->t_s, hil::control::to_string(out.event->from),
                   hil::control::to_string(out.event->to), out.event->cause());

    int overrun = late ? 1 : 0;
    if (late) ++result.overruns;
    if (cfg_.pacing.realtime) {
      next_sync += period;
      if (done > next_sync) {
        if (!overrun) ++result.overruns;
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
    if (log) log->write(r);
    if (on_cycle) on_cycle(r, m.t_s);
    ++result.cycles;
  }
  stop_drives_and_close(log, result);
  result.wall_s = std::chrono::duration<double>(Clock::now() - start).count();
  return result;
}

void ControlLoop::stop_drives_and_close(CycleLog* log, LoopResult& result) {
  // Zero torque, quick stop, disable, NMT stop.
  group_->send_commands(std::array<cia402::DriveCommand, 2>{});
  group_->shutdown();
  group_->stop_heartbeat();
  // The drives are safe; now the log's writer may take its time. A log that
  // lost rows is the run's fault unless it already has one.
  try {
    if (log) log->close();
  } catch (const std::exception& e) {
    if (result.fault.empty()) {
      result.fault = e.what();
      result.exit_code = 1;
    } else {
      spdlog::error("{}", e.what());
    }
  }
}

}  // namespace hil::controller
