#include "hil/controller/control_loop.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <thread>

#include <spdlog/spdlog.h>

#include "drivers/can/loopback_bus.hpp"
#include "hil/controller/bus_setup.hpp"

namespace hil::controller {

// Everything one run's cycles share; set up before the first SYNC of the task.
struct ControlLoop::CycleState {
  Clock::duration period{};
  Clock::duration feedback_budget{};
  Clock::time_point start{};
  Clock::time_point next_sync{};
  Clock::time_point sync_time{};
  int tare_cycles = 0;
  int consecutive_late = 0;
  bool late = false;
  hil::control::CellMeasurement m;
  std::array<double, hil::control::kMaxJoints> zero_torque_nm{};
  std::array<double, hil::control::kMaxJoints> hold_torque_nm{};
};

int exit_code(const LoopResult& result) noexcept {
  switch (result.outcome) {
    case LoopOutcome::kDone: return 0;
    case LoopOutcome::kFault: return 1;
    case LoopOutcome::kInterrupted: return 130;
  }
  return 1;
}

ControlLoop::ControlLoop(can::CanBus& bus, const ControllerProgramConfig& cfg, std::string interface_name)
    : ControlLoop(bus, cfg, std::move(interface_name), make_law(cfg)) {}

ControlLoop::ControlLoop(can::CanBus& bus, const ControllerProgramConfig& cfg, std::string interface_name,
                         std::unique_ptr<hil::control::CellLaw> law)
    : cfg_(cfg), interface_(std::move(interface_name)), law_(std::move(law)),
      loopback_(dynamic_cast<can::LoopbackBus*>(&bus)) {
  if (!law_) throw ControllerConfigError("internal: ControlLoop without a law");
  hardware_ = std::make_unique<CellHardware>(bus, hardware_config(cfg));
  require_law_fits_devices(*law_, cfg);
}

ControlLoop::~ControlLoop() = default;

// The law holds the arm from the drives' first powered SYNC (its brakes
// open then): no cycle of the walk leaves an arm under gravity unheld.
void ControlLoop::bring_up() {
  hardware_->activate([this](const hil::control::CellMeasurement& m, std::span<double> torque_nm) {
    law_->hold(m, torque_nm);
  });
}

CycleLogLayout ControlLoop::log_layout() const {
  const auto signals = law_->signals();
  return CycleLogLayout{hardware_->joint_count(), {signals.begin(), signals.end()}};
}

void ControlLoop::fail(LoopResult& result, const HardwareFault& cause, std::string what) const {
  result.outcome = LoopOutcome::kFault;
  result.cause = cause;
  result.fault = std::move(what);
}

// Lockstep: cycles (drives only) holding the arm (CellLaw::hold; zero
// torque for Pagilla) up to SYNC pacing.lockstep_start_sync, so every run of
// a scenario starts its task at the same plant time whatever the bring-up took.
bool ControlLoop::pad_to_task_start(const std::atomic<bool>& stop, LoopResult& result) {
  const auto first_task_sync = static_cast<std::uint64_t>(cfg_.pacing.lockstep_start_sync);
  if (hardware_->sync_count() + 1 > first_task_sync)
    spdlog::warn("bring-up took {} SYNCs, more than pacing.lockstep_start_sync = {}: this run starts later "
                 "than others of the scenario and is not reproducible; raise lockstep_start_sync",
                 hardware_->sync_count(), first_task_sync);
  const auto budget = std::chrono::duration_cast<Clock::duration>(
      std::chrono::duration<double>(cfg_.pacing.lockstep_timeout_s));
  hil::control::CellMeasurement m;
  m.period_s = cfg_.pacing.period_s;
  std::array<double, hil::control::kMaxJoints> hold_nm{};
  while (hardware_->sync_count() + 1 < first_task_sync && !stop.load(std::memory_order_relaxed)) {
    const HardwareResult r = hardware_->read(Clock::now() + budget, m, /*with_sensor=*/false);
    if (r.fault.kind == HardwareFault::Kind::kSyncSendFailed) {
      fail(result, r.fault, "cannot send SYNC on " + interface_);
      return false;
    }
    if (!r.ok()) {
      fail(result, r.fault,
           r.status == HardwareStatus::kError
               ? "a drive reports a fault before the task started (" + hardware_->describe(r.fault) + ")"
               : fmt::format("no TPDO from the drives within {:.3g} s of SYNC before the task started; is the "
                             "plant (or the drive) running on {}?",
                             cfg_.pacing.lockstep_timeout_s, interface_));
      return false;
    }
    // Hold the arm where it is (zero torque for an arm gravity does not move).
    law_->hold(m, std::span(hold_nm.data(), hardware_->joint_count()));
    hardware_->write(hold_nm);
  }
  return true;
}

// The hardware's verdict on this cycle's input: false ends the run. Late
// feedback is tolerated for pacing.max_late_cycles cycles in a row (the
// hardware holds the last measurement; the cycle counts as an overrun).
bool ControlLoop::accept_read(long k, const HardwareResult& read, CycleState& s, LoopResult& result) {
  s.late = false;
  if (read.status == HardwareStatus::kError) {
    const bool bus = read.fault.kind == HardwareFault::Kind::kSyncSendFailed ||
                     read.fault.kind == HardwareFault::Kind::kSensorSendFailed ||
                     read.fault.kind == HardwareFault::Kind::kBusOff;
    fail(result, read.fault, hardware_->describe(read.fault) + (bus ? " on " + interface_ : std::string()));
    return false;
  }
  if (read.status == HardwareStatus::kOk) {
    s.consecutive_late = 0;
    return true;
  }
  if (++s.consecutive_late > cfg_.pacing.max_late_cycles) {
    const double budget_ms = std::chrono::duration<double, std::milli>(s.feedback_budget).count();
    fail(result, read.fault,
         fmt::format("cycle {}: {} within {:.1f} ms of SYNC, {} cycles in a row; is the plant (or the drive) "
                     "running on {}?",
                     k, hardware_->describe(read.fault), budget_ms, s.consecutive_late, interface_));
    return false;
  }
  s.late = true;
  ++result.late_cycles;
  result.longest_late_run = std::max(result.longest_late_run, s.consecutive_late);
  return true;
}

// One cycle: pacing, read, law, write, log. False ends the run.
bool ControlLoop::run_cycle(long k, CycleState& s, LoopResult& result, CycleLog* log, const CycleObserver& on_cycle) {
  const double T = cfg_.pacing.period_s;
  if (cfg_.pacing.realtime) std::this_thread::sleep_until(s.next_sync);
  s.sync_time = Clock::now();
  if (!accept_read(k, hardware_->read(s.sync_time + s.feedback_budget, s.m), s, result)) return false;
  const bool tare = k < s.tare_cycles;
  s.m.period_s = T;
  s.m.t_s = tare ? 0.0 : static_cast<double>(k - s.tare_cycles) * T;
  if (k == s.tare_cycles) {  // the task's first cycle, after the arm was held through the tare
    if (std::string why = law_->check_start(s.m); !why.empty()) {
      fail(result, {}, std::move(why));
      return false;
    }
  }
  // While the sensor is tared the arm is held still (CellLaw::hold) and the
  // law does not step: its state (integrals, saturation count) starts with
  // the task. The tare rows log zero signals.
  // compute_us is the law alone (hold or step), timed on the steady clock:
  // the split of a cycle into compute and communication (docs/performance.md).
  hil::control::CellCommand cmd;
  const auto compute_start = Clock::now();
  if (tare) law_->hold(s.m, std::span(s.hold_torque_nm.data(), hardware_->joint_count()));
  else cmd = law_->step(s.m);
  const auto compute_end = Clock::now();
  // The law stopped the task (sustained saturation): zero torque, then the
  // run ends as a fault after this cycle's row.
  const bool law_stop = cmd.status == hil::control::LawStatus::kSaturationStop;
  const auto& torque_nm = law_stop ? s.zero_torque_nm : tare ? s.hold_torque_nm : cmd.torque_nm;
  HardwareResult written;
  {
    can::SendBurst burst(loopback_);  // the RPDOs wake the plant once (in process)
    written = hardware_->write(std::span(torque_nm.data(), hardware_->joint_count()));
  }
  if (written.status == HardwareStatus::kError) {
    fail(result, written.fault, hardware_->describe(written.fault) + " on " + interface_);
    return false;
  }
  if (!written.ok() && !s.late && !accept_read(k, written, s, result)) return false;
  const auto done = Clock::now();
  if (cmd.event && result.events.size() < LoopResult::kMaxEvents) result.events.push_back(*cmd.event);

  int overrun = s.late ? 1 : 0;
  if (s.late) ++result.overruns;
  if (cfg_.pacing.realtime) {
    s.next_sync += s.period;
    if (done > s.next_sync) {
      if (!overrun) ++result.overruns;
      overrun = 1;
      while (s.next_sync < done) s.next_sync += s.period;  // no burst of SYNCs: skip to the next slot
    }
  }
  CycleRecord r;
  r.k = k;
  // The plant's clock: it starts at the first SYNC (of the bring-up) and
  // advances T per SYNC, so the sample of SYNC j is at (j - 1)·T.
  r.t_s = static_cast<double>(hardware_->sync_count() - 1) * T;
  r.phase = tare ? "tare" : cmd.phase;
  r.segment = cmd.segment;
  r.joints = s.m.joints;
  r.q_rad = s.m.q_rad;
  r.qdot_rad_s = s.m.qdot_rad_s;
  r.torque_nm = torque_nm;
  r.signal_count = law_->signals().size();
  r.signals = cmd.signals;
  r.compute_us = std::chrono::duration<double, std::micro>(compute_end - compute_start).count();
  r.cycle_us = std::chrono::duration<double, std::micro>(done - s.sync_time).count();
  r.overrun = overrun;
  r.wall_s = std::chrono::duration<double>(done - s.start).count();
  if (log) log->write(r);
  if (on_cycle) on_cycle(r, s.m.t_s);
  ++result.cycles;
  if (law_stop) {
    fail_law_stop(cmd, result);
    return false;
  }
  return true;
}

// LawStatus::kSaturationStop: the run's fault, in words, with the length of
// the saturation when the law logs it (signal "sat_cycles").
void ControlLoop::fail_law_stop(const hil::control::CellCommand& cmd, LoopResult& result) const {
  const auto signals = law_->signals();
  std::string cycles;
  for (std::size_t i = 0; i < signals.size(); ++i)
    if (std::strcmp(signals[i].name, "sat_cycles") == 0) cycles = fmt::format(" ({:.0f} cycles at the limit)", cmd.signals[i]);
  fail(result, {},
       fmt::format("the {} law stopped the task: sustained torque saturation{}; check the balancer's lift",
                   cfg_.robot_model == "fivebar" ? "five-bar" : cfg_.robot_model, cycles));
  result.law_status = cmd.status;
}

LoopResult ControlLoop::run(const std::atomic<bool>& stop, CycleLog* log, const CycleObserver& on_cycle) {
  LoopResult result;
  result.events.reserve(LoopResult::kMaxEvents);
  if (!hardware_->active()) {
    fail(result, {HardwareFault::Kind::kNotActive}, "the drives were not brought up (ControlLoop::bring_up)");
    return result;
  }
  if (!cfg_.pacing.realtime && !pad_to_task_start(stop, result)) {
    stop_drives_and_close(log, result);
    return result;
  }
  // ---- cyclic operation (nothing below throws) --------------------------
  CycleState s;
  const double T = cfg_.pacing.period_s;
  s.period = std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(T));
  s.feedback_budget = std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(
      cfg_.pacing.realtime ? cfg_.pacing.deadline_fraction * T : cfg_.pacing.lockstep_timeout_s));
  s.tare_cycles = cfg_.devices.tare_samples;
  if (s.tare_cycles > 0) hardware_->tare(s.tare_cycles);
  result.total_cycles = s.tare_cycles + static_cast<long>(std::ceil(run_duration_s() / T));
  s.start = s.next_sync = Clock::now();
  for (long k = 0; k < result.total_cycles; ++k) {
    if (stop.load(std::memory_order_relaxed)) {
      result.outcome = LoopOutcome::kInterrupted;
      result.fault = "interrupted (SIGINT/SIGTERM)";
      break;
    }
    if (!run_cycle(k, s, result, log, on_cycle)) break;
  }
  stop_drives_and_close(log, result);
  result.wall_s = std::chrono::duration<double>(Clock::now() - s.start).count();
  return result;
}

void ControlLoop::stop_drives_and_close(CycleLog* log, LoopResult& result) {
  hardware_->deactivate();  // zero torque, quick stop, disable, NMT stop
  // The drives are safe; now the log's writer may take its time. A log that
  // lost rows is the run's fault unless it already has one.
  try {
    if (log) log->close();
  } catch (const std::exception& e) {
    if (result.fault.empty()) fail(result, {}, e.what());
    else spdlog::error("{}", e.what());
  }
}

}  // namespace hil::controller
