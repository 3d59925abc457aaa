#include "hil/controller/force_sensor_port.hpp"

#include "hil/controller/ati_force_sensor_port.hpp"
#include "hil/controller/cia401_force_sensor_port.hpp"

namespace hil::controller {

std::unique_ptr<ForceSensorPort> make_force_sensor_port(can::CanBus& bus, const hil::cell::ForceSensorSpec& spec,
                                                        const ForceSensorPortConfig& config) {
  switch (spec.kind) {
    case hil::cell::ForceSensorKind::kAtiNetCanOem: {
      ati::FtSensorMasterConfig c;
      c.base = spec.base;
      c.streaming = spec.streaming;
      return std::make_unique<AtiForceSensorPort>(bus, c);
    }
    case hil::cell::ForceSensorKind::kCia401AnalogInput: {
      if (!config.cia401_scaling)
        throw hil::cell::DeviceListError(
            "devices.sensor_n_per_count, devices.sensor_offset_counts: a cia401_analog sensor needs its scaling "
            "(the controller's calibration; there is no default)");
      hil::cia401::AnalogInputMasterConfig c;
      c.node_id = spec.node_id;
      c.master_node_id = config.master_node_id;
      c.module_heartbeat_ms = config.module_heartbeat_ms;
      c.master_heartbeat_timeout_ms = config.master_heartbeat_timeout_ms;
      return std::make_unique<Cia401ForceSensorPort>(bus, c, *config.cia401_scaling);
    }
  }
  throw hil::cell::DeviceListError(std::string("devices.sensor_kind: the controller cannot drive \"") +
                                   hil::cell::to_string(spec.kind) + "\"");
}

}  // namespace hil::controller
