// ForceSensorPort of a 3-axis force sensor read through a CiA 401
// analogue input module (drivers/cia401), the five-bar cell's sensor.
//
//   start()    the master's bring-up (NMT reset, 0x1000 check, TPDO1 =
//              0x6401:01..03 on every SYNC, heartbeat), then NMT start;
//   request()  nothing to send (TPDO1 follows SYNC): arms this cycle;
//   handle()   the module's TPDO1 / EMCY / heartbeat;
//   poll()     this SYNC's TPDO1 -> codes -> ForceScaling -> force_S_n [N]
//              (torque zero: the sensor has three force axes), usable
//              unless a channel is over range (EMCY 0x3000), minus the tare.
// A TPDO1 of a cycle declared missing() that comes later is skipped (the
// next one is the cycle's). Limit: a TPDO1 of a drives-only cycle
// (CellHardware::read with_sensor = false, the lockstep padding) still queued
// when the next request() is armed is taken for that cycle's sample (one
// cycle old, and from then on one behind); the module's TPDO1 must reach
// the controller before the drives' TPDOs of its SYNC, or the port needs
// the frames' receive times (not in ForceSensorPort::handle yet).
// Units: A/D codes at the wire, N after the scaling (the controller's
// calibration, [devices] sensor_n_per_count / sensor_offset_counts).
#pragma once

#include <array>
#include <cstdint>

#include "drivers/cia401/analog_input_master.hpp"
#include "hil/controller/force_sensor_port.hpp"

namespace hil::controller {

class Cia401ForceSensorPort final : public ForceSensorPort {
 public:
  /// Throws cia401::AnalogInputError for a bad master configuration and
  /// cia401::ForceScalingError for a bad scaling. Sends nothing. The bus
  /// must outlive this.
  Cia401ForceSensorPort(can::CanBus& bus, const hil::cia401::AnalogInputMasterConfig& config,
                        const hil::cia401::ForceScaling& scaling);

  /// Bring-up over SDO, then NMT start of the module. Blocking; throws
  /// cia401::AnalogInputError, canopen::SdoAbort, can::CanBusError.
  void start() override;
  std::string identity() const override;
  /// Arms the wait for this SYNC's TPDO1 (nothing is sent). Cycle-safe.
  bool request() noexcept override;
  bool handle(const can::CanFrame& frame) noexcept override;
  std::optional<ForceSample> poll() noexcept override;
  void missing() noexcept override;
  void tare(int n_samples) noexcept override;
  std::string describe() const override;
  bool answers_every_sync() const noexcept override { return true; }  // TPDO1, transmission type 1
  std::string describe_last_sample() const override;

  const hil::cia401::AnalogInputMaster& master() const noexcept { return master_; }
  const hil::cia401::ForceScaling& scaling() const noexcept { return scaling_; }

 private:
  can::CanBus& bus_;
  hil::cia401::AnalogInputMaster master_;
  hil::cia401::ForceScaling scaling_;
  bool armed_ = false;
  int late_pending_ = 0;  ///< TPDO1s of cycles declared missing that may still arrive
  int tare_remaining_ = 0, tare_total_ = 0;
  hil::control::Vector3 tare_sum_n_ = hil::control::Vector3::Zero();
  hil::control::Vector3 bias_n_ = hil::control::Vector3::Zero();
  ForceSample last_;
  std::array<std::int16_t, hil::cia401::kChannelCount> last_codes_{};
  std::uint8_t last_over_range_mask_ = 0;
};

}  // namespace hil::controller
