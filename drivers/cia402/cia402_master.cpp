#include "drivers/cia402/cia402_master.hpp"

#include <cstdio>

#include "drivers/canopen/communication_objects.hpp"
#include "drivers/canopen/pdo_config.hpp"
#include "drivers/cia402/drive_object_dictionary.hpp"

namespace hil::cia402 {

using canopen::PdoPayload;
using canopen::SdoAbort;
using canopen::SdoAbortCode;

namespace {

std::string hex(std::uint32_t v, int digits) {
  char buf[16];
  std::snprintf(buf, sizeof buf, "0x%0*X", digits, v);
  return buf;
}

std::string describe(canopen::NodeId node, std::optional<PowerState> state,
                     const std::string& what) {
  std::string m = "drive node " + std::to_string(node);
  if (state) m += std::string(" in state '") + to_string(*state) + "'";
  return m + ": " + what;
}

canopen::PdoMapping or_default(const canopen::PdoMapping& m, canopen::PdoMapping (*def)()) {
  return m.empty() ? def() : m;
}

canopen::PdoFrameFormat frames_of(const DriveMasterConfig& c) {
  return c.can_fd ? canopen::PdoFrameFormat::fd_brs() : canopen::PdoFrameFormat::classic();
}

// TPDO1's default: on CAN FD with a load-side encoder both encoders in one PDO.
canopen::PdoMapping tpdo1_default(const DriveMasterConfig& c) {
  if (!c.tpdo1_mapping.empty()) return c.tpdo1_mapping;
  return c.can_fd && c.load_counts_per_rev > 0 ? default_tpdo1_fd_load_mapping() : default_tpdo1_mapping();
}

// TPDO3 carries the load-side encoder unless TPDO1 already does (CAN FD).
canopen::PdoMapping tpdo3_default(const DriveMasterConfig& c, const PdoPayload& tpdo1) {
  if (c.load_counts_per_rev == 0 || tpdo1.contains(obj::kAdditionalPositionActual, 1)) return {};
  return default_tpdo3_load_mapping();
}

}  // namespace

DriveError::DriveError(canopen::NodeId node, std::optional<PowerState> state,
                       const std::string& what)
    : canopen::CanopenError(describe(node, state, what), Errc::kDevice), node_(node), state_(state) {}

void DriveMasterConfig::validate() const {
  if (node_id < canopen::kMinNodeId || node_id > canopen::kMaxNodeId) {
    throw DriveError(node_id, std::nullopt,
                     "node ID " + std::to_string(node_id) + " is outside 1..127");
  }
  if (cycle_period_us == 0) {
    throw DriveError(node_id, std::nullopt, "cycle period 0 us; give the SYNC period (e.g. 4000)");
  }
  if (step_timeout.count() <= 0 || boot_timeout.count() <= 0 || sdo_timeout.count() <= 0) {
    throw DriveError(node_id, std::nullopt,
                     "step/boot/SDO timeouts must be positive (got " +
                         std::to_string(step_timeout.count()) + ", " +
                         std::to_string(boot_timeout.count()) + ", " +
                         std::to_string(sdo_timeout.count()) + " ms)");
  }
  if (master_node_id < canopen::kMinNodeId || master_node_id > canopen::kMaxNodeId ||
      master_node_id == node_id) {
    throw DriveError(node_id, std::nullopt,
                     "master node ID " + std::to_string(master_node_id) +
                         " must be 1..127 and differ from the drive's");
  }
}

Cia402Master::Cia402Master(can::CanBus& bus, DriveMasterConfig config)
    : bus_(bus),
      config_((config.validate(), std::move(config))),
      rpdo1_(or_default(config_.rpdo1_mapping, default_rpdo1_mapping), frames_of(config_)),
      tpdo1_(tpdo1_default(config_), frames_of(config_)),
      tpdo2_(or_default(config_.tpdo2_mapping, default_tpdo2_mapping), frames_of(config_)),
      tpdo3_(tpdo3_default(config_, tpdo1_), frames_of(config_)) {
  load_scaling_.encoder_increments = config_.load_counts_per_rev > 0 ? config_.load_counts_per_rev : 1;
  if (!rpdo1_.contains(obj::kControlword, 0) || !rpdo1_.contains(obj::kTargetTorque, 0)) {
    throw DriveError(config_.node_id, std::nullopt,
                     "RPDO1 mapping must contain 0x6040 (controlword) and 0x6071 (target torque)");
  }
  const bool has_sw = tpdo1_.contains(obj::kStatusword, 0) || tpdo2_.contains(obj::kStatusword, 0);
  const bool has_pos =
      tpdo1_.contains(obj::kPositionActual, 0) || tpdo2_.contains(obj::kPositionActual, 0);
  if (!has_sw || !has_pos) {
    throw DriveError(config_.node_id, std::nullopt,
                     "TPDO1/TPDO2 mappings must contain 0x6041 (statusword) and 0x6064 (position)");
  }
}

// ------------------------------------------------------------------ setup

canopen::PdoFrameFormat Cia402Master::pdo_frames() const { return frames_of(config_); }

// TPDO1 as configured; a drive that refuses the CAN FD load-encoder layout
// is named with the reason.
void Cia402Master::configure_tpdo1(canopen::SdoClient& sdo) {
  const canopen::PdoConfiguration c{.number = 1, .transmission_type = config_.tpdo1_transmission_type,
                                    .mapping = tpdo1_.mapping(), .frames = pdo_frames()};
  if (!config_.can_fd || !tpdo1_.contains(obj::kAdditionalPositionActual, 1)) {
    canopen::configure_tpdo(sdo, c);
    return;
  }
  try {
    canopen::configure_tpdo(sdo, c);
  } catch (const SdoAbort& e) {
    const std::string why =
        e.code() == SdoAbortCode::kPdoLengthExceeded
            ? "the drive is not on CAN FD (a classic drive maps at most 8 bytes): put it on CAN FD, or set "
              "devices.can_fd = false"
            : "does this drive have a second encoder (devices.drive encoders = [\"motor\", \"load\"])?";
    throw DriveError(config_.node_id, std::nullopt,
                     std::string("cannot map the 16-byte CAN FD TPDO1 {0x6064, 0x606C, 0x60E4:01, 0x60E5:01}: ") +
                         e.what() + "; " + why);
  }
}

// TPDO3 {0x60E4:01, 0x60E5:01} every SYNC for a load-side encoder on
// classic CAN, else disabled (a drive without TPDO3 at all is fine then).
void Cia402Master::configure_load_tpdo(canopen::SdoClient& sdo) {
  if (tpdo3_.mapping().empty()) {
    try {
      canopen::disable_tpdo(sdo, 3);
    } catch (const SdoAbort& e) {
      if (e.code() != SdoAbortCode::kObjectDoesNotExist) throw;
    }
    return;
  }
  try {
    canopen::configure_tpdo(sdo, {.number = 3, .transmission_type = 1, .mapping = tpdo3_.mapping(),
                                  .frames = pdo_frames()});
  } catch (const SdoAbort& e) {
    throw DriveError(config_.node_id, std::nullopt,
                     std::string("cannot map the load-side encoder (0x60E4:01, 0x60E5:01) to TPDO3: ") + e.what() +
                         "; does this drive have a second encoder (devices.drive encoders = [\"motor\", \"load\"])?");
  }
}

void Cia402Master::wait_for_boot_up(const FrameSink& sink) {
  if (canopen::receive_boot_up(bus_, config_.node_id, config_.boot_timeout, sink)) return;
  throw DriveError(config_.node_id, std::nullopt,
                   "no boot-up message (" + hex(canopen::cob::heartbeat(config_.node_id), 3) + " [00]) within " +
                       std::to_string(config_.boot_timeout.count()) +
                       " ms; is the drive on the bus with this node ID and bit rate?");
}

void Cia402Master::configure(const FrameSink& other_frames) {
  const canopen::NodeId node = config_.node_id;
  if (config_.boot == BootMode::kResetNode) {
    bus_.send(canopen::make_nmt_frame(canopen::NmtCommand::kResetNode, node));
  }
  wait_for_boot_up(other_frames);
  state_ = DriveState{};
  state_.nmt_state = canopen::NmtState::kPreOperational;

  canopen::SdoClient sdo(bus_, node, config_.sdo_timeout, other_frames);

  const std::uint32_t device_type = sdo.read<std::uint32_t>(canopen::od::kDeviceType, 0);
  if ((device_type & 0xFFFF) != kProfile402) {
    throw DriveError(node, std::nullopt,
                     "device type 0x1000 = " + hex(device_type, 8) +
                         " is not a CiA 402 drive (low 16 bits must be 0x0192)");
  }
  const std::uint32_t modes = sdo.read<std::uint32_t>(obj::kSupportedDriveModes, 0);
  if (!(modes & kSupportedModeCstBit)) {
    throw DriveError(node, std::nullopt,
                     "supported drive modes 0x6502 = " + hex(modes, 8) +
                         " lacks Cyclic Synchronous Torque (bit 0x00000200)");
  }

  if (config_.configure_pdos) {
    canopen::configure_rpdo(sdo, {.number = 1, .transmission_type = 1,
                                  .mapping = rpdo1_.mapping(), .frames = pdo_frames()});
    configure_tpdo1(sdo);
    canopen::configure_tpdo(sdo, {.number = 2,
                                  .transmission_type = config_.tpdo2_transmission_type,
                                  .inhibit_time_100us = config_.tpdo2_inhibit_time_100us,
                                  .mapping = tpdo2_.mapping(), .frames = pdo_frames()});
    auto tolerate_missing = [](auto&& f) {
      try {
        f();
      } catch (const SdoAbort& e) {
        if (e.code() != SdoAbortCode::kObjectDoesNotExist) throw;
      }
    };
    for (unsigned k = 2; k <= 4; ++k) tolerate_missing([&] { canopen::disable_rpdo(sdo, k); });
    configure_load_tpdo(sdo);
    tolerate_missing([&] { canopen::disable_tpdo(sdo, 4); });
  }

  sdo.write<std::int8_t>(obj::kModesOfOperation, 0, kModeCst);
  const auto display = sdo.read<std::int8_t>(obj::kModesOfOperationDisplay, 0);
  if (display != kModeCst) {
    throw DriveError(node, std::nullopt,
                     "modes of operation display 0x6061 = " + std::to_string(display) +
                         " after writing 10 (CST) to 0x6060");
  }
  sdo.write<std::uint32_t>(canopen::od::kCommunicationCyclePeriod, 0, config_.cycle_period_us);
  if (config_.sync_timeout_factor)
    sdo.write<std::uint8_t>(obj::kSyncTimeoutFactor, 0, *config_.sync_timeout_factor);
  sdo.write<std::uint16_t>(canopen::od::kProducerHeartbeatTime, 0, config_.drive_heartbeat_ms);
  if (config_.master_heartbeat_timeout_ms != 0) {
    sdo.write<std::uint32_t>(canopen::od::kConsumerHeartbeatTime, 1,
                             (std::uint32_t{config_.master_node_id} << 16) |
                                 config_.master_heartbeat_timeout_ms);
  }

  DriveScaling s;
  s.rated_torque_mnm = sdo.read<std::uint32_t>(obj::kRatedTorque, 0);
  s.encoder_increments = sdo.read<std::uint32_t>(obj::kEncoderResolution, 1);
  s.motor_revolutions = sdo.read<std::uint32_t>(obj::kEncoderResolution, 2);
  try {
    s.validate();
  } catch (const ScalingError& e) {
    throw DriveError(node, std::nullopt, e.what());
  }
  scaling_ = s;
  max_torque_permille_ = sdo.read<std::uint16_t>(obj::kMaxTorque, 0);
}

void Cia402Master::read_statusword(const FrameSink& other_frames) {
  canopen::SdoClient sdo(bus_, config_.node_id, config_.sdo_timeout, other_frames);
  state_.statusword = sdo.read<std::uint16_t>(obj::kStatusword, 0);
  state_.state = decode_statusword(state_.statusword);
  update_fault_flag();
}

// ----------------------------------------------------------------- cyclic

bool Cia402Master::handle(const can::CanFrame& f, std::uint64_t now_us) {
  if (f.rtr || f.extended) return false;
  const canopen::NodeId node = config_.node_id;
  if (!tpdo3_.mapping().empty() && f.id == canopen::cob::tpdo(3, node)) {
    if (!tpdo3_.assign(f.payload())) return true;  // short TPDO: ignored
    state_.has_load = true;
    state_.load_position_rad = load_scaling_.counts_to_position(tpdo3_.get<std::int32_t>(obj::kAdditionalPositionActual, 1));
    state_.load_velocity_rad_s = load_scaling_.counts_to_velocity(tpdo3_.get<std::int32_t>(obj::kAdditionalVelocityActual, 1));
    tpdo3_seen_ = true;
    state_.fresh = cycle_complete();
    return true;
  }
  if (f.id == canopen::cob::tpdo(1, node) || f.id == canopen::cob::tpdo(2, node)) {
    PdoPayload& p = (f.id == canopen::cob::tpdo(1, node)) ? tpdo1_ : tpdo2_;
    if (!p.assign(f.payload())) return true;  // short TPDO: ignored, keep the old values
    apply_tpdo(p);
    state_.last_tpdo_us = now_us;
    if (&p == &tpdo1_) {
      tpdo1_ever_ = true;
      if (tpdo1_owed_) {  // the previous cycle's late answer (see begin_cycle)
        tpdo1_owed_ = false;
        tpdo1_held_ = true;
        ++late_tpdos_;
      } else {
        tpdo1_seen_ = true;
      }
    }
    if (&p == &tpdo2_) tpdo2_seen_ = true;
    state_.fresh = cycle_complete();
    return true;
  }
  if (f.id == canopen::cob::emcy(node)) {
    if (const auto m = canopen::decode_emcy(f)) {
      state_.fault_code = m->error_code;
      state_.fault_detail = m->manufacturer[0];
      emcy_active_ = !m->is_reset();
      update_fault_flag();
    }
    return true;
  }
  if (f.id == canopen::cob::heartbeat(node)) {
    if (f.length == 1) {
      const auto s = canopen::nmt_state_from_byte(f.data[0]);
      if (s) state_.nmt_state = *s;
    }
    return true;
  }
  return false;
}

void Cia402Master::apply_tpdo(const PdoPayload& p) {
  if (p.contains(obj::kStatusword, 0)) {
    state_.statusword = p.get<std::uint16_t>(obj::kStatusword, 0);
    state_.state = decode_statusword(state_.statusword);
  }
  if (p.contains(obj::kPositionActual, 0)) {
    state_.position_rad = scaling_.counts_to_position(p.get<std::int32_t>(obj::kPositionActual, 0));
  }
  if (p.contains(obj::kVelocityActual, 0)) {
    state_.velocity_rad_s =
        scaling_.counts_to_velocity(p.get<std::int32_t>(obj::kVelocityActual, 0));
  }
  if (p.contains(obj::kTorqueActual, 0)) {
    state_.torque_actual_nm = scaling_.permille_to_torque(p.get<std::int16_t>(obj::kTorqueActual, 0));
  }
  if (p.contains(obj::kAdditionalPositionActual, 1) && p.contains(obj::kAdditionalVelocityActual, 1)) {
    // The CAN FD TPDO1 with the load-side encoder (TPDO3 has its own path).
    state_.has_load = true;
    state_.load_position_rad = load_scaling_.counts_to_position(p.get<std::int32_t>(obj::kAdditionalPositionActual, 1));
    state_.load_velocity_rad_s =
        load_scaling_.counts_to_velocity(p.get<std::int32_t>(obj::kAdditionalVelocityActual, 1));
  }
  update_fault_flag();
}

void Cia402Master::update_fault_flag() {
  const bool fault_state = state_.state == PowerState::kFault ||
                           state_.state == PowerState::kFaultReactionActive;
  state_.fault = fault_state || emcy_active_;
}

bool Cia402Master::tpdo_is_synchronous(unsigned k) const {
  const std::uint8_t t =
      k == 1 ? config_.tpdo1_transmission_type : (k == 2 ? config_.tpdo2_transmission_type : 0xFF);
  return t >= 1 && t <= 240;
}

void Cia402Master::begin_cycle() {
  tpdo1_owed_ = tpdo1_ever_ && tpdo_is_synchronous(1) && !tpdo1_seen_ && !tpdo1_held_;
  tpdo1_held_ = false;
  tpdo1_seen_ = false;
  tpdo2_seen_ = false;
  tpdo3_seen_ = false;
  state_.fresh = false;
}

void Cia402Master::end_cycle_wait() {
  tpdo1_owed_ = false;
  if (tpdo1_held_ && !tpdo1_seen_) {
    tpdo1_seen_ = true;
    state_.fresh = cycle_complete();
  }
}

bool Cia402Master::cycle_complete() const {
  return (!tpdo_is_synchronous(1) || tpdo1_seen_) && (!tpdo_is_synchronous(2) || tpdo2_seen_) &&
         (tpdo3_.mapping().empty() || tpdo3_seen_);
}

can::CanFrame Cia402Master::rpdo_frame(const DriveCommand& command) const {
  rpdo1_.set<std::uint16_t>(obj::kControlword, 0, controlword_);
  rpdo1_.set<std::int16_t>(obj::kTargetTorque, 0, scaling_.torque_to_permille(command.torque_nm));
  return rpdo1_.frame(canopen::cob::rpdo(1, config_.node_id));
}

std::error_code Cia402Master::send_command(const DriveCommand& command) noexcept {
  return command_sends_.record(bus_.try_send(rpdo_frame(command)));
}

EnableStatus Cia402Master::enable_step(std::uint64_t now_us) {
  const std::optional<PowerState> s = state_.state;
  if (!step_started_ || s != step_state_) {
    step_state_ = s;
    step_started_us_ = now_us;
    step_started_ = true;
  }
  if (s == PowerState::kOperationEnabled) {
    controlword_ = kCmdEnableOperation;
    step_started_ = false;
    return EnableStatus::kEnabled;
  }
  if (!s) {
    controlword_ = kCmdDisableVoltage;
  } else if (*s == PowerState::kFault) {
    // A fault reset is a rising edge of bit 7: alternate 0x00 / 0x80.
    controlword_ = (controlword_ & kCwFaultReset) ? kCmdDisableVoltage : kCmdFaultReset;
  } else {
    controlword_ = next_controlword_toward_enabled(*s);
  }
  const std::uint64_t limit_us =
      static_cast<std::uint64_t>(config_.step_timeout.count()) * 1000u;
  if (now_us - step_started_us_ > limit_us) return EnableStatus::kTimedOut;
  return EnableStatus::kInProgress;
}

DriveError Cia402Master::stuck_error(std::uint64_t now_us) const {
  const double stuck_s = static_cast<double>(now_us - step_started_us_) * 1e-6;
  char buf[160];
  if (!state_.state) {
    std::snprintf(buf, sizeof buf,
                  "no valid statusword for %.3f s while enabling (last 0x%04X); is TPDO2 "
                  "(0x%03X) arriving?",
                  stuck_s, state_.statusword, canopen::cob::tpdo(2, config_.node_id));
  } else {
    std::snprintf(buf, sizeof buf,
                  "stuck for %.3f s (step timeout %lld ms) while enabling: statusword 0x%04X, "
                  "controlword sent 0x%04X, last EMCY code 0x%04X",
                  stuck_s, static_cast<long long>(config_.step_timeout.count()), state_.statusword,
                  controlword_, state_.fault_code);
  }
  return DriveError(config_.node_id, state_.state, buf);
}

}  // namespace hil::cia402
