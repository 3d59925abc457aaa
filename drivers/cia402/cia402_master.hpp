// Master side, one drive: bring-up over SDO (setup path, blocking,
// throws), then the cyclic exchange (never throws, returns status):
// TPDOs parsed into a DriveState in SI units, the RPDO built from a
// DriveCommand, the enable walk as a per-cycle step with a timeout per
// state. Cia402Group (cia402_group.hpp) runs several of these on one bus
// with the SYNC, the master heartbeat and "wait for all TPDOs of cycle k".
//
// Bring-up (configure()), in this order:
//   1. NMT reset node and wait for the boot-up message (or only wait for it);
//   2. check 0x1000 (low 16 bits 0x0192 = CiA 402) and 0x6502 bit 0x200 (CST);
//   3. write the PDO mapping (standard procedure, pdo_config.hpp): RPDO1,
//      TPDO1, TPDO2 as configured (default: the CST mapping of
//      drive_object_dictionary.hpp), RPDO2..4 and TPDO3..4 disabled; a
//      load-side encoder in TPDO3, or on CAN FD in a 16-byte TPDO1;
//   4. 0x6060 = 10 and check 0x6061; 0x1006 = cycle period;
//   5. heartbeat: 0x1017 (drive produces) and 0x1016:01 = master<<16 | ms
//      (drive watches the master);
//   6. read 0x6076 rated torque, 0x6072 max torque, 0x608F resolution.
// The node is left in Pre-operational; NMT start and the enable walk are
// the group's job (they need the SYNC stream).
//
// Units at this edge: rad, rad/s, N·m inside; increments, increments/s,
// per mille of 0x6076 on the wire (scaling.hpp).
#pragma once

#include <chrono>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>

#include "drivers/can/can_bus.hpp"
#include "drivers/canopen/common.hpp"
#include "drivers/canopen/emcy.hpp"
#include "drivers/canopen/nmt.hpp"
#include "drivers/canopen/pdo_mapping.hpp"
#include "drivers/canopen/sdo_client.hpp"
#include "drivers/canopen/sdo_client.hpp"
#include "drivers/cia402/power_state_machine.hpp"
#include "drivers/cia402/scaling.hpp"

namespace hil::cia402 {

/// A drive could not be brought up or enabled. The message names the node,
/// the state it was in (if known) and what was expected, e.g.
/// "drive node 2 stuck in 'Fault' (statusword 0x0218, error code 0x2310)
/// for 0.400 s while enabling: ...".
class DriveError : public canopen::CanopenError {
 public:
  DriveError(canopen::NodeId node, std::optional<PowerState> state, const std::string& what);
  canopen::NodeId node() const { return node_; }
  /// The power state the drive was in, nullopt if unknown (no statusword).
  std::optional<PowerState> state() const { return state_; }

 private:
  canopen::NodeId node_;
  std::optional<PowerState> state_;
};

/// How bring-up finds the drive.
enum class BootMode : std::uint8_t {
  kResetNode,      ///< send NMT reset node, wait for the boot-up message
  kWaitForBootUp,  ///< only wait for the boot-up message (power the drive on now)
};

struct DriveMasterConfig {
  canopen::NodeId node_id = 1;
  BootMode boot = BootMode::kResetNode;
  std::chrono::milliseconds boot_timeout{3000};
  std::chrono::milliseconds sdo_timeout{500};
  /// Max time the drive may stay in one state during the enable walk
  /// (standard masters give each step 0.4 s).
  std::chrono::milliseconds step_timeout{400};
  std::uint32_t cycle_period_us = 4000;          ///< written to 0x1006
  /// Written to the emulated drive's manufacturer object 0x2000 (SYNC loss
  /// after this many 0x1006 periods, 0 = off) when set; lockstep runs on a
  /// slow machine need more than the default 3. Leave unset for drives
  /// without that object.
  std::optional<std::uint8_t> sync_timeout_factor;
  std::uint16_t drive_heartbeat_ms = 50;         ///< written to 0x1017
  canopen::NodeId master_node_id = 0x7F;         ///< the heartbeat the drive watches
  std::uint16_t master_heartbeat_timeout_ms = 100;  ///< written to 0x1016:01 (0 = none)
  bool configure_pdos = true;                    ///< false: use the drive's defaults as they are
  canopen::PdoMapping rpdo1_mapping;             ///< empty: default CST mapping
  canopen::PdoMapping tpdo1_mapping;             ///< empty: default
  canopen::PdoMapping tpdo2_mapping;             ///< empty: default
  std::uint8_t tpdo1_transmission_type = 1;      ///< every SYNC
  std::uint8_t tpdo2_transmission_type = 0xFF;   ///< on change; 1 = every SYNC
  std::uint16_t tpdo2_inhibit_time_100us = 10;   ///< 1 ms
  /// Load-side (second) encoder, increments per load revolution: > 0 maps
  /// TPDO3 {0x60E4:01, 0x60E5:01} every SYNC and fills DriveState's load_*
  /// fields; 0 (default): none, TPDO3 disabled.
  std::uint32_t load_counts_per_rev = 0;
  /// The bus is CAN FD (CiA 1301): RPDO1 goes as an FD frame with BRS, the
  /// drive's mappings may hold 64 bytes, and a load-side encoder is mapped
  /// into TPDO1 with the motor encoder (default_tpdo1_fd_load_mapping: 16
  /// bytes every SYNC) instead of TPDO3, which is disabled. The drive must
  /// be on CAN FD too (it refuses the mapping with 0x06040042 otherwise).
  bool can_fd = false;

