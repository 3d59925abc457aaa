// CiA 402 power state machine: every legal transition, every other command
// ignored, statusword patterns, fault reaction and fault reset.
#include "drivers/cia402/power_state_machine.hpp"

#include <gtest/gtest.h>

#include <array>
#include <vector>

namespace hil::cia402 {
namespace {

constexpr std::array<PowerState, 8> kAllStates = {
    PowerState::kNotReadyToSwitchOn, PowerState::kSwitchOnDisabled,
    PowerState::kReadyToSwitchOn,    PowerState::kSwitchedOn,
    PowerState::kOperationEnabled,   PowerState::kQuickStopActive,
    PowerState::kFaultReactionActive, PowerState::kFault};

// Bring a fresh machine into `target` along a legal path.
PowerStateMachine machine_in(PowerState target,
                             QuickStopOption option = QuickStopOption::kStopAndStay) {
  PowerStateMachine m(option);
  if (target == PowerState::kNotReadyToSwitchOn) return m;
  m.finish_initialisation();
  switch (target) {
    case PowerState::kSwitchOnDisabled:
      break;
    case PowerState::kReadyToSwitchOn:
      m.apply_controlword(0x06);
      break;
    case PowerState::kSwitchedOn:
      m.apply_controlword(0x06);
      m.apply_controlword(0x07);
      break;
    case PowerState::kOperationEnabled:
      m.apply_controlword(0x06);
      m.apply_controlword(0x07);
      m.apply_controlword(0x0F);
      break;
    case PowerState::kQuickStopActive:
      m.apply_controlword(0x06);
      m.apply_controlword(0x07);
      m.apply_controlword(0x0F);
      m.apply_controlword(0x02);
      break;
    case PowerState::kFaultReactionActive:
      m.raise_fault();
      break;
    case PowerState::kFault:
      m.raise_fault();
      m.step();
      break;
    default:
      break;
  }
  EXPECT_EQ(m.state(), target) << "test set-up failed to reach " << to_string(target);
  return m;
}

// The legal controlword transitions as the standard's table lists them,
// written out per bit: (bit7, bit3, bit2, bit1, bit0), x = don't care.
struct Legal {
  PowerState from;
  const char* bits;  // "b7 b3 b2 b1 b0", each '0', '1' or 'x'
  PowerState to;
  int transition;
};

bool matches_bits(std::uint16_t cw, const char* bits) {
  const int positions[5] = {7, 3, 2, 1, 0};
  for (int i = 0; i < 5; ++i) {
    const char c = bits[i];
    if (c == 'x') continue;
    const bool bit = (cw >> positions[i]) & 1u;
    if (bit != (c == '1')) return false;
  }
  return true;
}

const std::vector<Legal>& legal_table() {
  static const std::vector<Legal> table = {
      {PowerState::kSwitchOnDisabled, "0x110", PowerState::kReadyToSwitchOn, 2},
      {PowerState::kReadyToSwitchOn, "00111", PowerState::kSwitchedOn, 3},
      {PowerState::kReadyToSwitchOn, "01111", PowerState::kOperationEnabled, 3},
      {PowerState::kSwitchedOn, "01111", PowerState::kOperationEnabled, 4},
      {PowerState::kOperationEnabled, "00111", PowerState::kSwitchedOn, 5},
      {PowerState::kSwitchedOn, "0x110", PowerState::kReadyToSwitchOn, 6},
      {PowerState::kReadyToSwitchOn, "0xx0x", PowerState::kSwitchOnDisabled, 7},
      {PowerState::kReadyToSwitchOn, "0x01x", PowerState::kSwitchOnDisabled, 7},
      {PowerState::kOperationEnabled, "0x110", PowerState::kReadyToSwitchOn, 8},
      {PowerState::kOperationEnabled, "0xx0x", PowerState::kSwitchOnDisabled, 9},
      {PowerState::kSwitchedOn, "0xx0x", PowerState::kSwitchOnDisabled, 10},
      {PowerState::kSwitchedOn, "0x01x", PowerState::kSwitchOnDisabled, 10},
      {PowerState::kOperationEnabled, "0x01x", PowerState::kQuickStopActive, 11},
      {PowerState::kQuickStopActive, "0xx0x", PowerState::kSwitchOnDisabled, 12},
      {PowerState::kQuickStopActive, "01111", PowerState::kOperationEnabled, 16},
  };
  return table;
}

TEST(PowerStateMachine, StartsNotReadyAndInitialisesToSwitchOnDisabled) {
  PowerStateMachine m;
  EXPECT_EQ(m.state(), PowerState::kNotReadyToSwitchOn);
  const auto r = m.finish_initialisation();
  EXPECT_EQ(r.first, 1);
  EXPECT_EQ(m.state(), PowerState::kSwitchOnDisabled);
  EXPECT_FALSE(m.finish_initialisation().changed());
}

TEST(PowerStateMachine, EveryLegalControlwordTransitionReachesItsTarget) {
  for (const Legal& l : legal_table()) {
    for (unsigned cw = 0; cw < 0x100; ++cw) {
      if (!matches_bits(static_cast<std::uint16_t>(cw), l.bits)) continue;
      PowerStateMachine m = machine_in(l.from);
      const auto r = m.apply_controlword(static_cast<std::uint16_t>(cw));
      EXPECT_EQ(m.state(), l.to) << to_string(l.from) << " + cw 0x" << std::hex << cw;
      EXPECT_EQ(r.first, l.transition) << to_string(l.from) << " + cw 0x" << std::hex << cw;
    }
  }
}

TEST(PowerStateMachine, SwitchOnPlusEnableFromReadyTakesTransitionsThreeThenFour) {
  PowerStateMachine m = machine_in(PowerState::kReadyToSwitchOn);
  const auto r = m.apply_controlword(0x0F);
  EXPECT_EQ(r.first, 3);
  EXPECT_EQ(r.second, 4);
  EXPECT_EQ(m.state(), PowerState::kOperationEnabled);
}

TEST(PowerStateMachine, EveryControlwordWithoutALegalTransitionIsIgnored) {
  // Exhaustive over the low byte (the command bits) for each state; the
  // expected state is "unchanged" unless the legal table says otherwise.
  int ignored = 0;
  for (PowerState from : kAllStates) {
    for (unsigned cw = 0; cw < 0x100; ++cw) {
      // Fault reset edges are tested separately; skip them in Fault.
      if (from == PowerState::kFault && (cw & 0x80)) continue;
      PowerState expected = from;
      for (const Legal& l : legal_table()) {
        if (l.from == from && matches_bits(static_cast<std::uint16_t>(cw), l.bits)) {
          expected = l.to;
        }
      }
      PowerStateMachine m = machine_in(from);
      m.apply_controlword(static_cast<std::uint16_t>(cw));
      EXPECT_EQ(m.state(), expected)
          << to_string(from) << " + cw 0x" << std::hex << cw << " gave " << to_string(m.state());
      if (expected == from) ++ignored;
    }
  }
  EXPECT_GT(ignored, 1000);  // sanity: most (state, command) pairs are illegal
}

TEST(PowerStateMachine, IllegalJumpsLikeEnableFromSwitchOnDisabledAreIgnored) {
  PowerStateMachine m = machine_in(PowerState::kSwitchOnDisabled);
  EXPECT_FALSE(m.apply_controlword(0x0F).changed());
  EXPECT_FALSE(m.apply_controlword(0x07).changed());
  EXPECT_EQ(m.state(), PowerState::kSwitchOnDisabled);
  EXPECT_FALSE(m.torque_allowed());
}

TEST(PowerStateMachine, QuickStopWithStayOptionNeedsDisableVoltageToLeave) {
  PowerStateMachine m = machine_in(PowerState::kQuickStopActive, QuickStopOption::kStopAndStay);
  EXPECT_FALSE(m.step().changed());
  EXPECT_EQ(m.state(), PowerState::kQuickStopActive);
  EXPECT_FALSE(m.torque_allowed());
  EXPECT_FALSE(m.apply_controlword(0x06).changed());  // shutdown is not legal here
  EXPECT_EQ(m.apply_controlword(0x00).first, 12);
  EXPECT_EQ(m.state(), PowerState::kSwitchOnDisabled);
}

TEST(PowerStateMachine, QuickStopWithDisableOptionCompletesAfterOnePeriod) {
  PowerStateMachine m =
      machine_in(PowerState::kQuickStopActive, QuickStopOption::kStopThenDisable);
  EXPECT_FALSE(m.apply_controlword(0x0F).changed());  // transition 16 not allowed
  EXPECT_EQ(m.state(), PowerState::kQuickStopActive);
  EXPECT_EQ(m.step().first, 12);
  EXPECT_EQ(m.state(), PowerState::kSwitchOnDisabled);
}

TEST(PowerStateMachine, FaultFromEveryStateGoesThroughFaultReactionToFault) {
  for (PowerState from : kAllStates) {
    if (from == PowerState::kFault || from == PowerState::kFaultReactionActive) continue;
    PowerStateMachine m = machine_in(from);
    EXPECT_EQ(m.raise_fault().first, 13) << to_string(from);
    EXPECT_EQ(m.state(), PowerState::kFaultReactionActive);
    EXPECT_FALSE(m.torque_allowed());
    // Controlwords do nothing during the reaction.
    EXPECT_FALSE(m.apply_controlword(0x0F).changed());
    EXPECT_FALSE(m.apply_controlword(0x80).changed());
    EXPECT_EQ(m.step().first, 14);
    EXPECT_EQ(m.state(), PowerState::kFault);
  }
}

TEST(PowerStateMachine, FaultResetActsOnlyOnTheRisingEdgeOfBitSeven) {
  PowerStateMachine m = machine_in(PowerState::kFault);
  m.apply_controlword(0x00);
  // Bit 7 already high when we enter Fault does not count: raise with bit 7 set.
  PowerStateMachine held = machine_in(PowerState::kSwitchOnDisabled);
  held.apply_controlword(0x80);
  held.raise_fault();
  held.step();
  EXPECT_FALSE(held.apply_controlword(0x80).changed()) << "bit 7 held high is not an edge";
  EXPECT_EQ(held.state(), PowerState::kFault);
  EXPECT_FALSE(held.apply_controlword(0x00).changed());
  EXPECT_EQ(held.apply_controlword(0x80).first, 15);
  EXPECT_EQ(held.state(), PowerState::kSwitchOnDisabled);

  EXPECT_EQ(m.apply_controlword(0x80).first, 15);
  EXPECT_EQ(m.state(), PowerState::kSwitchOnDisabled);
  // While bit 7 stays set no command is decoded.
  EXPECT_FALSE(m.apply_controlword(0x86).changed());
  EXPECT_EQ(m.apply_controlword(0x06).first, 2);
}

TEST(PowerStateMachine, FaultResetStaysInFaultWhileTheCauseIsPresent) {
  PowerStateMachine m = machine_in(PowerState::kOperationEnabled);
  m.raise_fault(/*cause_persists=*/true);
  m.step();
  EXPECT_TRUE(m.fault_cause_present());
  m.apply_controlword(0x00);
  EXPECT_FALSE(m.apply_controlword(0x80).changed());
  EXPECT_EQ(m.state(), PowerState::kFault);
  m.clear_fault_cause();
  m.apply_controlword(0x00);
  EXPECT_EQ(m.apply_controlword(0x80).first, 15);
  EXPECT_EQ(m.state(), PowerState::kSwitchOnDisabled);
}

TEST(PowerStateMachine, FaultResetInOtherStatesDoesNothing) {
  for (PowerState from : {PowerState::kSwitchOnDisabled, PowerState::kReadyToSwitchOn,
                          PowerState::kSwitchedOn, PowerState::kOperationEnabled}) {
    PowerStateMachine m = machine_in(from);
    EXPECT_FALSE(m.apply_controlword(0x80).changed()) << to_string(from);
    EXPECT_EQ(m.state(), from);
  }
}

// Statusword patterns as in the standard, written as literal numbers.
TEST(Statusword, EachStateProducesItsStandardPatternAndDecodesBack) {
  struct Row {
    PowerState s;
    std::uint16_t mask, value;
  };
  const Row rows[] = {
      {PowerState::kNotReadyToSwitchOn, 0x4F, 0x00}, {PowerState::kSwitchOnDisabled, 0x4F, 0x40},
      {PowerState::kReadyToSwitchOn, 0x6F, 0x21},    {PowerState::kSwitchedOn, 0x6F, 0x23},
      {PowerState::kOperationEnabled, 0x6F, 0x27},   {PowerState::kQuickStopActive, 0x6F, 0x07},
      {PowerState::kFaultReactionActive, 0x4F, 0x0F}, {PowerState::kFault, 0x4F, 0x08}};
  for (const Row& r : rows) {
    const PowerStateMachine m = machine_in(r.s);
    const std::uint16_t sw = m.statusword_bits();
    EXPECT_EQ(sw & r.mask, r.value) << to_string(r.s) << " sw=0x" << std::hex << sw;
    EXPECT_EQ(decode_statusword(sw), r.s) << to_string(r.s);
    EXPECT_TRUE(sw & (1u << 9)) << "remote bit";
  }
}

TEST(Statusword, VoltageAndQuickStopBitsFollowTheState) {
  EXPECT_FALSE(machine_in(PowerState::kSwitchOnDisabled).statusword_bits() & 0x10);
  EXPECT_TRUE(machine_in(PowerState::kReadyToSwitchOn).statusword_bits() & 0x10);
  EXPECT_TRUE(machine_in(PowerState::kOperationEnabled).statusword_bits() & 0x10);
  EXPECT_TRUE(machine_in(PowerState::kOperationEnabled).statusword_bits() & 0x20);
  EXPECT_FALSE(machine_in(PowerState::kQuickStopActive).statusword_bits() & 0x20);
}

TEST(Statusword, TypicalDriveValuesDecode) {
  EXPECT_EQ(decode_statusword(0x0250), PowerState::kSwitchOnDisabled);
  EXPECT_EQ(decode_statusword(0x0231), PowerState::kReadyToSwitchOn);
  EXPECT_EQ(decode_statusword(0x0233), PowerState::kSwitchedOn);
  EXPECT_EQ(decode_statusword(0x0237), PowerState::kOperationEnabled);
  EXPECT_EQ(decode_statusword(0x0217), PowerState::kQuickStopActive);
  EXPECT_EQ(decode_statusword(0x0218), PowerState::kFault);
  EXPECT_EQ(decode_statusword(0x021F), PowerState::kFaultReactionActive);
  // 0x01 (ready bit without the state's other bits) matches no pattern.
  EXPECT_EQ(decode_statusword(0x0001), std::nullopt);
}

TEST(MasterHelper, NextControlwordWalksEveryStateToOperationEnabled) {
  for (PowerState from : kAllStates) {
    PowerStateMachine m = machine_in(from);
    for (int i = 0; i < 8 && m.state() != PowerState::kOperationEnabled; ++i) {
      const auto s = decode_statusword(m.statusword_bits());
      ASSERT_TRUE(s.has_value());
      m.apply_controlword(next_controlword_toward_enabled(*s));
      m.step();  // a period passes (completes a fault reaction)
      m.finish_initialisation();  // Not ready finishes by itself
    }
    EXPECT_EQ(m.state(), PowerState::kOperationEnabled) << "from " << to_string(from);
  }
}

TEST(ControlwordDecode, CanonicalCommandsDecode) {
  EXPECT_EQ(decode_controlword(0x06), Command::kShutdown);
  EXPECT_EQ(decode_controlword(0x0E), Command::kShutdown);
  EXPECT_EQ(decode_controlword(0x07), Command::kSwitchOn);
  EXPECT_EQ(decode_controlword(0x0F), Command::kSwitchOnEnableOperation);
  EXPECT_EQ(decode_controlword(0x00), Command::kDisableVoltage);
  EXPECT_EQ(decode_controlword(0x0D), Command::kDisableVoltage);
  EXPECT_EQ(decode_controlword(0x02), Command::kQuickStop);
  EXPECT_EQ(decode_controlword(0x0B), Command::kQuickStop);
  EXPECT_EQ(decode_controlword(0x8F), Command::kNone);
  EXPECT_EQ(decode_controlword(0x010F), Command::kSwitchOnEnableOperation) << "halt bit ignored";
}

}  // namespace
}  // namespace hil::cia402
