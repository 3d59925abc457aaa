#include "drivers/cia402/power_state_machine.hpp"

namespace hil::cia402 {

const char* to_string(PowerState state) {
  switch (state) {
    case PowerState::kNotReadyToSwitchOn: return "Not ready to switch on";
    case PowerState::kSwitchOnDisabled: return "Switch on disabled";
    case PowerState::kReadyToSwitchOn: return "Ready to switch on";
    case PowerState::kSwitchedOn: return "Switched on";
    case PowerState::kOperationEnabled: return "Operation enabled";
    case PowerState::kQuickStopActive: return "Quick stop active";
    case PowerState::kFaultReactionActive: return "Fault reaction active";
    case PowerState::kFault: return "Fault";
  }
  return "unknown state";
}

const char* to_string(Command command) {
  switch (command) {
    case Command::kShutdown: return "shutdown";
    case Command::kSwitchOn: return "switch on / disable operation";
    case Command::kSwitchOnEnableOperation: return "enable operation";
    case Command::kDisableVoltage: return "disable voltage";
    case Command::kQuickStop: return "quick stop";
    case Command::kNone: return "none (fault reset bit set)";
  }
  return "unknown command";
}

Command decode_controlword(std::uint16_t cw) {
  // Every command pattern has bit 7 = 0 in its mask.
  if (cw & kCwFaultReset) return Command::kNone;
  if ((cw & 0x82) == 0x00) return Command::kDisableVoltage;
  if ((cw & 0x86) == 0x02) return Command::kQuickStop;
  if ((cw & 0x87) == 0x06) return Command::kShutdown;
  if ((cw & 0x8F) == 0x07) return Command::kSwitchOn;
  return Command::kSwitchOnEnableOperation;  // (cw & 0x8F) == 0x0F, the only pattern left
}

StatuswordPattern statusword_pattern(PowerState state) {
  switch (state) {
    case PowerState::kNotReadyToSwitchOn: return {0x4F, 0x00};
    case PowerState::kSwitchOnDisabled: return {0x4F, 0x40};
    case PowerState::kReadyToSwitchOn: return {0x6F, 0x21};
    case PowerState::kSwitchedOn: return {0x6F, 0x23};
    case PowerState::kOperationEnabled: return {0x6F, 0x27};
    case PowerState::kQuickStopActive: return {0x6F, 0x07};
    case PowerState::kFaultReactionActive: return {0x4F, 0x0F};
    case PowerState::kFault: return {0x4F, 0x08};
  }
  return {0xFFFF, 0xFFFF};
}

std::optional<PowerState> decode_statusword(std::uint16_t sw) {
  for (PowerState s : {PowerState::kNotReadyToSwitchOn, PowerState::kSwitchOnDisabled,
                       PowerState::kReadyToSwitchOn, PowerState::kSwitchedOn,
                       PowerState::kOperationEnabled, PowerState::kQuickStopActive,
                       PowerState::kFaultReactionActive, PowerState::kFault}) {
    if (statusword_pattern(s).matches(sw)) return s;
  }
  return std::nullopt;
}

std::uint16_t next_controlword_toward_enabled(PowerState state) {
  switch (state) {
    case PowerState::kNotReadyToSwitchOn: return kCmdDisableVoltage;
    case PowerState::kSwitchOnDisabled: return kCmdShutdown;
    case PowerState::kReadyToSwitchOn: return kCmdSwitchOn;
    case PowerState::kSwitchedOn: return kCmdEnableOperation;
    case PowerState::kOperationEnabled: return kCmdEnableOperation;
    case PowerState::kQuickStopActive: return kCmdDisableVoltage;
    case PowerState::kFaultReactionActive: return kCmdDisableVoltage;
    case PowerState::kFault: return kCmdFaultReset;
  }
  return kCmdDisableVoltage;
}

PowerStateMachine::PowerStateMachine(QuickStopOption quick_stop) : quick_stop_(quick_stop) {}

TransitionResult PowerStateMachine::finish_initialisation() {
  if (state_ != PowerState::kNotReadyToSwitchOn) return {};
  state_ = PowerState::kSwitchOnDisabled;
  return {1};
}

TransitionResult PowerStateMachine::apply_controlword(std::uint16_t cw) {
  const bool reset_bit = (cw & kCwFaultReset) != 0;
  const bool rising_edge = reset_bit && !last_fault_reset_bit_;
  last_fault_reset_bit_ = reset_bit;

  if (state_ == PowerState::kFault) {
    if (rising_edge && !fault_cause_present_) {
      state_ = PowerState::kSwitchOnDisabled;
      return {15};
    }
    return {};
  }

  const Command cmd = decode_controlword(cw);
  switch (state_) {
    case PowerState::kNotReadyToSwitchOn:
    case PowerState::kFaultReactionActive:
    case PowerState::kFault:
      return {};  // automatic transitions only
    case PowerState::kSwitchOnDisabled:
      if (cmd == Command::kShutdown) {
        state_ = PowerState::kReadyToSwitchOn;
        return {2};
      }
      return {};
    case PowerState::kReadyToSwitchOn:
      if (cmd == Command::kSwitchOn) {
        state_ = PowerState::kSwitchedOn;
        return {3};
      }
      if (cmd == Command::kSwitchOnEnableOperation) {
        state_ = PowerState::kOperationEnabled;
        return {3, 4};
      }
      if (cmd == Command::kDisableVoltage || cmd == Command::kQuickStop) {
        state_ = PowerState::kSwitchOnDisabled;
        return {7};
      }
      return {};
    case PowerState::kSwitchedOn:
      if (cmd == Command::kSwitchOnEnableOperation) {
        state_ = PowerState::kOperationEnabled;
        return {4};
      }
      if (cmd == Command::kShutdown) {
        state_ = PowerState::kReadyToSwitchOn;
        return {6};
      }
      if (cmd == Command::kDisableVoltage || cmd == Command::kQuickStop) {
        state_ = PowerState::kSwitchOnDisabled;
        return {10};
      }
      return {};
    case PowerState::kOperationEnabled:
      if (cmd == Command::kSwitchOn) {  // disable operation
        state_ = PowerState::kSwitchedOn;
        return {5};
      }
      if (cmd == Command::kShutdown) {
        state_ = PowerState::kReadyToSwitchOn;
        return {8};
      }
      if (cmd == Command::kDisableVoltage) {
        state_ = PowerState::kSwitchOnDisabled;
        return {9};
      }
      if (cmd == Command::kQuickStop) {
        state_ = PowerState::kQuickStopActive;
        return {11};
      }
      return {};
    case PowerState::kQuickStopActive:
      if (cmd == Command::kDisableVoltage) {
        state_ = PowerState::kSwitchOnDisabled;
        return {12};
      }
      if (cmd == Command::kSwitchOnEnableOperation &&
          quick_stop_ == QuickStopOption::kStopAndStay) {
        state_ = PowerState::kOperationEnabled;
        return {16};
      }
      return {};
  }
  return {};
}

TransitionResult PowerStateMachine::raise_fault(bool cause_persists) {
  if (cause_persists) fault_cause_present_ = true;
  if (state_ == PowerState::kFaultReactionActive || state_ == PowerState::kFault) return {};
  state_ = PowerState::kFaultReactionActive;
  return {13};
}

TransitionResult PowerStateMachine::step() {
  if (state_ == PowerState::kFaultReactionActive) {
    state_ = PowerState::kFault;
    return {14};
  }
  if (state_ == PowerState::kQuickStopActive &&
      quick_stop_ == QuickStopOption::kStopThenDisable) {
    state_ = PowerState::kSwitchOnDisabled;
    return {12};
  }
  return {};
}

std::uint16_t PowerStateMachine::statusword_bits() const {
  std::uint16_t sw = statusword_pattern(state_).value | kSwRemote;
  // Bit 5 (quick stop, 1 = not active) is part of the pattern for the 0x6F
  // states; elsewhere report "not active".
  if (statusword_pattern(state_).mask == 0x4F) sw |= kSwQuickStop;
  switch (state_) {
    case PowerState::kReadyToSwitchOn:
    case PowerState::kSwitchedOn:
    case PowerState::kOperationEnabled:
    case PowerState::kQuickStopActive:
    case PowerState::kFaultReactionActive:
      sw |= kSwVoltageEnabled;
      break;
    default:
      break;
  }
  return sw;
}

}  // namespace hil::cia402
