// The CiA 402 power drive system (PDS) finite state machine, pure logic.
//
// No bus, no clock: the device feeds it controlwords and "one period has
// passed" steps, the master uses the statusword decoder and the
// next-controlword helper. Numbers of states, commands and transitions are
// those of CiA 402 part 2 (IEC 61800-7-201), section "PDS FSM":
//
//            Start
//              │ 0 (automatic)
//     Not ready to switch on
//              │ 1 (automatic, initialisation done)
//     Switch on disabled  ◄──────────────── 7, 9, 10, 12 ◄── ┐        ┌── 15 ── Fault
//              │ 2 shutdown          ▲                       │        │           ▲
//     Ready to switch on ── 6, 8 ────┘ (shutdown)            │        │           │ 14
//              │ 3 switch on                                 │        │ Fault reaction active
//     Switched on ◄── 5 (disable operation)                  │        │           ▲
//              │ 4 enable operation                          │        │           │ 13 (from any state)
//     Operation enabled ── 11 quick stop ──► Quick stop active ── 16 enable operation (option 5..8)
//
// Statusword state bits (mask / value):
//   Not ready to switch on  0x4F / 0x00     Switched on        0x6F / 0x23
//   Switch on disabled      0x4F / 0x40     Operation enabled  0x6F / 0x27
//   Ready to switch on      0x6F / 0x21     Quick stop active  0x6F / 0x07
//   Fault reaction active   0x4F / 0x0F     Fault              0x4F / 0x08
// Other statusword bits: 4 voltage enabled, 5 quick stop (1 = NOT active),
// 7 warning, 9 remote, 10 target reached, 11 internal limit active.
//
// Controlword commands (bits 7 fault reset, 3 enable operation, 2 quick stop
// (0 = active), 1 enable voltage, 0 switch on):
//   shutdown              0xxx x110  (mask 0x87, value 0x06)
//   switch on             0xxx 0111  (mask 0x8F, value 0x07)
//   switch on + enable    0xxx 1111  (mask 0x8F, value 0x0F)
//   disable voltage       0xxx xx0x  (mask 0x82, value 0x00)
//   quick stop            0xxx x01x  (mask 0x86, value 0x02)
//   disable operation     0xxx 0111  (mask 0x8F, value 0x07)
//   enable operation      0xxx 1111  (mask 0x8F, value 0x0F)
//   fault reset           rising edge of bit 7 (0 → 1)
// A command that has no transition from the current state is ignored (the
// state does not change), as the standard requires.
#pragma once

#include <cstdint>
#include <optional>

