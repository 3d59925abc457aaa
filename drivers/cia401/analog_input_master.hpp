// Master side of the CiA 401 analogue input module: bring-up over SDO
// (setup path, blocking, throws), then the cyclic exchange (never throws):
// TPDO1 of each SYNC → the sample of that SYNC (three 12-bit A/D codes),
// and ForceScaling, the controller's configuration, turning codes into a
// force vector in N.
//
// Bring-up (configure()), in this order:
//   1. NMT reset node and wait for the boot-up message (or only wait for it);
//   2. check 0x1000: low 16 bits 0x0191 (CiA 401) and bit 18 (analogue
//      inputs present), else AnalogInputError naming the value read;
//   3. map TPDO1 = {0x6401:01, :02, :03} with the configured transmission
//      type (default 1: every SYNC), TPDO2..4 disabled (pdo_config.hpp);
//   4. heartbeat: 0x1017 (module produces) and, if set, 0x1016:01 =
//      master<<16 | ms.
// The node is left in Pre-operational; NMT start is the caller's (with the
// SYNC stream, like the drives).
//
// Units at this edge: A/D codes on the wire (0x6401 left-justified, the
// code is value >> 4, adc_model.hpp); N after ForceScaling.
#pragma once

#include <array>
#include <chrono>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>

#include "drivers/can/can_bus.hpp"
#include "drivers/canopen/common.hpp"
#include "drivers/canopen/communication_objects.hpp"
#include "drivers/canopen/nmt.hpp"
#include "drivers/canopen/pdo_mapping.hpp"
#include "drivers/cia401/analog_input_od.hpp"

namespace hil::cia401 {

/// The module could not be brought up (no boot-up, wrong device type, bad
/// master configuration). Errc::kDevice (kConfig for a bad configuration);
/// the message names the node and the offending value.
class AnalogInputError : public canopen::CanopenError {
 public:
  AnalogInputError(canopen::NodeId node, const std::string& what,
                   std::error_code code = Errc::kDevice);
  canopen::NodeId node() const { return node_; }

 private:
  canopen::NodeId node_;
};

/// A force scaling that cannot work (zero or non-finite factor, non-finite
/// offset). Errc::kConfig; the message names the axis and value.
class ForceScalingError : public Error {
 public:
  explicit ForceScalingError(const std::string& what) : Error(Errc::kConfig, what) {}
};

/// Codes → force, per axis i (x, y, z = channels 1, 2, 3):
///   F_i = newton_per_count[i] · (code_i − offset_counts[i])      [N]
/// Both come from the controller's configuration (the sensor's calibration
/// and the amplifier's zero); there is no default calibration in code.
struct ForceScaling {
  std::array<double, kChannelCount> newton_per_count{};  ///< N per A/D count; ≠ 0
  std::array<double, kChannelCount> offset_counts{};     ///< code at zero force

  /// Throws ForceScalingError naming the axis for a zero or non-finite
  /// factor or a non-finite offset. Setup path.
  void validate() const;
  /// The force in N of `codes` (formula above). Never throws; cycle-safe.
  std::array<double, kChannelCount> force_n(const std::array<std::int16_t, kChannelCount>& codes)
      const noexcept;
};

/// How bring-up finds the module.
enum class BootMode : std::uint8_t {
  kResetNode,      ///< send NMT reset node, wait for the boot-up message
  kWaitForBootUp,  ///< only wait for the boot-up message
};

struct AnalogInputMasterConfig {
  canopen::NodeId node_id = 3;
  BootMode boot = BootMode::kResetNode;
  std::chrono::milliseconds boot_timeout{3000};
  std::chrono::milliseconds sdo_timeout{500};
  std::uint16_t module_heartbeat_ms = 50;         ///< written to 0x1017
  canopen::NodeId master_node_id = 0x7F;
  std::uint16_t master_heartbeat_timeout_ms = 0;  ///< 0x1016:01 if ≠ 0 (module watches the master)
  std::uint8_t tpdo1_transmission_type = canopen::transmission::kSynchronousEvery;

  /// Throws AnalogInputError (Errc::kConfig) naming the field for an
  /// invalid node ID, a master ID equal to the module's, non-positive
  /// timeouts or a transmission type outside 1..240 (the sample must be
  /// synchronous).
  void validate() const;
};

/// What the controller sees of the module (updated by handle()).
struct AnalogInputState {
  std::array<std::int16_t, kChannelCount> codes{};  ///< A/D codes of the last TPDO1
  bool fresh = false;            ///< TPDO1 of this cycle arrived (since begin_cycle())
  std::uint64_t samples = 0;     ///< TPDO1 frames received
  std::uint64_t last_tpdo_us = 0;
  bool over_range = false;       ///< EMCY 0x3000 active (until its error reset)
  std::uint8_t over_range_mask = 0;  ///< EMCY manufacturer byte 0 (bit 0 = channel 1)
  std::uint16_t emcy_code = 0;   ///< last EMCY error code (0 after the reset)
  std::optional<canopen::NmtState> nmt_state;  ///< from the module's heartbeat
};

class AnalogInputMaster {
 public:
  using FrameSink = std::function<void(const can::ReceivedFrame&)>;

  /// Throws AnalogInputError from config.validate(). Sends nothing.
  AnalogInputMaster(can::CanBus& bus, AnalogInputMasterConfig config);

  /// Bring-up steps 1..4 (file comment). `other_frames` gets every frame
  /// not consumed while waiting. Throws AnalogInputError, canopen::SdoAbort,
  /// can::CanBusError. Not for the cycle.
  void configure(const FrameSink& other_frames = {});

  /// Consumes the module's TPDO1, EMCY and heartbeat (true if consumed); a
  /// TPDO1 shorter than 6 bytes is consumed and ignored. Never throws;
  /// cycle-safe.
  bool handle(const can::CanFrame& frame, std::uint64_t now_us) noexcept;
  /// Start of a cycle (before its SYNC): clears `fresh`. Cycle-safe.
  void begin_cycle() noexcept { state_.fresh = false; }

  const AnalogInputState& state() const { return state_; }
  canopen::NodeId node_id() const { return config_.node_id; }
  const AnalogInputMasterConfig& config() const { return config_; }

 private:
  void wait_for_boot_up(const FrameSink& sink);

  can::CanBus& bus_;
  AnalogInputMasterConfig config_;
  canopen::PdoPayload tpdo1_;
  AnalogInputState state_;
};

}  // namespace hil::cia401
