#include "drivers/cia402/drive_object_dictionary.hpp"

#include <string>

#include "drivers/canopen/communication_objects.hpp"
#include "drivers/canopen/eds.hpp"

namespace hil::cia402 {

using canopen::Access;
using canopen::DataType;
using canopen::OdEntry;
using canopen::OdObject;

canopen::PdoMapping default_rpdo1_mapping() {
  return {{obj::kControlword, 0, 16}, {obj::kTargetTorque, 0, 16}};
}
canopen::PdoMapping default_tpdo1_mapping() {
  return {{obj::kPositionActual, 0, 32}, {obj::kVelocityActual, 0, 32}};
}
canopen::PdoMapping default_tpdo2_mapping() {
  return {{obj::kStatusword, 0, 16}, {obj::kTorqueActual, 0, 16}};
}
canopen::PdoMapping default_tpdo3_load_mapping() {
  return {{obj::kAdditionalPositionActual, 1, 32}, {obj::kAdditionalVelocityActual, 1, 32}};
}
canopen::PdoMapping default_tpdo1_fd_load_mapping() {
  canopen::PdoMapping m = default_tpdo1_mapping();
  const canopen::PdoMapping load = default_tpdo3_load_mapping();
  m.insert(m.end(), load.begin(), load.end());
  return m;
}

void DriveParameters::validate() const {
  canopen::validate_node_id(node_id, "drive node ID");
  if (rated_torque_mnm == 0) {
    throw canopen::CanopenError("drive rated torque 0x6076 is 0 mN·m; give a positive value");
  }
  if (encoder_increments == 0 || motor_revolutions == 0) {
    throw canopen::CanopenError("drive encoder resolution 0x608F " +
                                std::to_string(encoder_increments) + " increments / " +
                                std::to_string(motor_revolutions) +
                                " revolutions: both must be positive");
  }
  if (max_torque_permille > 32767) {
    throw canopen::CanopenError("drive max torque 0x6072 " + std::to_string(max_torque_permille) +
                                " per mille exceeds the INTEGER16 target torque range 32767");
  }
  const auto q = quick_stop_option_code;
  if (q != 1 && q != 2 && q != 5 && q != 6) {
    throw canopen::CanopenError("drive quick stop option code 0x605A " + std::to_string(q) +
                                " not supported; use 1, 2 (stop, then Switch on disabled) or 5, 6 "
                                "(stop and stay in Quick stop active)");
  }
}

canopen::ObjectDictionary make_drive_object_dictionary(const DriveParameters& p) {
  p.validate();
  canopen::ObjectDictionary od;

  canopen::CommunicationParameters comm;
  comm.node_id = p.node_id;
  comm.device_type = kServoDriveDeviceType;
  comm.device_name = p.device_name;
  comm.vendor_id = p.vendor_id;
  comm.product_code = p.product_code;
  comm.revision_number = p.revision_number;
  comm.serial_number = p.serial_number;
  comm.producer_heartbeat_ms = p.producer_heartbeat_ms;
  comm.communication_cycle_period_us = p.communication_cycle_period_us;
  comm.rpdos = {{.number = 1,
                 .transmission_type = canopen::transmission::kSynchronousEvery,
                 .mapping = default_rpdo1_mapping()}};
  // CAN FD: both encoders in the one TPDO1 (file comment of the header).
  const bool fd_load_tpdo1 = p.can_fd && p.load_encoder_increments > 0;
  comm.pdo_frames = p.can_fd ? canopen::PdoFrameFormat::fd_brs() : canopen::PdoFrameFormat::classic();
  comm.tpdos = {{.number = 1,
                 .transmission_type = canopen::transmission::kSynchronousEvery,
                 .mapping = fd_load_tpdo1 ? default_tpdo1_fd_load_mapping() : default_tpdo1_mapping()},
                {.number = 2,
                 .transmission_type = canopen::transmission::kEventProfile,
                 .inhibit_time_100us = p.tpdo2_inhibit_time_100us,
                 .mapping = default_tpdo2_mapping()}};
  if (p.load_encoder_increments > 0 && !fd_load_tpdo1)
    comm.tpdos.push_back({.number = 3,
                          .transmission_type = canopen::transmission::kSynchronousEvery,
                          .mapping = default_tpdo3_load_mapping()});
  canopen::add_communication_objects(od, comm);

  // ---- manufacturer-specific ----
  od.add(OdObject::variable(obj::kSyncTimeoutFactor, "SYNC timeout factor", DataType::kUnsigned8,
                            Access::kRw, std::int64_t{p.sync_timeout_factor}, false,
                            std::int64_t{0}, std::int64_t{255}));

  // ---- CiA 402 ----
  od.add(OdObject::variable(obj::kErrorCode, "Error code", DataType::kUnsigned16, Access::kRo,
                            std::int64_t{0}, true));
  od.add(OdObject::variable(obj::kControlword, "Controlword", DataType::kUnsigned16, Access::kRww,
                            std::int64_t{0}, true));
  od.add(OdObject::variable(obj::kStatusword, "Statusword", DataType::kUnsigned16, Access::kRo,
                            std::int64_t{0}, true));
  od.add(OdObject::variable(obj::kQuickStopOptionCode, "Quick stop option code",
                            DataType::kInteger16, Access::kRw,
                            std::int64_t{p.quick_stop_option_code}, false, std::int64_t{1},
                            std::int64_t{6}));
  od.add(OdObject::variable(obj::kModesOfOperation, "Modes of operation", DataType::kInteger8,
                            Access::kRww, std::int64_t{kModeCst}, true));
  od.add(OdObject::variable(obj::kModesOfOperationDisplay, "Modes of operation display",
                            DataType::kInteger8, Access::kRo, std::int64_t{kModeCst}, true));
  od.add(OdObject::variable(obj::kPositionActual, "Position actual value", DataType::kInteger32,
                            Access::kRo, std::int64_t{0}, true));
  od.add(OdObject::variable(obj::kVelocityActual, "Velocity actual value", DataType::kInteger32,
                            Access::kRo, std::int64_t{0}, true));
  od.add(OdObject::variable(obj::kTargetTorque, "Target torque", DataType::kInteger16,
                            Access::kRww, std::int64_t{0}, true));
  od.add(OdObject::variable(obj::kMaxTorque, "Max torque", DataType::kUnsigned16, Access::kRw,
                            std::int64_t{p.max_torque_permille}, true, std::int64_t{0},
                            std::int64_t{32767}));
  od.add(OdObject::variable(obj::kRatedTorque, "Motor rated torque", DataType::kUnsigned32,
                            Access::kRo, std::int64_t{p.rated_torque_mnm}, false));
  od.add(OdObject::variable(obj::kTorqueActual, "Torque actual value", DataType::kInteger16,
                            Access::kRo, std::int64_t{0}, true));
  auto u32_ro = [](std::uint8_t sub, const char* name, std::uint32_t value) {
    OdEntry e;
    e.subindex = sub;
    e.name = name;
    e.type = DataType::kUnsigned32;
    e.access = Access::kRo;
    e.default_value = std::int64_t{value};
    return e;
  };
  od.add(OdObject::record(obj::kEncoderResolution, "Position encoder resolution",
                          {u32_ro(1, "Encoder increments", p.encoder_increments),
                           u32_ro(2, "Motor revolutions", p.motor_revolutions)}));
  if (p.load_encoder_increments > 0) {
    od.add(OdObject::array(obj::kAdditionalPositionActual, "Additional position actual value", 1,
                           "Additional position actual value", DataType::kInteger32, Access::kRo,
                           std::int64_t{0}, true));
    od.add(OdObject::array(obj::kAdditionalVelocityActual, "Additional velocity actual value", 1,
                           "Additional velocity actual value", DataType::kInteger32, Access::kRo,
                           std::int64_t{0}, true));
  }
  od.add(OdObject::variable(obj::kSupportedDriveModes, "Supported drive modes",
                            DataType::kUnsigned32, Access::kRo,
                            std::int64_t{kSupportedModeCstBit}, false));
  return od;
}

std::string generate_drive_eds(const DriveParameters& params) {
  const canopen::ObjectDictionary od = make_drive_object_dictionary(params);
  canopen::EdsFileInfo info;
  info.file_name = "drive.eds";
  info.description = "Emulated CiA 402 servo drive, Cyclic Synchronous Torque (generated from "
                     "drivers/cia402/drive_object_dictionary.cpp; do not edit)";
  info.created_by = "hil::cia402 generate_drive_eds";
  info.vendor_name = "hil (emulator)";
  info.product_name = params.device_name;
  return canopen::generate_eds(od, info);
}

}  // namespace hil::cia402
