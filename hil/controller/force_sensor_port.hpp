// The controller's view of a cell's force sensor, whatever its kind: start
// it (setup), then per cycle request the sample of SYNC k, feed it frames,
// and take the sample when it is complete. AtiForceSensorPort is the ATI
// Net CAN OEM board's (drivers/ati), Cia401ForceSensorPort a 3-axis sensor
// behind a CiA 401 analogue input module (drivers/cia401);
// make_force_sensor_port() picks the implementation from the device list's
// sensor kind.
#pragma once

#include <memory>
#include <optional>
#include <string>

#include "control/types.hpp"
#include "drivers/can/can_bus.hpp"
#include "drivers/cell/device_list.hpp"
#include "drivers/cia401/analog_input_master.hpp"

namespace hil::controller {

/// One sample of the sensor, in its own frame S, bias removed.
struct ForceSample {
  bool usable = false;                      ///< false: a sensor fault or saturated gauges
  hil::control::Vector3 force_S_n = hil::control::Vector3::Zero();
  hil::control::Vector3 torque_S_nm = hil::control::Vector3::Zero();
  std::uint16_t status_word = 0;            ///< the device's own status (0 if none)
  const char* status = "ok";                ///< static text naming the status
};

class ForceSensorPort {
 public:
  virtual ~ForceSensorPort() = default;
  /// Setup: identifies and configures the sensor (blocking). Throws naming
  /// what failed. Call before the cyclic exchange, with the bus to itself.
  virtual void start() = 0;
  /// After start(): what the sensor said it is (serial, firmware, ...).
  virtual std::string identity() const = 0;
  /// Begins the sample of this SYNC (a request frame, or arming a streamed
  /// one). False if the send failed. Cycle-safe.
  virtual bool request() noexcept = 0;
  /// Offers a received frame; true if it was the sensor's. Cycle-safe.
  virtual bool handle(const can::CanFrame& frame) noexcept = 0;
  /// This cycle's sample once complete (skipping stale ones). Cycle-safe.
  virtual std::optional<ForceSample> poll() noexcept = 0;
  /// The cycle's deadline passed without the sample. Cycle-safe.
  virtual void missing() noexcept = 0;
  /// Tare over the next n usable samples (mean becomes the bias). Cycle-safe.
  virtual void tare(int n_samples) noexcept = 0;
  /// "F/T sensor reply (base 0x01)"-style name of what answers, for messages.
  virtual std::string describe() const = 0;
  /// True if the sensor sends its sample on every SYNC, requested or not (a
  /// CiA 401 module's synchronous TPDO, the ATI's streaming mode): the
  /// hardware then waits for it even in cycles that do not use it, so a
  /// sample never arrives one cycle late into the next. Cycle-safe.
  virtual bool answers_every_sync() const noexcept = 0;
  /// The last polled sample's status in words (for a fault message).
  virtual std::string describe_last_sample() const = 0;
};

/// What a sensor port needs beyond the device list: the controller's own
/// settings (the CiA 401 module's scaling and heartbeats).
struct ForceSensorPortConfig {
  /// kCia401AnalogInput: codes -> N, the controller's calibration ([devices]
  /// sensor_n_per_count, sensor_offset_counts); required for that kind.
  std::optional<hil::cia401::ForceScaling> cia401_scaling;
  std::uint8_t master_node_id = 0x7F;             ///< the controller's node (the module may watch its heartbeat)
  std::uint16_t module_heartbeat_ms = 50;         ///< CiA 401 module: 0x1017
  std::uint16_t master_heartbeat_timeout_ms = 0;  ///< CiA 401 module: 0x1016:01 (0: not watched)
};

/// The port for `spec`'s kind on `bus` (which must outlive it). Throws
/// hil::cell::DeviceListError for a kind the controller cannot drive or a
/// CiA 401 sensor without `config.cia401_scaling`, and
/// cia401::ForceScalingError for a bad scaling. Setup path.
std::unique_ptr<ForceSensorPort> make_force_sensor_port(can::CanBus& bus, const hil::cell::ForceSensorSpec& spec,
                                                        const ForceSensorPortConfig& config = {});

}  // namespace hil::controller
