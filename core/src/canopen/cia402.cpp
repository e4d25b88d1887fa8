#include "plexus/canopen/cia402.h"

#include <string>

#include "text.h"

namespace plexus::canopen {

namespace {

using S = DriveState;
using C = DriveCommand;

constexpr std::uint16_t From(std::initializer_list<DriveState> states) {
  std::uint16_t bits = 0;
  for (DriveState state : states) bits |= DriveTransition::Bit(state);
  return bits;
}
constexpr std::uint8_t On(std::initializer_list<DriveCommand> commands) {
  std::uint8_t bits = 0;
  for (DriveCommand command : commands) bits |= DriveTransition::Bit(command);
  return bits;
}

// CiA 402-2 Table 29. Disable operation has Switch on's bits, so 5 takes either name.
constexpr std::array<DriveTransition, 17> kTransitions = {{
    {0, 0, S::kNotReadyToSwitchOn, 0, "power-on or reset"},
    {1, From({S::kNotReadyToSwitchOn}), S::kSwitchOnDisabled, 0,
     "initialisation and self-test done"},
    {2, From({S::kSwitchOnDisabled}), S::kReadyToSwitchOn, On({C::kShutdown}), "shutdown"},
    {3, From({S::kReadyToSwitchOn}), S::kSwitchedOn, On({C::kSwitchOn, C::kEnableOperation}),
     "switch on (switch on + enable operation continues with 4)"},
    {4, From({S::kSwitchedOn}), S::kOperationEnabled, On({C::kEnableOperation}),
     "enable operation"},
    {5, From({S::kOperationEnabled}), S::kSwitchedOn, On({C::kDisableOperation, C::kSwitchOn}),
     "disable operation"},
    {6, From({S::kSwitchedOn}), S::kReadyToSwitchOn, On({C::kShutdown}), "shutdown"},
    {7, From({S::kReadyToSwitchOn}), S::kSwitchOnDisabled, On({C::kQuickStop, C::kDisableVoltage}),
     "quick stop or disable voltage"},
    {8, From({S::kOperationEnabled}), S::kReadyToSwitchOn, On({C::kShutdown}),
     "shutdown (power stage off)"},
    {9, From({S::kOperationEnabled}), S::kSwitchOnDisabled, On({C::kDisableVoltage}),
     "disable voltage (power stage off, the motor is free)"},
    {10, From({S::kSwitchedOn}), S::kSwitchOnDisabled, On({C::kDisableVoltage, C::kQuickStop}),
     "disable voltage or quick stop"},
    {11, From({S::kOperationEnabled}), S::kQuickStopActive, On({C::kQuickStop}), "quick stop"},
    {12, From({S::kQuickStopActive}), S::kSwitchOnDisabled, On({C::kDisableVoltage}),
     "disable voltage, or the quick stop done with an option 0..4"},
    {13,
     From({S::kNotReadyToSwitchOn, S::kSwitchOnDisabled, S::kReadyToSwitchOn, S::kSwitchedOn,
           S::kOperationEnabled, S::kQuickStopActive}),
     S::kFaultReactionActive, 0, "a fault occurred"},
    {14, From({S::kFaultReactionActive}), S::kFault, 0, "the fault reaction is done"},
    {15, From({S::kFault}), S::kSwitchOnDisabled, On({C::kFaultReset}),
     "fault reset (rising edge of bit 7), once the fault's cause is gone"},
    {16, From({S::kQuickStopActive}), S::kOperationEnabled, On({C::kEnableOperation}),
     "enable operation, with a quick-stop option 5..8"},
}};

const DriveTransition& TransitionNumber(int number) { return kTransitions[number]; }

}  // namespace

std::string_view DriveStateName(DriveState state) {
  switch (state) {
    case S::kNotReadyToSwitchOn:
      return "Not ready to switch on";
    case S::kSwitchOnDisabled:
      return "Switch on disabled";
    case S::kReadyToSwitchOn:
      return "Ready to switch on";
    case S::kSwitchedOn:
      return "Switched on";
    case S::kOperationEnabled:
      return "Operation enabled";
    case S::kQuickStopActive:
      return "Quick stop active";
    case S::kFaultReactionActive:
      return "Fault reaction active";
    case S::kFault:
      return "Fault";
  }
  return "unknown";
}

std::optional<DriveState> DecodeStatusword(std::uint16_t statusword) {
  // CiA 402-2 Table 30: bits 0-3 and 6 (mask 0x4F), and bit 5 too (0x6F) where it matters.
  switch (statusword & 0x4F) {
    case 0x00:
      return S::kNotReadyToSwitchOn;
    case 0x40:
      return S::kSwitchOnDisabled;
    case 0x0F:
      return S::kFaultReactionActive;
    case 0x08:
      return S::kFault;
    default:
      break;
  }
  switch (statusword & 0x6F) {
    case 0x21:
      return S::kReadyToSwitchOn;
    case 0x23:
      return S::kSwitchedOn;
    case 0x27:
      return S::kOperationEnabled;
    case 0x07:
      return S::kQuickStopActive;
    default:
      return std::nullopt;
  }
}

std::uint16_t StatuswordBits(DriveState state) {
  switch (state) {
    case S::kNotReadyToSwitchOn:
      return 0x0000;
    case S::kSwitchOnDisabled:
      return 0x0040;
    case S::kReadyToSwitchOn:
      return 0x0021;
    case S::kSwitchedOn:
      return 0x0023;
    case S::kOperationEnabled:
      return 0x0027;
    case S::kQuickStopActive:
      return 0x0007;
    case S::kFaultReactionActive:
      return 0x000F;
    case S::kFault:
      return 0x0008;
  }
  return 0;
}

std::string_view DriveCommandName(DriveCommand command) {
  switch (command) {
    case C::kShutdown:
      return "shutdown";
    case C::kSwitchOn:
      return "switch on";
    case C::kDisableVoltage:
      return "disable voltage";
    case C::kQuickStop:
      return "quick stop";
    case C::kDisableOperation:
      return "disable operation";
    case C::kEnableOperation:
      return "enable operation";
    case C::kFaultReset:
      return "fault reset";
  }
  return "unknown";
}

std::optional<DriveCommand> DecodeControlword(std::uint16_t controlword, std::uint16_t previous) {
  constexpr std::uint16_t kFaultResetBit = 0x0080;
  if (controlword & kFaultResetBit) {
    if (previous & kFaultResetBit) return std::nullopt;  // held, not an edge
    return C::kFaultReset;
  }
  // CiA 402-2 Table 28, most dominant first: bit 1 (enable voltage), bit 2 (quick stop, low
  // active), bit 0 (switch on), bit 3 (enable operation).
  if ((controlword & 0x0002) == 0) return C::kDisableVoltage;
  if ((controlword & 0x0004) == 0) return C::kQuickStop;
  if ((controlword & 0x0001) == 0) return C::kShutdown;
  if ((controlword & 0x0008) == 0) return C::kSwitchOn;
  return C::kEnableOperation;
}

std::uint16_t Controlword(DriveCommand command, std::uint16_t previous) {
  std::uint16_t bits = 0;
  switch (command) {
    case C::kShutdown:
      bits = 0x0006;
      break;
    case C::kSwitchOn:
    case C::kDisableOperation:
      bits = 0x0007;
      break;
    case C::kDisableVoltage:
      bits = 0x0000;
      break;
    case C::kQuickStop:
      bits = 0x0002;
      break;
    case C::kEnableOperation:
      bits = 0x000F;
      break;
    case C::kFaultReset:
      bits = 0x0080;
      break;
  }
  return static_cast<std::uint16_t>((previous & ~0x008F) | bits);
}

std::string_view QuickStopOptionText(QuickStopOption option) {
  switch (option) {
    case QuickStopOption::kDisableDrive:
      return "disable drive function (the motor coasts)";
    case QuickStopOption::kSlowDownRampThenDisable:
      return "slow down on the slow-down ramp, then Switch on disabled";
    case QuickStopOption::kQuickStopRampThenDisable:
      return "slow down on the quick-stop ramp, then Switch on disabled";
    case QuickStopOption::kCurrentLimitThenDisable:
      return "slow down on the current limit, then Switch on disabled";
    case QuickStopOption::kVoltageLimitThenDisable:
      return "slow down on the voltage limit, then Switch on disabled";
    case QuickStopOption::kSlowDownRampAndHold:
      return "slow down on the slow-down ramp, stay in Quick stop active";
    case QuickStopOption::kQuickStopRampAndHold:
      return "slow down on the quick-stop ramp, stay in Quick stop active";
    case QuickStopOption::kCurrentLimitAndHold:
      return "slow down on the current limit, stay in Quick stop active";
    case QuickStopOption::kVoltageLimitAndHold:
      return "slow down on the voltage limit, stay in Quick stop active";
  }
  return "manufacturer-specific or reserved";
}

std::string_view OperationModeName(OperationMode mode) {
  switch (mode) {
    case OperationMode::kProfilePosition:
      return "profile position (1)";
    case OperationMode::kProfileVelocity:
      return "profile velocity (3)";
    case OperationMode::kProfileTorque:
      return "profile torque (4)";
    case OperationMode::kHoming:
      return "homing (6)";
    case OperationMode::kInterpolatedPosition:
      return "interpolated position (7)";
    case OperationMode::kCyclicSynchronousPosition:
      return "cyclic synchronous position (8)";
    case OperationMode::kCyclicSynchronousVelocity:
      return "cyclic synchronous velocity (9)";
    case OperationMode::kCyclicSynchronousTorque:
      return "cyclic synchronous torque (10)";
  }
  return "manufacturer-specific or reserved";
}

const std::array<DriveTransition, 17>& DriveTransitions() { return kTransitions; }

std::optional<DriveTransition> CommandedTransition(DriveState from, DriveCommand command,
                                                   QuickStopOption option) {
  for (const DriveTransition& transition : kTransitions) {
    if (!transition.From(from) || !transition.On(command)) continue;
    if (transition.number == 16 && !QuickStopHolds(option)) continue;
    return transition;
  }
  return std::nullopt;
}

std::optional<DriveCommand> NextCommand(DriveState current, DriveState target,
                                        QuickStopOption option) {
  if (current == target) return std::nullopt;
  // Breadth first over the commanded transitions: the first command of a shortest path.
  std::array<std::optional<DriveCommand>, kDriveStateCount> first{};
  std::array<bool, kDriveStateCount> seen{};
  std::array<DriveState, kDriveStateCount> queue{};
  std::size_t head = 0;
  std::size_t tail = 0;
  queue[tail++] = current;
  seen[static_cast<std::size_t>(current)] = true;
  while (head < tail) {
    const DriveState state = queue[head++];
    for (std::size_t c = 0; c < kDriveCommandCount; ++c) {
      const auto command = static_cast<DriveCommand>(c);
      const std::optional<DriveTransition> transition = CommandedTransition(state, command, option);
      if (!transition || seen[static_cast<std::size_t>(transition->to)]) continue;
      // Never by way of Operation enabled: there the drive follows its target, so a path through
      // it (Quick stop active to Switched on by 16 then 5) would move the motor unasked.
      if (transition->to == S::kOperationEnabled && target != S::kOperationEnabled) continue;
      const auto to = static_cast<std::size_t>(transition->to);
      seen[to] = true;
      first[to] = state == current ? command : first[static_cast<std::size_t>(state)];
      if (transition->to == target) return first[to];
      queue[tail++] = transition->to;
    }
  }
  return std::nullopt;
}

std::optional<std::uint16_t> NextControlword(DriveState current, DriveState target,
                                             std::uint16_t previous, QuickStopOption option) {
  const std::optional<DriveCommand> command = NextCommand(current, target, option);
  if (!command) return std::nullopt;
  if (*command == C::kFaultReset && (previous & 0x0080)) {
    return static_cast<std::uint16_t>(previous & ~0x0080);
  }
  return Controlword(*command, previous);
}

Status CheckTransition(NodeId node, DriveState from, DriveCommand command,
                       std::uint16_t controlword, DriveState observed, QuickStopOption option,
                       bool* pending) {
  *pending = false;
  const std::string sent = std::string(DriveCommandName(command)) + " (controlword " +
                           internal::Hex(controlword, 4) + ") in " +
                           std::string(DriveStateName(from));
  const std::string who = "node " + std::to_string(node) + ": ";
  if (observed == from) {
    *pending = true;  // not acted yet, or (a fault reset) the cause is still there
    return Status::Ok();
  }
  if (observed == S::kFaultReactionActive || observed == S::kFault) {
    return Status::FailedPrecondition(who + "faulted (" + std::string(DriveStateName(observed)) +
                                      ") after " + sent);
  }
  const std::optional<DriveTransition> expected = CommandedTransition(from, command, option);
  if (!expected) {
    return Status::FailedPrecondition(who + sent + " is no transition of CiA 402");
  }
  const bool also_enabled =
      expected->number == 3 && command == C::kEnableOperation && observed == S::kOperationEnabled;
  const bool stopped_through =
      expected->number == 11 && !QuickStopHolds(option) && observed == S::kSwitchOnDisabled;
  if (observed == expected->to || also_enabled || stopped_through) return Status::Ok();
  return Status::FailedPrecondition(
      who + "after " + sent + ", expected " + std::string(DriveStateName(expected->to)) +
      " (transition " + std::to_string(expected->number) + "), but the statusword says " +
      std::string(DriveStateName(observed)));
}

void DriveStateMachine::Take(const DriveTransition& transition) {
  state_ = transition.to;
  last_transition_ = transition.number;
}

void DriveStateMachine::PowerOn() {
  Take(TransitionNumber(0));
  previous_controlword_ = 0;
}

void DriveStateMachine::InitialisationDone() {
  if (state_ == S::kNotReadyToSwitchOn) Take(TransitionNumber(1));
}

std::array<int, 2> DriveStateMachine::ApplyControlword(std::uint16_t controlword, int* count) {
  std::array<int, 2> taken{};
  *count = 0;
  const std::optional<DriveCommand> command = DecodeControlword(controlword, previous_controlword_);
  previous_controlword_ = controlword;
  if (!command) return taken;
  const std::optional<DriveTransition> transition = CommandedTransition(state_, *command, option_);
  if (!transition || (transition->number == 15 && fault_cause_)) return taken;
  Take(*transition);
  taken[(*count)++] = transition->number;
  if (transition->number == 3 && *command == C::kEnableOperation) {
    Take(TransitionNumber(4));
    taken[(*count)++] = 4;
  }
  return taken;
}

void DriveStateMachine::RaiseFault() {
  fault_cause_ = true;
  if (TransitionNumber(13).From(state_)) Take(TransitionNumber(13));
}

void DriveStateMachine::FaultReactionDone() {
  if (state_ == S::kFaultReactionActive) Take(TransitionNumber(14));
}

void DriveStateMachine::QuickStopDone() {
  if (state_ == S::kQuickStopActive && !QuickStopHolds(option_)) Take(TransitionNumber(12));
}

}  // namespace plexus::canopen