  /// Throws DriveError naming the field for an invalid node ID, zero period
  /// or timeouts.
  void validate() const;
};

/// What the controller sees of one drive (updated by handle()).
struct DriveState {
  double position_rad = 0.0;       ///< 0x6064 converted
  double velocity_rad_s = 0.0;     ///< 0x606C converted
  double torque_actual_nm = 0.0;   ///< 0x6077 converted (last received)
  std::uint16_t statusword = 0;    ///< 0x6041 (last received)
  std::optional<PowerState> state; ///< decoded statusword; nullopt before the first one
  bool fault = false;              ///< Fault / Fault reaction active, or an EMCY error active
  std::uint16_t fault_code = 0;    ///< last EMCY error code (0 after the EMCY reset)
  std::uint8_t fault_detail = 0;   ///< its manufacturer byte 0 (CommFaultReason for 0x8100)
  bool heartbeat_lost = false;     ///< the drive's heartbeat timed out
  std::optional<canopen::NmtState> nmt_state;  ///< from the drive's heartbeat
  bool has_load = false;           ///< the drive reports a load-side encoder (TPDO3, or TPDO1 on CAN FD)
  double load_position_rad = 0.0;  ///< 0x60E4:01 converted (load side)
  double load_velocity_rad_s = 0.0;  ///< 0x60E5:01 converted (load side)
  bool fresh = false;              ///< every synchronous TPDO of this cycle arrived
  std::uint64_t last_tpdo_us = 0;  ///< `now_us` of the last TPDO
};

/// One cycle's command.
struct DriveCommand {
  double torque_nm = 0.0;  ///< converted to per mille of 0x6076 (saturated to INT16)
};

/// Result of one enable_step().
enum class EnableStatus : std::uint8_t { kInProgress, kEnabled, kTimedOut };

class Cia402Master {
 public:
  /// Frames that arrive during blocking SDO transfers and are not for this
  /// drive go here (a shared receive loop loses nothing).
  using FrameSink = std::function<void(const can::ReceivedFrame&)>;

  /// Throws DriveError from config.validate(). Sends nothing.
  Cia402Master(can::CanBus& bus, DriveMasterConfig config);

  // ---- setup (blocking, throws DriveError / canopen::SdoAbort / can::CanBusError) ----

  /// Bring-up steps 1..6 (file comment). `other_frames` receives every frame
  /// not consumed while waiting. Not for the cycle.
  void configure(const FrameSink& other_frames = {});
  /// Reads 0x6041 over SDO into the state (after NMT start, before the
  /// cyclic exchange). Not for the cycle.
  void read_statusword(const FrameSink& other_frames = {});

  // ---- cyclic (never throw) ----

