#include "drivers/cia401/analog_input_master.hpp"

#include <cmath>
#include <cstdio>

#include "drivers/canopen/communication_objects.hpp"
#include "drivers/canopen/emcy.hpp"
#include "drivers/canopen/pdo_config.hpp"
#include "drivers/canopen/sdo_client.hpp"
#include "drivers/cia401/adc_model.hpp"

namespace hil::cia401 {

namespace {

std::string hex(std::uint32_t v, int digits) {
  char buf[16];
  std::snprintf(buf, sizeof buf, "0x%0*X", digits, v);
  return buf;
}

const char* axis_name(std::size_t i) { return i == 0 ? "x" : (i == 1 ? "y" : "z"); }

}  // namespace

AnalogInputError::AnalogInputError(canopen::NodeId node, const std::string& what,
                                   std::error_code code)
    : canopen::CanopenError("analog input module node " + std::to_string(node) + ": " + what, code),
      node_(node) {}

void ForceScaling::validate() const {
  for (std::size_t i = 0; i < kChannelCount; ++i) {
    if (!std::isfinite(newton_per_count[i]) || newton_per_count[i] == 0.0) {
      throw ForceScalingError(std::string("force scaling ") + axis_name(i) + ": " +
                              std::to_string(newton_per_count[i]) +
                              " N per count; give the sensor's calibration (finite, non-zero)");
    }
    if (!std::isfinite(offset_counts[i])) {
      throw ForceScalingError(std::string("force scaling ") + axis_name(i) +
                              ": offset is not a finite number of counts");
    }
  }
}

std::array<double, kChannelCount> ForceScaling::force_n(
    const std::array<std::int16_t, kChannelCount>& codes) const noexcept {
  std::array<double, kChannelCount> f{};
  for (std::size_t i = 0; i < kChannelCount; ++i) {
    f[i] = newton_per_count[i] * (static_cast<double>(codes[i]) - offset_counts[i]);
  }
  return f;
}

void AnalogInputMasterConfig::validate() const {
  if (node_id < canopen::kMinNodeId || node_id > canopen::kMaxNodeId) {
    throw AnalogInputError(node_id, "node ID " + std::to_string(node_id) + " is outside 1..127",
                           Errc::kConfig);
  }
  if (master_node_id < canopen::kMinNodeId || master_node_id > canopen::kMaxNodeId ||
      master_node_id == node_id) {
    throw AnalogInputError(node_id,
                           "master node ID " + std::to_string(master_node_id) +
                               " must be 1..127 and differ from the module's",
                           Errc::kConfig);
  }
  if (boot_timeout.count() <= 0 || sdo_timeout.count() <= 0) {
    throw AnalogInputError(node_id,
                           "boot/SDO timeouts must be positive (got " +
                               std::to_string(boot_timeout.count()) + ", " +
                               std::to_string(sdo_timeout.count()) + " ms)",
                           Errc::kConfig);
  }
  if (tpdo1_transmission_type < 1 ||
      tpdo1_transmission_type > canopen::transmission::kSynchronousMax) {
    throw AnalogInputError(node_id,
                           "TPDO1 transmission type " + std::to_string(tpdo1_transmission_type) +
                               " is not synchronous (1..240)",
                           Errc::kConfig);
  }
}

AnalogInputMaster::AnalogInputMaster(can::CanBus& bus, AnalogInputMasterConfig config)
    : bus_(bus), config_((config.validate(), config)), tpdo1_(default_tpdo1_mapping()) {}

void AnalogInputMaster::wait_for_boot_up(const FrameSink& sink) {
  if (canopen::receive_boot_up(bus_, config_.node_id, config_.boot_timeout, sink)) return;
  throw AnalogInputError(config_.node_id,
                         "no boot-up message (" + hex(canopen::cob::heartbeat(config_.node_id), 3) + " [00]) within " +
                             std::to_string(config_.boot_timeout.count()) +
                             " ms; is the module on the bus with this node ID?",
                         Errc::kTimeout);
}

void AnalogInputMaster::configure(const FrameSink& other_frames) {
  const canopen::NodeId node = config_.node_id;
  if (config_.boot == BootMode::kResetNode) {
    bus_.send(canopen::make_nmt_frame(canopen::NmtCommand::kResetNode, node));
  }
  wait_for_boot_up(other_frames);
  state_ = AnalogInputState{};
  state_.nmt_state = canopen::NmtState::kPreOperational;

  canopen::SdoClient sdo(bus_, node, config_.sdo_timeout, other_frames);
  const std::uint32_t device_type = sdo.read<std::uint32_t>(canopen::od::kDeviceType, 0);
  if ((device_type & 0xFFFF) != kProfile401) {
    throw AnalogInputError(node, "device type 0x1000 = " + hex(device_type, 8) +
                                     " is not a CiA 401 I/O module (low 16 bits must be 0x0191)");
  }
  if (!(device_type & kAnalogInputFunctionBit)) {
    throw AnalogInputError(node, "device type 0x1000 = " + hex(device_type, 8) +
                                     " has no analogue inputs (bit 0x00040000 clear)");
  }

  canopen::configure_tpdo(sdo, {.number = 1,
                                .transmission_type = config_.tpdo1_transmission_type,
                                .mapping = tpdo1_.mapping()});
  for (unsigned k = 2; k <= canopen::od::kPdoCount; ++k) {
    try {
      canopen::disable_tpdo(sdo, k);
    } catch (const canopen::SdoAbort& e) {
      if (e.code() != canopen::SdoAbortCode::kObjectDoesNotExist) throw;
    }
  }
  sdo.write<std::uint16_t>(canopen::od::kProducerHeartbeatTime, 0, config_.module_heartbeat_ms);
  if (config_.master_heartbeat_timeout_ms != 0) {
    sdo.write<std::uint32_t>(canopen::od::kConsumerHeartbeatTime, 1,
                             (std::uint32_t{config_.master_node_id} << 16) |
                                 config_.master_heartbeat_timeout_ms);
  }
}

bool AnalogInputMaster::handle(const can::CanFrame& f, std::uint64_t now_us) noexcept {
  if (f.rtr || f.extended) return false;
  const canopen::NodeId node = config_.node_id;
  if (f.id == canopen::cob::tpdo(1, node)) {
    if (!tpdo1_.assign(f.payload())) return true;  // short: ignored, keep the old sample
    for (std::size_t k = 0; k < kChannelCount; ++k) {
      state_.codes[k] = code_from_object_value(tpdo1_.get_position<std::int16_t>(k));
    }
    state_.fresh = true;
    ++state_.samples;
    state_.last_tpdo_us = now_us;
    return true;
  }
  if (f.id == canopen::cob::emcy(node)) {
    if (const auto m = canopen::decode_emcy(f)) {
      state_.emcy_code = m->error_code;
      if (m->is_reset()) {
        state_.over_range = false;
        state_.over_range_mask = 0;
      } else if (m->error_code == kEmcyInputOverRange) {
        state_.over_range = true;
        state_.over_range_mask = m->manufacturer[0];
      }
    }
    return true;
  }
  if (f.id == canopen::cob::heartbeat(node)) {
    if (f.length == 1) {
      if (const auto s = canopen::nmt_state_from_byte(f.data[0])) state_.nmt_state = *s;
    }
    return true;
  }
  return false;
}

}  // namespace hil::cia401
