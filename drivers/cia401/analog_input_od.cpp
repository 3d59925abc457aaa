#include "drivers/cia401/analog_input_od.hpp"

#include <string>

#include "drivers/canopen/communication_objects.hpp"
#include "drivers/canopen/eds.hpp"

namespace hil::cia401 {

using canopen::Access;
using canopen::DataType;
using canopen::OdObject;

canopen::PdoMapping default_tpdo1_mapping() {
  return {{obj::kReadAnalogInput16, 1, 16},
          {obj::kReadAnalogInput16, 2, 16},
          {obj::kReadAnalogInput16, 3, 16}};
}

void AnalogInputParameters::validate() const {
  canopen::validate_node_id(node_id, "analog input module node ID");
  if (lower_limit >= upper_limit) {
    throw canopen::CanopenError("analog input lower limit 0x6425 " + std::to_string(lower_limit) +
                                " must be below the upper limit 0x6424 " +
                                std::to_string(upper_limit));
  }
}

canopen::ObjectDictionary make_analog_input_object_dictionary(const AnalogInputParameters& p) {
  p.validate();
  canopen::ObjectDictionary od;

  canopen::CommunicationParameters comm;
  comm.node_id = p.node_id;
  comm.device_type = kAnalogInputDeviceType;
  comm.device_name = p.device_name;
  comm.vendor_id = p.vendor_id;
  comm.product_code = p.product_code;
  comm.revision_number = p.revision_number;
  comm.serial_number = p.serial_number;
  comm.producer_heartbeat_ms = p.producer_heartbeat_ms;
  comm.tpdos = {{.number = 1,
                 .transmission_type = canopen::transmission::kSynchronousEvery,
                 .mapping = default_tpdo1_mapping()}};
  canopen::add_communication_objects(od, comm);

  // ---- CiA 401 ----
  od.add(OdObject::array(obj::kReadAnalogInput16, "Read analogue input 16-bit", kChannelCount,
                         "Analogue input", DataType::kInteger16, Access::kRo, std::int64_t{0},
                         true));
  od.add(OdObject::array(obj::kUpperLimit, "Analogue input interrupt upper limit integer",
                         kChannelCount, "Upper limit", DataType::kInteger32, Access::kRw,
                         std::int64_t{p.upper_limit}));
  od.add(OdObject::array(obj::kLowerLimit, "Analogue input interrupt lower limit integer",
                         kChannelCount, "Lower limit", DataType::kInteger32, Access::kRw,
                         std::int64_t{p.lower_limit}));
  return od;
}

std::string generate_analog_input_eds(const AnalogInputParameters& p) {
  const canopen::ObjectDictionary od = make_analog_input_object_dictionary(p);
  canopen::EdsFileInfo info;
  info.file_name = "analog_input.eds";
  info.description = "Emulated CiA 401 analogue input module, 3 x 12-bit (generated from "
                     "drivers/cia401/analog_input_od.cpp; do not edit)";
  info.created_by = "hil::cia401 generate_analog_input_eds";
  info.vendor_name = "hil (emulator)";
  info.product_name = p.device_name;
  return canopen::generate_eds(od, info);
}

}  // namespace hil::cia401