  /// Consumes this drive's TPDOs, EMCY and heartbeat. True if consumed.
  /// Cycle-safe.
  bool handle(const can::CanFrame& frame, std::uint64_t now_us);
  /// Start of cycle k (call just before its SYNC goes out, after the frames
  /// already received were handled): clears the fresh flags. If the drive
  /// has been answering SYNCs but cycle k−1's TPDO1 never came, that TPDO is
  /// probably still on its way (a late drive answers every SYNC, in order):
  /// the first TPDO1 of cycle k is then taken as k−1's (its values are
  /// applied, it does not complete the cycle) and the second completes it.
  void begin_cycle();
  /// True when every synchronous TPDO of this cycle arrived.
  bool cycle_complete() const;
  /// The cycle's deadline passed: a TPDO1 held back as the late one of the
  /// previous cycle is accepted as this cycle's after all (it may have been
  /// the only one: the previous cycle's frame was lost). Cycle-safe.
  void end_cycle_wait();
  /// TPDO1 frames taken as the previous cycle's late answer (counter).
  std::uint64_t late_tpdos() const { return late_tpdos_; }
  /// The RPDO1 frame with the current controlword and `command` (torque
  /// converted to per mille, saturated). Cycle-safe.
  can::CanFrame rpdo_frame(const DriveCommand& command) const;
  /// Sends rpdo_frame(command). Returns {} when sent, else the bus's send
  /// status (also counted in command_sends()). Never throws (the mapping
  /// was fixed by configure()); cycle-safe.
  std::error_code send_command(const DriveCommand& command) noexcept;
  /// RPDO1 commands sent and failed, with the last failure's status.
  const can::SendCounters& command_sends() const noexcept { return command_sends_; }

  /// One step of the enable walk (call once per cycle after the TPDOs):
  /// sets the controlword toward Operation enabled from the last statusword
  /// (fault reset as a rising edge of bit 7). kTimedOut once the drive
  /// stayed in one state longer than step_timeout; stuck_error() then says
  /// where. Cycle-safe.
  EnableStatus enable_step(std::uint64_t now_us);
  /// The DriveError for the current stuck state (after kTimedOut).
  DriveError stuck_error(std::uint64_t now_us) const;

  void set_controlword(std::uint16_t controlword) { controlword_ = controlword; }
  std::uint16_t controlword() const { return controlword_; }

  const DriveState& state() const { return state_; }
  void set_heartbeat_lost(bool lost) { state_.heartbeat_lost = lost; }
  const DriveScaling& scaling() const { return scaling_; }
  std::uint16_t max_torque_permille() const { return max_torque_permille_; }
  canopen::NodeId node_id() const { return config_.node_id; }
  const DriveMasterConfig& config() const { return config_; }
  /// Synchronous TPDO numbers configured (1 and maybe 2).
  bool tpdo_is_synchronous(unsigned k) const;

 private:
  void wait_for_boot_up(const FrameSink& sink);
  void apply_tpdo(const canopen::PdoPayload& payload);
  void configure_tpdo1(canopen::SdoClient& sdo);
  void configure_load_tpdo(canopen::SdoClient& sdo);
  canopen::PdoFrameFormat pdo_frames() const;
  void update_fault_flag();

  can::CanBus& bus_;
  DriveMasterConfig config_;
  DriveScaling scaling_;
  std::uint16_t max_torque_permille_ = 1000;
  mutable canopen::PdoPayload rpdo1_;  // scratch for rpdo_frame (no allocation in the cycle)
  canopen::PdoPayload tpdo1_;
  canopen::PdoPayload tpdo2_;
  canopen::PdoPayload tpdo3_;  // the load-side encoder (empty mapping when none, or in TPDO1 on CAN FD)
  DriveScaling load_scaling_;  // load_counts_per_rev per revolution
  std::uint16_t controlword_ = 0;
  DriveState state_;
  bool tpdo1_seen_ = false;
  bool tpdo2_seen_ = false;
  bool tpdo3_seen_ = false;
  bool tpdo1_ever_ = false;    // the drive has answered a SYNC with TPDO1
  bool tpdo1_owed_ = false;    // the previous cycle's TPDO1 is still on its way
  bool tpdo1_held_ = false;    // this cycle's first TPDO1 was taken as that late one
  std::uint64_t late_tpdos_ = 0;
  can::SendCounters command_sends_;
  bool emcy_active_ = false;
  // enable walk
  std::optional<PowerState> step_state_;
  std::uint64_t step_started_us_ = 0;
  bool step_started_ = false;
};

}  // namespace hil::cia402
