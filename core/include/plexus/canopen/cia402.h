// File: plexus/canopen/cia402.h
//
// The CiA 402 drive profile's state machine (CiA 402-2, 6.2 "Device control"): the statusword
// (0x6041) decoded into the eight states with the profile's masks, the controlword (0x6040)
// commands, and the transition table (transitions 0-16) as data. Both sides use the one table:
// the master asks what to send next to reach a target state and checks each transition it
// observes; a simulated drive runs DriveStateMachine. Also the modes of operation (0x6060) and
// the quick-stop option codes (0x605A), with the one that holds a spring-loaded neck in place.
//
// Example (a master bringing a drive to Operation enabled, one step per statusword):
//   DriveState state = *DecodeStatusword(statusword);
//   std::optional<std::uint16_t> controlword =
//       NextControlword(state, DriveState::kOperationEnabled, previous_controlword, option);
//   if (controlword) send RPDO with *controlword;  // nullopt: wait (automatic or reached)
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string_view>

#include "plexus/canopen/cob_id.h"
#include "plexus/status.h"

namespace plexus::canopen {

inline constexpr std::uint16_t kControlwordIndex = 0x6040;
inline constexpr std::uint16_t kStatuswordIndex = 0x6041;
inline constexpr std::uint16_t kQuickStopOptionIndex = 0x605A;
inline constexpr std::uint16_t kModesOfOperationIndex = 0x6060;
inline constexpr std::uint16_t kModesOfOperationDisplayIndex = 0x6061;

enum class DriveState : std::uint8_t {
  kNotReadyToSwitchOn,
  kSwitchOnDisabled,
  kReadyToSwitchOn,
  kSwitchedOn,
  kOperationEnabled,
  kQuickStopActive,
  kFaultReactionActive,
  kFault,
};
inline constexpr std::size_t kDriveStateCount = 8;

std::string_view DriveStateName(DriveState state);  // "Operation enabled", ...

// The state the statusword's bits 0-3, 5, 6 name (CiA 402-2 Table 30), or nullopt for a pattern
// no state has.
std::optional<DriveState> DecodeStatusword(std::uint16_t statusword);
// The state bits a drive reports in `state` (the other bits are the caller's: voltage enabled,
// remote, target reached, ...).
std::uint16_t StatuswordBits(DriveState state);

// Bits of the statusword beyond the state.
namespace statusword {
inline constexpr std::uint16_t kVoltageEnabled = 0x0010;
inline constexpr std::uint16_t kWarning = 0x0080;
inline constexpr std::uint16_t kRemote = 0x0200;
inline constexpr std::uint16_t kTargetReached = 0x0400;
inline constexpr std::uint16_t kInternalLimitActive = 0x0800;
inline constexpr std::uint16_t kFollowingError = 0x2000;  // PP, CSP
}  // namespace statusword

// The device control commands (CiA 402-2 Table 28).
enum class DriveCommand : std::uint8_t {
  kShutdown,
  kSwitchOn,
  kDisableVoltage,
  kQuickStop,
  kDisableOperation,  // the same bits as kSwitchOn; the state tells them apart
  kEnableOperation,
  kFaultReset,  // bit 7 rising edge
};
inline constexpr std::size_t kDriveCommandCount = 7;

std::string_view DriveCommandName(DriveCommand command);  // "shutdown", ...

// The command bits 0-3 and 7 of a controlword mean, or nullopt (none; a reset bit held high
// without its edge is none). `previous` tells a fault reset's rising edge from a held bit;
// kSwitchOn stands for kDisableOperation too.
std::optional<DriveCommand> DecodeControlword(std::uint16_t controlword, std::uint16_t previous);
// `previous` with bits 0-3 and 7 set for `command`, keeping the mode-specific and manufacturer
// bits (4-6, 8-15). kFaultReset sets bit 7; its edge needs a previous controlword with bit 7
// clear (NextControlword sends that first).
std::uint16_t Controlword(DriveCommand command, std::uint16_t previous);

// Quick-stop option codes, object 0x605A (CiA 402-2 6.5.4).
enum class QuickStopOption : std::int16_t {
  kDisableDrive = 0,  // the motor coasts: a spring neck falls
  kSlowDownRampThenDisable = 1,
  kQuickStopRampThenDisable = 2,
  kCurrentLimitThenDisable = 3,
  kVoltageLimitThenDisable = 4,
  kSlowDownRampAndHold = 5,  // 5..8: stop, then stay in Quick stop active, holding position
  kQuickStopRampAndHold = 6,
  kCurrentLimitAndHold = 7,
  kVoltageLimitAndHold = 8,
};
// The option for a spring-loaded cable neck: stop on the quick-stop ramp (0x6085) and stay in
// Quick stop active with the position loop closed, so the springs cannot swing the head.
inline constexpr QuickStopOption kHoldPositionQuickStop = QuickStopOption::kQuickStopRampAndHold;

std::string_view QuickStopOptionText(QuickStopOption option);
// Options 5..8: the drive stays in Quick stop active (and transition 16 may re-enable it).
constexpr bool QuickStopHolds(QuickStopOption option) {
  return static_cast<int>(option) >= 5 && static_cast<int>(option) <= 8;
}

// Modes of operation, object 0x6060 (CiA 402-2 6.3.1).
enum class OperationMode : std::int8_t {
  kProfilePosition = 1,
  kProfileVelocity = 3,
  kProfileTorque = 4,
  kHoming = 6,
  kInterpolatedPosition = 7,
  kCyclicSynchronousPosition = 8,
  kCyclicSynchronousVelocity = 9,
  kCyclicSynchronousTorque = 10,
};
std::string_view OperationModeName(OperationMode mode);  // "profile position (1)", ...

// One row of the transition table (CiA 402-2 Figure 17, Table 29). `from` and `commands` are
// sets, one bit per DriveState / DriveCommand; no commands means the drive takes the
// transition by itself (an internal event: 0, 1, 13, 14). Transition 12 is both: disable voltage,
// or by itself once a quick stop whose option does not hold has stopped the motor.
struct DriveTransition {
  int number = 0;
  std::uint16_t from = 0;  // 0: power-on or reset, before Not ready to switch on
  DriveState to = DriveState::kNotReadyToSwitchOn;
  std::uint8_t commands = 0;
  std::string_view event;  // what causes it, in the profile's words

