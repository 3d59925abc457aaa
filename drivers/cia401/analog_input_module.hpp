// Device side: the emulated CiA 401 analogue input module (3 channels,
// 12-bit A/D, adc_model.hpp) on a hil::canopen::LocalNode (SDO server,
// TPDO1, NMT, heartbeat, SYNC, EMCY) with the object dictionary of
// analog_input_od.hpp. In the cell it digitises the 3-axis force sensor's
// analogue outputs (bridge amplifier volts, one per axis).
//
// Application interface: the sensor owner calls set_inputs(volts) (or
// set_input_codes(codes)) whenever the analogue signals change; the
// converter runs continuously, so 0x6401:1..3 hold the latest codes
// (left-justified). At every SYNC, inside handle(SYNC), TPDO1 (type 1)
// carries the three values to the master: the sample of that SYNC.
//
// Over range (EMCY). A channel is over range while its 0x6401 value is
// ≥ 0x6424 (upper limit) or ≤ 0x6425 (lower limit) of that channel; the
// defaults are the rails (+32752 / −32768), i.e. a saturated converter.
// While any channel is over range, EMCY error code 0x3000 (CiA 301 Table 21
// "voltage, generic": the input voltage is outside the converter's range;
// vendors' CiA 401 modules report input voltage over range in the 0x3xxx
// family) is active with error register bit 2 (voltage) and manufacturer
// byte 0 = the channel mask at the time it was raised (bit 0 = channel 1).
// It is sent once when the first channel goes over range and cleared
// (EMCY error reset 0x0000) when the last one returns. EMCY goes out only
// in Pre-operational and Operational (CiA 301); an over range present at
// boot is sent right after the boot-up message.
//
// Thread safety: every public method locks one internal mutex, so a bus
// thread calling handle() and a sensor thread calling set_inputs() may run
// concurrently.
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <mutex>

#include "drivers/can/can_bus.hpp"
#include "drivers/canopen/local_node.hpp"
#include "drivers/cia401/adc_model.hpp"
#include "drivers/cia401/analog_input_od.hpp"

namespace hil::cia401 {

using ChannelVolts = std::array<double, kChannelCount>;       ///< V, channels 1..3
using ChannelCodes = std::array<std::int16_t, kChannelCount>;  ///< 12-bit A/D codes

class AnalogInputModule {
 public:
  /// Builds the OD from `params` and the LocalNode on `bus`. Sends nothing
  /// (call start()). Throws canopen::CanopenError / OdError on bad
  /// parameters (message names the value). Setup path.
  AnalogInputModule(can::CanBus& bus, const AnalogInputParameters& params = {},
                    AdcConfig adc = {});
  AnalogInputModule(const AnalogInputModule&) = delete;
  AnalogInputModule& operator=(const AnalogInputModule&) = delete;

  /// Boot: boot-up message, NMT Pre-operational, heartbeat producer (from
  /// 0x1017). Never throws.
  void start(std::uint64_t t_us);
  /// Processes one received frame at `t_us` (µs, the host's time base).
  /// True if it concerned this node. Never throws; cycle-safe.
  bool handle(const can::CanFrame& frame, std::uint64_t t_us);
  /// Timers (heartbeat producer, SDO timeout). Call between frames, e.g.
  /// every 1 ms. Never throws.
  void process(std::uint64_t t_us);

  /// The analogue inputs in V: converted (AdcModel: quantised, clamped to
  /// the rails), stored in 0x6401:1..3, over range checked (EMCY). Never
  /// throws; cycle-safe.
  void set_inputs(const ChannelVolts& volts);
  /// The A/D codes directly (clamped to −2048..2047), as set_inputs.
  void set_input_codes(const ChannelCodes& codes);

  /// The current A/D codes (the value in 0x6401 >> 4).
  ChannelCodes codes() const;
  /// Bit k−1 set while channel k is over range.
  std::uint8_t over_range_mask() const;
  canopen::NmtState nmt_state() const;
  canopen::NodeId node_id() const;
  const AdcModel& adc() const { return adc_; }

  /// Direct access for tests and tools (lock mutex() if other threads run).
  canopen::LocalNode& node() { return *node_; }
  std::mutex& mutex() const { return mutex_; }

 private:
  void store_codes();          // codes_ -> 0x6401 (no hooks)
  void evaluate_over_range();  // mask from 0x6401 and the limits; EMCY raise / clear

  mutable std::mutex mutex_;
  AdcModel adc_;
  std::unique_ptr<canopen::LocalNode> node_;
  ChannelCodes codes_{};
  std::uint8_t over_range_mask_ = 0;
};

}  // namespace hil::cia401
