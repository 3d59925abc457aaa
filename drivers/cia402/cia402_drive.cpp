#include "drivers/cia402/cia402_drive.hpp"

#include <algorithm>
#include <cstdlib>

#include "drivers/canopen/communication_objects.hpp"

namespace hil::cia402 {

using canopen::NmtState;
using canopen::SdoAbortCode;

namespace {

QuickStopOption option_from_code(std::int16_t code) {
  return (code >= 5) ? QuickStopOption::kStopAndStay : QuickStopOption::kStopThenDisable;
}

std::uint8_t register_bits_for(std::uint16_t code) {
  switch (code >> 12) {
    case 0x2: return canopen::error_register::kCurrent;
    case 0x3: return canopen::error_register::kVoltage;
    case 0x4: return canopen::error_register::kTemperature;
    case 0x8: return canopen::error_register::kCommunication;
    case 0xF: return canopen::error_register::kManufacturer;
    default: return canopen::error_register::kDeviceProfile;
  }
}

canopen::LocalNodeConfig node_config(const DriveParameters& p) {
  canopen::LocalNodeConfig c;
  c.node_id = p.node_id;
  c.sync_loss_periods = 0;              // the drive supervises SYNC itself (0x2000 factor)
  c.auto_send_sync_tpdos = true;
  c.emcy_in_stopped = true;             // report the fault caused by NMT stop
  c.emcy_on_heartbeat_timeout = false;  // the drive's fault path sends 0x8130
  c.emcy_on_sync_loss = false;          // the drive's fault path sends 0x8100
  c.pdo_frames = p.can_fd ? canopen::PdoFrameFormat::fd_brs() : canopen::PdoFrameFormat::classic();
  return c;
}

}  // namespace

Cia402Drive::Cia402Drive(can::CanBus& bus, const DriveParameters& params)
    : params_(params),
      node_(std::make_unique<canopen::LocalNode>(bus, make_drive_object_dictionary(params),
                                                 node_config(params))),
      psm_(option_from_code(params.quick_stop_option_code)) {
  canopen::ObjectDictionary& od = node_->od();
  // TPDO2 {statusword, torque actual} is event-driven on a statusword change
  // only: a torque that changes every cycle must not send it every cycle.
  node_->pdo().set_event_trigger(2, obj::kStatusword, 0);
  od.add_write_hook(obj::kModesOfOperation, [](const canopen::OdWrite& w) {
    if (w.data.size() == 1 && static_cast<std::int8_t>(w.data[0]) != kModeCst) {
      return SdoAbortCode::kValueRange;  // only Cyclic Synchronous Torque (10)
    }
    return SdoAbortCode::kOk;
  });
  od.add_written_callback(obj::kModesOfOperation, [this](std::uint16_t, std::uint8_t,
                                                         canopen::WriteOrigin) {
    node_->od().put<std::int8_t>(obj::kModesOfOperationDisplay,
                                 0, node_->od().get<std::int8_t>(obj::kModesOfOperation, 0));
  });
  od.add_write_hook(obj::kQuickStopOptionCode, [](const canopen::OdWrite& w) {
    if (w.data.size() != 2) return SdoAbortCode::kOk;  // the length check answers
    const auto v = canopen::get_le<std::int16_t>(w.data.data());
    return (v == 1 || v == 2 || v == 5 || v == 6) ? SdoAbortCode::kOk : SdoAbortCode::kValueRange;
  });
  od.add_written_callback(obj::kQuickStopOptionCode, [this](std::uint16_t, std::uint8_t,
                                                            canopen::WriteOrigin) {
    psm_.set_quick_stop_option(
        option_from_code(node_->od().get<std::int16_t>(obj::kQuickStopOptionCode, 0)));
  });
  od.add_written_callback(obj::kControlword, [this](std::uint16_t, std::uint8_t,
                                                    canopen::WriteOrigin) {
    on_controlword(node_->od().get<std::uint16_t>(obj::kControlword, 0));
  });

  node_->set_sync_callback([this](const canopen::SyncEvent& e) { on_sync(e); });
  node_->set_state_callback([this](NmtState p, NmtState c) { on_nmt_state(p, c); });
  node_->set_reset_callback([this](canopen::NmtReset k) { on_nmt_reset(k); });
  node_->set_heartbeat_callback([this](const canopen::HeartbeatEvent& e) { on_heartbeat(e); });
  update_outputs();
}

Cia402Drive::~Cia402Drive() = default;

void Cia402Drive::start(std::uint64_t t_us) {
  std::lock_guard lock(mutex_);
  last_now_us_ = t_us;
  const PowerState from = psm_.state();
  note_transition(from, psm_.finish_initialisation());
  update_outputs();
  node_->start(t_us);
}

bool Cia402Drive::handle(const can::CanFrame& frame, std::uint64_t t_us) {
  std::lock_guard lock(mutex_);
  last_now_us_ = t_us;
  if (!frame.rtr && !frame.extended && frame.id == node_->sync_consumer().cob_id() &&
      frame.length <= 1) {
    ++sync_index_;  // RPDO writes applied at this SYNC belong to the new period
  }
  return node_->handle(frame, t_us);
}

void Cia402Drive::process(std::uint64_t now_us) {
  std::lock_guard lock(mutex_);
  last_now_us_ = now_us;
  const std::uint64_t timeout = sync_timeout_us();
  if (torque_producing() && timeout > 0 && now_us > last_sync_us_ &&
      now_us - last_sync_us_ > timeout) {
    enter_fault(fault_code::kCommunication, false,
                static_cast<std::uint8_t>(CommFaultReason::kSyncLoss));
  }
  if (psm_.state() == PowerState::kFaultReactionActive && now_us >= fault_reaction_start_us_ &&
      now_us - fault_reaction_start_us_ >= reaction_time_us()) {
    // No SYNC came to complete the reaction: complete it on time.
    const PowerState from = psm_.state();
    note_transition(from, psm_.step());
  }
  update_outputs();
  node_->process(now_us);
}

double Cia402Drive::sync_period_s() const {
  std::lock_guard lock(mutex_);
  const std::uint32_t configured_us = cycle_period_us();
  return static_cast<double>(configured_us != 0 ? configured_us : last_sync_interval_us_) * 1e-6;
}

double Cia402Drive::applied_torque_nm() const {
  std::lock_guard lock(mutex_);
  if (!psm_.torque_allowed() || halt_) return 0.0;
  return scaling().permille_to_torque(latched_target_permille_);
}

void Cia402Drive::set_feedback(double position_rad, double velocity_rad_s,
                               double torque_actual_nm) {
  std::lock_guard lock(mutex_);
  const DriveScaling s = scaling();
  canopen::ObjectDictionary& od = node_->od();
  od.put<std::int32_t>(obj::kPositionActual, 0, s.position_to_counts(position_rad));
  od.put<std::int32_t>(obj::kVelocityActual, 0, s.velocity_to_counts(velocity_rad_s));
  od.put<std::int16_t>(obj::kTorqueActual, 0,
                       psm_.torque_allowed() ? s.torque_to_permille(torque_actual_nm)
                                             : std::int16_t{0});
}

void Cia402Drive::set_load_feedback(double position_rad, double velocity_rad_s) {
  if (params_.load_encoder_increments == 0) return;
  std::lock_guard lock(mutex_);
  DriveScaling load;  // the load encoder: increments per load revolution
  load.encoder_increments = params_.load_encoder_increments;
  canopen::ObjectDictionary& od = node_->od();
  od.put<std::int32_t>(obj::kAdditionalPositionActual, 1, load.position_to_counts(position_rad));
  od.put<std::int32_t>(obj::kAdditionalVelocityActual, 1, load.velocity_to_counts(velocity_rad_s));
}

void Cia402Drive::raise_fault(std::uint16_t code, bool cause_persists) {
  std::lock_guard lock(mutex_);
  enter_fault(code, cause_persists);
  // Announce at once (event TPDO2 with the new statusword; EMCY went out).
  node_->pdo().process(last_now_us_);
}

void Cia402Drive::clear_fault_cause() {
  std::lock_guard lock(mutex_);
  psm_.clear_fault_cause();
}

void Cia402Drive::set_warning(bool warning) {
  std::lock_guard lock(mutex_);
  warning_ = warning;
  update_outputs();
}

void Cia402Drive::set_cycle_callback(CycleCallback cb) {
  std::lock_guard lock(mutex_);
  on_cycle_ = std::move(cb);
}
void Cia402Drive::set_state_callback(StateCallback cb) {
  std::lock_guard lock(mutex_);
  on_state_ = std::move(cb);
}
void Cia402Drive::set_fault_callback(FaultCallback cb) {
  std::lock_guard lock(mutex_);
  on_fault_ = std::move(cb);
}

PowerState Cia402Drive::state() const {
  std::lock_guard lock(mutex_);
  return psm_.state();
}
std::uint16_t Cia402Drive::statusword() const {
  std::lock_guard lock(mutex_);
  return node_->od().get<std::uint16_t>(obj::kStatusword, 0);
}
std::uint16_t Cia402Drive::error_code() const {
  std::lock_guard lock(mutex_);
  return active_fault_;
}
NmtState Cia402Drive::nmt_state() const {
  std::lock_guard lock(mutex_);
  return node_->state();
}
DriveScaling Cia402Drive::scaling() const {
  std::lock_guard lock(mutex_);
  const canopen::ObjectDictionary& od = node_->od();
  DriveScaling s;
  s.rated_torque_mnm = od.get<std::uint32_t>(obj::kRatedTorque, 0);
  s.encoder_increments = od.get<std::uint32_t>(obj::kEncoderResolution, 1);
  s.motor_revolutions = od.get<std::uint32_t>(obj::kEncoderResolution, 2);
  return s;
}
DriveStatistics Cia402Drive::statistics() const {
  std::lock_guard lock(mutex_);
  return stats_;
}
canopen::NodeId Cia402Drive::node_id() const { return params_.node_id; }

// ---------------------------------------------------------------- private

void Cia402Drive::on_controlword(std::uint16_t cw) {
  halt_ = (cw & kCwHalt) != 0;
  const PowerState from = psm_.state();
  const TransitionResult r = psm_.apply_controlword(cw);
  if (!r.changed() && cw != last_controlword_) ++stats_.ignored_controlwords;
  last_controlword_ = cw;
  if (r.first == 15) {
    ++stats_.fault_resets;
    active_fault_ = 0;
    node_->emcy().clear_all();
  }
  note_transition(from, r);
  update_outputs();
}

void Cia402Drive::on_sync(const canopen::SyncEvent& sync) {
  ++stats_.syncs;
  last_sync_us_ = sync.time_us;
  last_sync_interval_us_ = sync.since_previous_us;
  // A fault reaction or quick stop entered before this SYNC had its period
  // at zero torque: complete it.
  if (sync_index_ > state_entered_sync_index_) {
    const PowerState from = psm_.state();
    note_transition(from, psm_.step());
  }
  latch_target();
  update_outputs();
  if (on_cycle_) on_cycle_(*this, sync);
  update_outputs();
}

void Cia402Drive::on_nmt_state(NmtState previous, NmtState current) {
  if (refault_after_reset_ && current == NmtState::kPreOperational) {
    // A persistent cause (hardware) survives the reset node: fault again.
    refault_after_reset_ = false;
    enter_fault(persistent_fault_code_, true);
    return;
  }
  if (previous == NmtState::kOperational && current != NmtState::kOperational &&
      torque_producing()) {
    enter_fault(fault_code::kCommunication, false,
                static_cast<std::uint8_t>(CommFaultReason::kNmtLeftOperational));
  }
}

void Cia402Drive::on_nmt_reset(canopen::NmtReset kind) {
  last_sync_interval_us_ = 0;  // the SYNC consumer forgot the stream too
  if (kind != canopen::NmtReset::kNode) return;  // reset communication: see on_nmt_state
  refault_after_reset_ = psm_.fault_cause_present();
  psm_ = PowerStateMachine(
      option_from_code(node_->od().get<std::int16_t>(obj::kQuickStopOptionCode, 0)));
  const PowerState from = psm_.state();
  note_transition(from, psm_.finish_initialisation());
  latched_target_permille_ = 0;
  clamped_ = false;
  halt_ = false;
  active_fault_ = 0;
  last_controlword_ = 0;
  update_outputs();
}

void Cia402Drive::on_heartbeat(const canopen::HeartbeatEvent& e) {
  if (e.kind == canopen::HeartbeatEvent::Kind::kTimeout && torque_producing()) {
    enter_fault(fault_code::kHeartbeat, false, e.node);
  }
}

void Cia402Drive::enter_fault(std::uint16_t code, bool persists, std::uint8_t reason) {
  const PowerState from = psm_.state();
  const TransitionResult r = psm_.raise_fault(persists);
  ++stats_.faults;
  active_fault_ = code;
  if (persists) persistent_fault_code_ = code;
  node_->emcy().report(code, register_bits_for(code), {reason, 0, 0, 0, 0});
  if (r.changed()) fault_reaction_start_us_ = last_now_us_;
  if (on_fault_) on_fault_(code, from);
  note_transition(from, r);
  update_outputs();
}

void Cia402Drive::note_transition(PowerState from, const TransitionResult& r) {
  if (!r.changed()) return;
  state_entered_sync_index_ = sync_index_;
  const PowerState to = psm_.state();
  if (to == PowerState::kOperationEnabled || to == PowerState::kQuickStopActive) {
    if (from != PowerState::kOperationEnabled && from != PowerState::kQuickStopActive) {
      last_sync_us_ = last_now_us_;  // SYNC supervision starts now
    }
  }
  if (on_state_) on_state_(from, to, r.second != kNoTransition ? r.second : r.first);
}

void Cia402Drive::latch_target() {
  const canopen::ObjectDictionary& od = node_->od();
  const std::int16_t target = od.get<std::int16_t>(obj::kTargetTorque, 0);
  const int max = od.get<std::uint16_t>(obj::kMaxTorque, 0);
  clamped_ = std::abs(static_cast<int>(target)) > max;
  if (clamped_ && psm_.torque_allowed()) ++stats_.clamped_cycles;
  latched_target_permille_ = static_cast<std::int16_t>(std::clamp<int>(target, -max, max));
}

void Cia402Drive::update_outputs() {
  canopen::ObjectDictionary& od = node_->od();
  std::uint16_t sw = psm_.statusword_bits();
  if (warning_) sw |= kSwWarning;
  if (psm_.torque_allowed()) {
    sw |= kSwFollowsCommand;
    sw |= clamped_ ? kSwInternalLimitActive : kSwTargetReached;
  }
  od.put<std::uint16_t>(obj::kStatusword, 0, sw);
  od.put<std::uint16_t>(obj::kErrorCode, 0, active_fault_);
  if (!psm_.torque_allowed()) od.put<std::int16_t>(obj::kTorqueActual, 0, 0);
}

bool Cia402Drive::torque_producing() const {
  const PowerState s = psm_.state();
  return s == PowerState::kOperationEnabled || s == PowerState::kQuickStopActive;
}

std::uint32_t Cia402Drive::cycle_period_us() const {
  return node_->od().get<std::uint32_t>(canopen::od::kCommunicationCyclePeriod, 0);
}

// One period of the master: 0x1006, else the last SYNC interval measured,
// else (fewer than two SYNCs seen) one 1 ms process() tick.
std::uint64_t Cia402Drive::reaction_time_us() const {
  constexpr std::uint64_t kWithoutAnyPeriodUs = 1000;
  if (const std::uint32_t p = cycle_period_us(); p != 0) return p;
  return last_sync_interval_us_ != 0 ? last_sync_interval_us_ : kWithoutAnyPeriodUs;
}

// 0 (off) while 0x1006 or 0x2000 is 0.
std::uint64_t Cia402Drive::sync_timeout_us() const {
  const std::uint64_t factor = node_->od().get<std::uint8_t>(obj::kSyncTimeoutFactor, 0);
  return std::uint64_t{cycle_period_us()} * factor;
}

}  // namespace hil::cia402