  bool From(DriveState state) const { return from & Bit(state); }
  bool On(DriveCommand command) const { return commands & Bit(command); }
  bool automatic() const { return commands == 0; }
  static constexpr std::uint16_t Bit(DriveState state) {
    return std::uint16_t{1} << static_cast<int>(state);
  }
  static constexpr std::uint8_t Bit(DriveCommand command) {
    return static_cast<std::uint8_t>(1 << static_cast<int>(command));
  }
};

// The table, transitions 0..16 in order.
const std::array<DriveTransition, 17>& DriveTransitions();

// The commanded transition `command` takes from `from`, honouring the guard of 16 (the option
// must hold); nullopt when the command does nothing in that state.
std::optional<DriveTransition> CommandedTransition(DriveState from, DriveCommand command,
                                                   QuickStopOption option);

// The command that takes a drive in `current` one transition closer to `target` (the shortest
// way through the table that passes Operation enabled only to end there), or nullopt when
// `current` is `target` or the drive must move by itself (Not ready to switch on, Fault reaction
// active).
std::optional<DriveCommand> NextCommand(DriveState current, DriveState target,
                                        QuickStopOption option);
// NextCommand's controlword, built on `previous`: for a fault reset whose previous controlword
// still has bit 7 set, first that controlword with bit 7 clear (the edge needs it).
std::optional<std::uint16_t> NextControlword(DriveState current, DriveState target,
                                             std::uint16_t previous, QuickStopOption option);

// OK when the drive, sent `command` in `from`, is now in `observed` as the table says, or still
// in `from` (`pending`: it may not have acted yet, or a fault's cause is still there).
// FailedPrecondition naming the node, the command, the controlword, both states and the transition
// otherwise; a move into Fault reaction active or Fault is reported as a fault, not a wrong
// transition.
Status CheckTransition(NodeId node, DriveState from, DriveCommand command,
                       std::uint16_t controlword, DriveState observed, QuickStopOption option,
                       bool* pending);

// The drive side: what a simulated CiA 402 drive does with controlwords and its own events.
class DriveStateMachine {
 public:
  explicit DriveStateMachine(QuickStopOption option = kHoldPositionQuickStop) : option_(option) {}

  // Transitions 0 and 1: power-on, then initialisation done.
  void PowerOn();
  void InitialisationDone();
  // Applies a controlword: the transitions it causes, in order (0, 1 or 2: "switch on + enable
  // operation" from Ready to switch on takes 3 then 4); 0 written to `count` when it does
  // nothing.
  std::array<int, 2> ApplyControlword(std::uint16_t controlword, int* count);
  // Transition 13: a fault occurs (from any state but the two fault states). The cause stays
  // until ClearFaultCause(); fault reset (15) is refused while it does.
  void RaiseFault();
  void ClearFaultCause() { fault_cause_ = false; }
  // Transition 14: the fault reaction is done.
  void FaultReactionDone();
  // Transition 12 for the options that do not hold: the quick stop has stopped the motor.
  void QuickStopDone();

  DriveState state() const { return state_; }
  std::uint16_t statusword() const { return StatuswordBits(state_); }
  QuickStopOption option() const { return option_; }
  void set_option(QuickStopOption option) { option_ = option; }
  bool fault_cause() const { return fault_cause_; }
  int last_transition() const { return last_transition_; }

 private:
  void Take(const DriveTransition& transition);

  QuickStopOption option_;
  DriveState state_ = DriveState::kNotReadyToSwitchOn;
  std::uint16_t previous_controlword_ = 0;
  bool fault_cause_ = false;
  int last_transition_ = -1;
};

}  // namespace plexus::canopen