namespace hil::cia402 {

enum class PowerState : std::uint8_t {
  kNotReadyToSwitchOn,
  kSwitchOnDisabled,
  kReadyToSwitchOn,
  kSwitchedOn,
  kOperationEnabled,
  kQuickStopActive,
  kFaultReactionActive,
  kFault,
};

/// The standard's name of a state ("Switch on disabled", ...).
const char* to_string(PowerState state);

/// A decoded controlword command (the fault-reset edge is handled separately
/// because it depends on the previous controlword).
enum class Command : std::uint8_t {
  kShutdown,
  kSwitchOn,                 ///< 0x07: switch on, or disable operation from Operation enabled
  kSwitchOnEnableOperation,  ///< 0x0F: enable operation (from Ready: switch on + enable)
  kDisableVoltage,
  kQuickStop,
  kNone,                     ///< bit 7 set (fault reset held): no state command
};

const char* to_string(Command command);

/// Decode bits 0..3 and 7 of a controlword into a command. Pure, cycle-safe.
Command decode_controlword(std::uint16_t controlword);

// Controlword bits and canonical command values.
inline constexpr std::uint16_t kCwSwitchOn = 1u << 0;
inline constexpr std::uint16_t kCwEnableVoltage = 1u << 1;
inline constexpr std::uint16_t kCwQuickStop = 1u << 2;  ///< 0 = quick stop requested
inline constexpr std::uint16_t kCwEnableOperation = 1u << 3;
inline constexpr std::uint16_t kCwFaultReset = 1u << 7;
inline constexpr std::uint16_t kCwHalt = 1u << 8;
inline constexpr std::uint16_t kCmdShutdown = 0x0006;
inline constexpr std::uint16_t kCmdSwitchOn = 0x0007;
inline constexpr std::uint16_t kCmdEnableOperation = 0x000F;
inline constexpr std::uint16_t kCmdDisableOperation = 0x0007;
inline constexpr std::uint16_t kCmdDisableVoltage = 0x0000;
inline constexpr std::uint16_t kCmdQuickStop = 0x0002;
inline constexpr std::uint16_t kCmdFaultReset = 0x0080;

// Statusword bits.
inline constexpr std::uint16_t kSwReadyToSwitchOn = 1u << 0;
inline constexpr std::uint16_t kSwSwitchedOn = 1u << 1;
inline constexpr std::uint16_t kSwOperationEnabled = 1u << 2;
inline constexpr std::uint16_t kSwFault = 1u << 3;
inline constexpr std::uint16_t kSwVoltageEnabled = 1u << 4;
inline constexpr std::uint16_t kSwQuickStop = 1u << 5;  ///< 1 = quick stop NOT active
inline constexpr std::uint16_t kSwSwitchOnDisabled = 1u << 6;
inline constexpr std::uint16_t kSwWarning = 1u << 7;
inline constexpr std::uint16_t kSwRemote = 1u << 9;
inline constexpr std::uint16_t kSwTargetReached = 1u << 10;
inline constexpr std::uint16_t kSwInternalLimitActive = 1u << 11;
/// CST mode-specific bit 12: 1 = the drive follows the target torque.
inline constexpr std::uint16_t kSwFollowsCommand = 1u << 12;

struct StatuswordPattern {
  std::uint16_t mask = 0;
  std::uint16_t value = 0;
  bool matches(std::uint16_t statusword) const { return (statusword & mask) == value; }
};

/// The mask/value pair that identifies `state` in a statusword.
StatuswordPattern statusword_pattern(PowerState state);

/// Master side: the state a statusword reports, or std::nullopt when the
/// bits match no state (a broken device). Pure, cycle-safe.
std::optional<PowerState> decode_statusword(std::uint16_t statusword);

/// Master side: the controlword to send in `state` to move one step toward
/// Operation enabled (Fault → fault reset 0x80, Fault reaction → 0x00 wait,
/// Not ready → 0x00 wait, Switch on disabled → 0x06, Ready → 0x07,
/// Switched on → 0x0F, Operation enabled → 0x0F, Quick stop active → 0x00
/// (disable voltage, then start over from Switch on disabled)). Pure.
/// After a fault reset (0x80) the master must send a controlword with bit 7
/// cleared before the next rising edge; 0x06 after Switch on disabled does.
std::uint16_t next_controlword_toward_enabled(PowerState state);

/// Quick stop option code (object 0x605A), reduced to what matters in CST:
/// in every case the torque is zero while Quick stop active.
enum class QuickStopOption : std::uint8_t {
  /// Codes 1..4: after the stop (one period at zero torque) go to Switch on
  /// disabled (transition 12).
  kStopThenDisable,
  /// Codes 5..8: stay in Quick stop active; enable operation (transition 16)
  /// resumes, disable voltage (transition 12) leaves.
  kStopAndStay,
};

/// Transition numbers are the standard's (0..16); kNoTransition when
/// nothing happened. A "switch on + enable operation" (0x0F) in Ready to
/// switch on takes 3 then 4 in one call: first = 3, second = 4.
inline constexpr int kNoTransition = -1;

/// What one apply()/step() call did.
struct TransitionResult {
  int first = kNoTransition;   ///< first transition taken, or kNoTransition
  int second = kNoTransition;  ///< a second automatic transition (3 → 4), or kNoTransition
  bool changed() const { return first != kNoTransition; }
};

/// The drive's PDS state machine. Not thread-safe; the owner serialises.
class PowerStateMachine {
 public:
  /// Starts in Not ready to switch on (transition 0 done).
  explicit PowerStateMachine(QuickStopOption quick_stop = QuickStopOption::kStopAndStay);

  PowerState state() const { return state_; }

  /// Transition 1: initialisation finished (the device calls this once after
  /// boot). Ignored in any other state than Not ready to switch on.
  TransitionResult finish_initialisation();

  /// Process a received controlword (called each time 0x6040 is written,
  /// also with an unchanged value). Handles the fault-reset rising edge of
  /// bit 7 (transition 15, only when no fault cause is present). Commands
  /// illegal in the current state are ignored. Cycle-safe, never throws.
  TransitionResult apply_controlword(std::uint16_t controlword);

  /// Transition 13: a fault occurred. From any state except Fault reaction
  /// active and Fault (there the fault is just recorded). `cause_persists`
  /// = true means the cause stays until clear_fault_cause() (e.g. a held
  /// encoder error); false means the cause is gone as soon as it is
  /// latched (an event like an over-current trip or a heartbeat timeout):
  /// a fault reset then leaves Fault.
  TransitionResult raise_fault(bool cause_persists = false);

  /// The persistent fault cause is gone (a fault reset may now leave Fault).
  void clear_fault_cause() { fault_cause_present_ = false; }
  bool fault_cause_present() const { return fault_cause_present_; }

  /// One communication period passed: completes the fault reaction
  /// (transition 14, the torque was zero during the period) and, with
  /// kStopThenDisable, the quick stop (transition 12). Cycle-safe.
  TransitionResult step();

  /// The statusword bits the state machine owns: state bits 0..3, 5, 6 and
  /// voltage enabled (4), plus remote (9). The drive ORs in 7, 10, 11, 12.
  std::uint16_t statusword_bits() const;

  /// True only in Operation enabled: the target torque may be applied.
  bool torque_allowed() const { return state_ == PowerState::kOperationEnabled; }

  QuickStopOption quick_stop_option() const { return quick_stop_; }
  void set_quick_stop_option(QuickStopOption option) { quick_stop_ = option; }

 private:
  PowerState state_ = PowerState::kNotReadyToSwitchOn;
  QuickStopOption quick_stop_;
  bool fault_cause_present_ = false;
  bool last_fault_reset_bit_ = false;
};

}  // namespace hil::cia402
