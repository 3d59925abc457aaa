#include "hil/controller/cell_hardware.hpp"

#include <array>

#include <spdlog/fmt/fmt.h>

#include "drivers/cia402/fault_codes.hpp"
#include "hil/controller/drive_state_check.hpp"
#include "hil/controller/drive_torque_check.hpp"

namespace hil::controller {

using Kind = HardwareFault::Kind;

// DeviceList::validate refuses more drives than the cycle's arrays hold.
static_assert(hil::cell::kMaxDrives <= hil::control::kMaxJoints);

CellHardware::CellHardware(can::CanBus& bus, CellHardwareConfig config)
    : bus_(bus),
      config_(std::move(config)),
      commands_(config_.devices.drives.size()),
      sent_target_permille_(config_.devices.drives.size(), 0),
      sent_torque_nm_(config_.devices.drives.size()),
      feedback_check_(config_.feedback_limits) {
  config_.devices.validate();
  if (config_.drives.size() != config_.devices.drives.size())
    throw hil::cell::DeviceListError("internal: " + std::to_string(config_.drives.size()) + " drive master configurations for " +
                                     std::to_string(config_.devices.drives.size()) + " drives");
  sensor_ = make_force_sensor_port(bus_, config_.devices.sensor, config_.sensor);
  group_ = std::make_unique<hil::cia402::Cia402Group>(bus_, config_.drives, config_.group);
  group_->set_frame_sink([this](const can::ReceivedFrame& f) { sensor_->handle(f.frame); });
}

CellHardware::~CellHardware() {
  if (group_) group_->stop_heartbeat();
}

namespace {
// The drives' encoders into the measurement: the motor encoders always, the
// load-side encoders when every drive reports one (TPDO3).
// Motor positions are divided by the drive's gear ratio (the law works on
// the joint side of the reduction; 1 for a direct drive).
void fill_joints(const hil::cia402::Cia402Group& group, const hil::cell::DeviceList& devices,
                 hil::control::CellMeasurement& m) noexcept {
  m.joints = group.size();
  bool load = m.joints > 0;
  for (std::size_t j = 0; j < m.joints; ++j) {
    const auto& s = group.state(j);
    const double n = devices.drives[j].gear_ratio;
    m.q_rad[j] = s.position_rad / n;
    m.qdot_rad_s[j] = s.velocity_rad_s / n;
    m.q_load_rad[j] = s.load_position_rad;
    m.qdot_load_rad_s[j] = s.load_velocity_rad_s;
    load = load && s.has_load;
  }
  m.has_load_side = load;
}

// Joint-side torques → the drives' motor torques through each reduction
// (gear ratio N); joints beyond `torque_nm` get zero.
void to_motor_torques(const hil::cell::DeviceList& devices, std::span<const double> torque_nm,
                      std::span<hil::cia402::DriveCommand> commands) noexcept {
  for (std::size_t j = 0; j < commands.size(); ++j)
    commands[j].torque_nm = j < torque_nm.size() ? torque_nm[j] / devices.drives[j].gear_ratio : 0.0;
}
}  // namespace

void CellHardware::activate(const HoldTorque& hold) {
  hil::cia402::Cia402Group::WalkTorque walk_torque;
  if (hold) {
    walk_torque = [&hold, this](const hil::cia402::Cia402Group& group, std::span<hil::cia402::DriveCommand> commands) {
      hil::control::CellMeasurement m;
      m.period_s = static_cast<double>(group.config().cycle_period_us) * 1e-6;
      fill_joints(group, config_.devices, m);
      std::array<double, hil::control::kMaxJoints> torque_nm{};
      hold(m, std::span(torque_nm.data(), m.joints));
      to_motor_torques(config_.devices, std::span<const double>(torque_nm.data(), m.joints), commands);
    };
  }
  try {
    group_->start_heartbeat();
    sensor_->start();
    group_->bring_up(walk_torque);
  } catch (...) {
    group_->shutdown();
    group_->stop_heartbeat();
    throw;
  }
  feedback_check_.reset();
  sent_in_a_row_ = 0;
  active_ = true;
}

HardwareResult CellHardware::check_drives() const noexcept {
  for (std::size_t j = 0; j < group_->size(); ++j) {
    const auto& s = group_->state(j);
    if (!s.fault && !s.heartbeat_lost) continue;
    HardwareResult r{HardwareStatus::kError, {}};
    r.fault.kind = s.heartbeat_lost ? Kind::kDriveHeartbeatLost : Kind::kDriveFault;
    r.fault.node_id = config_.devices.drives[j].node_id;
    r.fault.statusword = s.statusword;
    r.fault.error_code = s.fault_code;
    r.fault.error_detail = s.fault_detail;
    return r;
  }
  return {HardwareStatus::kError, {Kind::kDriveFault}};
}

HardwareResult CellHardware::read(std::chrono::steady_clock::time_point deadline, hil::control::CellMeasurement& m,
                                  bool use_sensor) noexcept {
  if (!active_) return {HardwareStatus::kError, {Kind::kNotActive}};
  // A sensor that answers every SYNC is waited for even when the cycle does
  // not use it, or its sample would arrive in the next cycle.
  const bool with_sensor = use_sensor || sensor_->answers_every_sync();
  if (!group_->send_sync())
    return {HardwareStatus::kError, {group_->bus_off_seen() ? Kind::kBusOff : Kind::kSyncSendFailed}};
  if (with_sensor && !sensor_->request()) return {HardwareStatus::kError, {Kind::kSensorSendFailed}};
  std::optional<ForceSample> sample;
  const auto st = with_sensor ? group_->wait_for_cycle(deadline, [&] {
    if (!sample) sample = sensor_->poll();
    return sample.has_value();
  })
                              : group_->wait_for_cycle(deadline);
  if (with_sensor && !sample) sample = sensor_->poll();
  fill_joints(*group_, config_.devices, m);
  HardwareResult r;
  if (with_sensor && !sample) sensor_->missing();
  // A cycle that does not use the sensor is judged by the drives alone.
  const bool drives_late = !st.complete && st.missing_mask != 0;
  // st.complete also waits for the sensor: a cycle whose drives all
  // answered is missing the sensor's reply.
  if (drives_late || (use_sensor && !sample)) {
    r.status = HardwareStatus::kLate;
    if (drives_late) {
      r.fault.kind = Kind::kDriveFeedbackLate;
      r.fault.missing_mask = st.missing_mask;
    } else {
      r.fault.kind = Kind::kSensorReplyLate;
    }
  }
  // A bus-off ends the run even after the controller restarted: frames were
  // lost in both directions and the drives may have faulted unseen.
  if (st.bus_off) return {HardwareStatus::kError, {Kind::kBusOff}};
  // Another SYNC producer or NMT master: the drives' cycle is not ours alone.
  if (st.foreign_master) {
    HardwareResult r{HardwareStatus::kError, {Kind::kForeignMaster}};
    r.fault.error_code = static_cast<std::uint16_t>(group_->first_foreign_master_cob_id());
    return r;
  }
  if (st.any_fault) return check_drives();
  if (const HardwareResult implausible = check_plausibility(); !implausible.ok()) return implausible;
  if (use_sensor && sample) {
    if (!sample->usable) return {HardwareStatus::kError, {Kind::kSensorFault, 0, 0, sample->status_word, 0}};
    last_sample_ = *sample;
    const double force_n = last_sample_.force_S_n.norm();
    if (config_.contact_force_limit_n > 0.0 && force_n > config_.contact_force_limit_n) {
      HardwareResult over{HardwareStatus::kError, {Kind::kContactForceLimit}};
      over.fault.value = force_n;
      over.fault.limit = config_.contact_force_limit_n;
      return over;
    }
  }
  m.force_S_n = last_sample_.force_S_n;  // held while the sensor is late (zero before its first sample)
  m.torque_S_nm = last_sample_.torque_S_nm;
  return r;
}

HardwareResult CellHardware::check_plausibility() noexcept {
  const double period_s = static_cast<double>(group_->config().cycle_period_us) * 1e-6;
  for (std::size_t j = 0; j < group_->size(); ++j) {
    const auto& s = group_->state(j);
    HardwareResult r{HardwareStatus::kError, {}};
    r.fault.node_id = config_.devices.drives[j].node_id;
    r.fault.statusword = s.statusword;
    // Lockstep only: under realtime pacing the drive integrates the time that
    // really passed between SYNCs, which jitters (20-40 % in the VM), so the
    // position difference over the nominal period is not the velocity.
    if (s.fresh && group_->config().lockstep) {
      const FeedbackVerdict v = feedback_check_.check(j, group_->cycle(), s.position_rad, s.velocity_rad_s, period_s);
      if (!v.plausible()) {
        r.fault.kind = Kind::kImplausibleFeedback;
        r.fault.check = static_cast<std::uint8_t>(v.kind);
        r.fault.value = v.value;
        r.fault.limit = v.limit;
        return r;
      }
    }
    // The drive's own word first (its state names the cause), then its torque.
    const std::uint16_t max_permille = group_->drive(j).max_torque_permille();
    switch (check_drive_state(s, sent_target_permille_[j], max_permille)) {
      case DriveStateIssue::kNone: break;
      case DriveStateIssue::kLeftOperationEnabled: r.fault.kind = Kind::kDriveNotEnabled; return r;
      case DriveStateIssue::kLimitsUnsentTarget:
        r.fault.kind = Kind::kDriveLimitsUnsentTarget;
        r.fault.value = sent_target_permille_[j];
        r.fault.limit = max_permille;
        return r;
    }
    if (const HardwareResult torque = check_torque_actual(j); !torque.ok()) return torque;
  }
  return {};
}

// Torque actual of SYNC k against the commands of cycles k−2 .. k−9
// (drive_torque_check.hpp): only with TPDO2 on every SYNC, and once nine
// RPDOs went out in a row.
HardwareResult CellHardware::check_torque_actual(std::size_t j) noexcept {
  auto& drive = group_->drive(j);
  const auto& s = drive.state();
  if (!s.fresh || !drive.tpdo_is_synchronous(2) || sent_in_a_row_ < kTorqueHistory) return {};
  const auto& sent = sent_torque_nm_[j];
  const double tolerance_nm = kTorqueActualTolerancePermille * drive.scaling().rated_torque_mnm * 1e-6;
  if (torque_actual_plausible(s.torque_actual_nm, std::span(sent).subspan(1), tolerance_nm)) return {};
  HardwareResult r{HardwareStatus::kError, {Kind::kTorqueActualMismatch}};
  r.fault.node_id = config_.devices.drives[j].node_id;
  r.fault.statusword = s.statusword;
  r.fault.value = s.torque_actual_nm;
  r.fault.limit = tolerance_nm;
  return r;
}

HardwareResult CellHardware::write(std::span<const double> torque_nm) noexcept {
  if (!active_) return {HardwareStatus::kError, {Kind::kNotActive}};
  to_motor_torques(config_.devices, torque_nm, commands_);
  for (std::size_t j = 0; j < commands_.size(); ++j) {
    const auto& scaling = group_->drive(j).scaling();
    sent_target_permille_[j] = scaling.torque_to_permille(commands_[j].torque_nm);
    auto& history = sent_torque_nm_[j];
    std::copy_backward(history.begin(), history.end() - 1, history.end());
    history[0] = scaling.permille_to_torque(static_cast<std::int16_t>(sent_target_permille_[j]));
  }
  // A lost RPDO leaves the drive on its previous torque for one period,
  // like late feedback: the loop counts it against pacing.max_late_cycles.
  if (!group_->send_commands(commands_)) {
    sent_in_a_row_ = 0;
    return {HardwareStatus::kLate, {Kind::kCommandSendFailed}};
  }
  sent_in_a_row_ = std::min(sent_in_a_row_ + 1, kTorqueHistory);
  return {};
}

void CellHardware::deactivate() noexcept {
  if (!group_) return;
  // After a bus-off nothing leaves the controller until its CAN controller
  // restarts: wait for that (bounded), then send the stop sequence.
  if (active_ && group_->bus_off_seen()) group_->wait_for_bus_restart(kBusOffRestartWait);
  for (auto& c : commands_) c.torque_nm = 0.0;
  if (active_) group_->send_commands(commands_);
  group_->shutdown();
  group_->stop_heartbeat();
  active_ = false;
}

std::string CellHardware::describe(const HardwareFault& f) const {
  switch (f.kind) {
    case Kind::kNone: return "no fault";
    case Kind::kNotActive: return "the cell's hardware is not active (CellHardware::activate)";
    case Kind::kSyncSendFailed: return "cannot send SYNC";
    case Kind::kSensorSendFailed: return "cannot send the force sensor's request";
    case Kind::kCommandSendFailed: return "cannot send the torque commands (RPDO)";
    case Kind::kDriveFeedbackLate: {
      std::string what = "no TPDO from drive(s)";
      for (std::size_t j = 0; j < config_.devices.drives.size(); ++j)
        if (f.missing_mask & (1u << j)) what += " " + std::to_string(config_.devices.drives[j].node_id);
      return what;
    }
    case Kind::kSensorReplyLate: return "no " + sensor_->describe();
    case Kind::kDriveFault:
    case Kind::kDriveHeartbeatLost: {
      std::string what = fmt::format("drive node {} reports {} (statusword 0x{:04X}, error code 0x{:04X})", f.node_id,
                                     f.kind == Kind::kDriveHeartbeatLost ? "a lost heartbeat" : "a fault",
                                     f.statusword, f.error_code);
      if (const auto why = hil::cia402::describe_comm_fault(f.error_code, f.error_detail); !why.empty())
        what += fmt::format(": {}", why);
      return what;
    }
    case Kind::kSensorFault: return "F/T sensor: " + sensor_->describe_last_sample();
    case Kind::kForeignMaster:
      return fmt::format("another master is on the bus: a {} frame (0x{:03X}) this controller did not send "
                         "(CiA 301 allows one SYNC producer and one NMT master)",
                         f.error_code == 0x080 ? "SYNC" : "NMT command", f.error_code);
    case Kind::kBusOff:
      return "the CAN controller went bus-off (CAN_ERR_BUSOFF error frame)";
    case Kind::kImplausibleFeedback:
      return fmt::format("drive node {}: implausible TPDO1, check '{}': {:.4g} rad/s > {:.4g} rad/s (a node sends "
                         "wrong position or velocity data; the CAN CRC does not catch that)",
                         f.node_id, to_string(static_cast<FeedbackVerdict::Kind>(f.check)), f.value, f.limit);
    case Kind::kDriveNotEnabled:
      return fmt::format("drive node {} left Operation enabled (statusword 0x{:04X}) without a command of this "
                         "controller: check 'drive state' (its controlword was altered on the way)",
                         f.node_id, f.statusword);
    case Kind::kDriveLimitsUnsentTarget:
      return fmt::format("drive node {} limits a target torque this controller did not send: check 'drive "
                         "state' (statusword 0x{:04X}, bit 11 internal limit active, for a sent target of "
                         "{:.0f} per mille within 0x6072 = {:.0f}; the RPDO was altered on the way)",
                         f.node_id, f.statusword, f.value, f.limit);
    case Kind::kTorqueActualMismatch:
      return fmt::format("drive node {} applies a torque this controller did not command: check 'torque actual "
                         "against command' (0x6077 = {:.2f} N·m, more than {:.2f} N·m outside its last commands; "
                         "the RPDO was altered on the way)",
                         f.node_id, f.value, f.limit);
    case Kind::kContactForceLimit:
      return fmt::format("contact force limit: the F/T sensor reads |F| = {:.1f} N > {:.1f} N "
                         "(CellHardwareConfig::contact_force_limit_n, docs/safety.md)", f.value, f.limit);
  }
  return "unknown fault";
}

}  // namespace hil::controller
