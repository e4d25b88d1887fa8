#include "plexus/canopen/cia402.h"

#include <gtest/gtest.h>

#include <random>

namespace plexus::canopen {
namespace {

using S = DriveState;
using C = DriveCommand;

constexpr S kAllStates[] = {
    S::kNotReadyToSwitchOn, S::kSwitchOnDisabled, S::kReadyToSwitchOn,     S::kSwitchedOn,
    S::kOperationEnabled,   S::kQuickStopActive,  S::kFaultReactionActive, S::kFault};

TEST(Statusword, DecodesTheEightStatesWithTheProfilesMasks) {
  // CiA 402-2 Table 30, with bits the state ignores set to show they are ignored.
  EXPECT_EQ(DecodeStatusword(0x0000), S::kNotReadyToSwitchOn);
  EXPECT_EQ(DecodeStatusword(0x0020), S::kNotReadyToSwitchOn);
  EXPECT_EQ(DecodeStatusword(0x0250), S::kSwitchOnDisabled);
  EXPECT_EQ(DecodeStatusword(0x0060), S::kSwitchOnDisabled);
  EXPECT_EQ(DecodeStatusword(0x0231), S::kReadyToSwitchOn);
  EXPECT_EQ(DecodeStatusword(0x0233), S::kSwitchedOn);
  EXPECT_EQ(DecodeStatusword(0x0237), S::kOperationEnabled);
  EXPECT_EQ(DecodeStatusword(0x0217), S::kQuickStopActive);
  EXPECT_EQ(DecodeStatusword(0x023F), S::kFaultReactionActive);
  EXPECT_EQ(DecodeStatusword(0x0218), S::kFault);
  EXPECT_EQ(DecodeStatusword(0x0001), std::nullopt) << "ready without bit 5: no state";
  for (S state : kAllStates) EXPECT_EQ(DecodeStatusword(StatuswordBits(state)), state);
}

TEST(Controlword, CommandsAreTheProfilesBitsKeepingTheModeBits) {
  EXPECT_EQ(Controlword(C::kShutdown, 0), 0x0006);
  EXPECT_EQ(Controlword(C::kSwitchOn, 0), 0x0007);
  EXPECT_EQ(Controlword(C::kEnableOperation, 0), 0x000F);
  EXPECT_EQ(Controlword(C::kDisableOperation, 0), 0x0007);
  EXPECT_EQ(Controlword(C::kQuickStop, 0), 0x0002);
  EXPECT_EQ(Controlword(C::kDisableVoltage, 0), 0x0000);
  EXPECT_EQ(Controlword(C::kFaultReset, 0), 0x0080);
  EXPECT_EQ(Controlword(C::kEnableOperation, 0x0170), 0x017F) << "bits 4-6 and 8 are kept";
  EXPECT_EQ(Controlword(C::kShutdown, 0x008F), 0x0006) << "bit 7 is the command's";

  EXPECT_EQ(DecodeControlword(0x0006, 0), C::kShutdown);
  EXPECT_EQ(DecodeControlword(0x000E, 0), C::kShutdown);
  EXPECT_EQ(DecodeControlword(0x0007, 0), C::kSwitchOn);
  EXPECT_EQ(DecodeControlword(0x001F, 0), C::kEnableOperation);
  EXPECT_EQ(DecodeControlword(0x000B, 0), C::kQuickStop);
  EXPECT_EQ(DecodeControlword(0x000D, 0), C::kDisableVoltage);
  EXPECT_EQ(DecodeControlword(0x0080, 0x0000), C::kFaultReset);
  EXPECT_EQ(DecodeControlword(0x0080, 0x0080), std::nullopt) << "held, no edge";
}

TEST(TransitionTable, HoldsTransitions0To16InOrder) {
  const auto& table = DriveTransitions();
  for (std::size_t i = 0; i < table.size(); ++i) EXPECT_EQ(table[i].number, static_cast<int>(i));
  EXPECT_TRUE(table[13].From(S::kOperationEnabled));
  EXPECT_FALSE(table[13].From(S::kFault));
  EXPECT_TRUE(table[14].automatic());
  EXPECT_TRUE(table[15].On(C::kFaultReset));
  EXPECT_EQ(CommandedTransition(S::kQuickStopActive, C::kEnableOperation,
                                QuickStopOption::kQuickStopRampThenDisable),
            std::nullopt)
      << "16 needs an option that holds";
  EXPECT_EQ(
      CommandedTransition(S::kQuickStopActive, C::kEnableOperation, kHoldPositionQuickStop)->number,
      16);
}

TEST(QuickStop, TheNecksOptionHoldsPosition) {
  EXPECT_EQ(static_cast<int>(kHoldPositionQuickStop), 6);
  EXPECT_TRUE(QuickStopHolds(kHoldPositionQuickStop));
  EXPECT_FALSE(QuickStopHolds(QuickStopOption::kDisableDrive));
  EXPECT_EQ(QuickStopOptionText(QuickStopOption::kDisableDrive),
            "disable drive function (the motor coasts)");
  EXPECT_EQ(static_cast<int>(OperationMode::kProfilePosition), 1);
  EXPECT_EQ(static_cast<int>(OperationMode::kProfileVelocity), 3);
  EXPECT_EQ(static_cast<int>(OperationMode::kCyclicSynchronousPosition), 8);
  EXPECT_EQ(static_cast<int>(OperationMode::kCyclicSynchronousVelocity), 9);
}

// CiA 402-2 6.2 written out state by state, independently of the table: what a controlword does.
S Oracle(S state, std::uint16_t controlword, std::uint16_t previous, QuickStopOption option,
         bool fault_cause) {
  if (controlword & 0x80) {
    const bool edge = (previous & 0x80) == 0;
    return edge && state == S::kFault && !fault_cause ? S::kSwitchOnDisabled : state;
  }
  const bool disable_voltage = (controlword & 0x2) == 0;
  const bool quick_stop = !disable_voltage && (controlword & 0x4) == 0;
  const bool shutdown = (controlword & 0x7) == 0x6;
  const bool switch_on = (controlword & 0xF) == 0x7;
  const bool enable = (controlword & 0xF) == 0xF;
  switch (state) {
    case S::kSwitchOnDisabled:
      return shutdown ? S::kReadyToSwitchOn : state;
    case S::kReadyToSwitchOn:
      if (switch_on) return S::kSwitchedOn;
      if (enable) return S::kOperationEnabled;
      return disable_voltage || quick_stop ? S::kSwitchOnDisabled : state;
    case S::kSwitchedOn:
      if (enable) return S::kOperationEnabled;
      if (shutdown) return S::kReadyToSwitchOn;
      return disable_voltage || quick_stop ? S::kSwitchOnDisabled : state;
    case S::kOperationEnabled:
      if (switch_on) return S::kSwitchedOn;
      if (shutdown) return S::kReadyToSwitchOn;
      if (disable_voltage) return S::kSwitchOnDisabled;
      return quick_stop ? S::kQuickStopActive : state;
    case S::kQuickStopActive:
      if (disable_voltage) return S::kSwitchOnDisabled;
      return enable && QuickStopHolds(option) ? S::kOperationEnabled : state;
    default:
      return state;  // Not ready, Fault reaction active, Fault without a reset
  }
}

std::uint16_t RandomControlword(std::mt19937& random) {
  static constexpr std::uint16_t kCommands[] = {0x06, 0x07, 0x0F, 0x02, 0x00, 0x80, 0x0B, 0x0D};
  const std::uint16_t noise = static_cast<std::uint16_t>(random() & 0xFF70);  // mode bits
  switch (random() % 3) {
    case 0:
      return static_cast<std::uint16_t>(random());
    default:
      return kCommands[random() % std::size(kCommands)] | noise;
  }
}

TEST(DriveStateMachine, RandomControlwordSequencesAgreeWithTheTransitionTable) {
  std::mt19937 random(402);
  for (int run = 0; run < 200; ++run) {
    const auto option = static_cast<QuickStopOption>(random() % 9);
    DriveStateMachine drive(option);
    drive.PowerOn();
    std::uint16_t previous = 0;
    for (int step = 0; step < 500; ++step) {
      const S before = drive.state();
      const int event = static_cast<int>(random() % 10);
      if (event == 0) {
        drive.InitialisationDone();
        EXPECT_EQ(drive.state(), before == S::kNotReadyToSwitchOn ? S::kSwitchOnDisabled : before);
      } else if (event == 1 && random() % 4 == 0) {
        drive.RaiseFault();
        const bool faults = before != S::kFaultReactionActive && before != S::kFault;
        EXPECT_EQ(drive.state(), faults ? S::kFaultReactionActive : before);
      } else if (event == 2) {
        drive.FaultReactionDone();
        drive.ClearFaultCause();
        EXPECT_EQ(drive.state(), before == S::kFaultReactionActive ? S::kFault : before);
      } else if (event == 3) {
        drive.QuickStopDone();
        const bool stops = before == S::kQuickStopActive && !QuickStopHolds(option);
        EXPECT_EQ(drive.state(), stops ? S::kSwitchOnDisabled : before);
      } else {
        const std::uint16_t controlword = RandomControlword(random);
        const bool cause = drive.fault_cause();
        int count = 0;
        const std::array<int, 2> taken = drive.ApplyControlword(controlword, &count);
        ASSERT_EQ(drive.state(), Oracle(before, controlword, previous, option, cause))
            << "run " << run << " step " << step << ": controlword 0x" << std::hex << controlword
            << " in " << DriveStateName(before);
        // Each transition taken is a row of the table, from where the drive was.
        S from = before;
        for (int i = 0; i < count; ++i) {
          const DriveTransition& row = DriveTransitions()[taken[i]];
          EXPECT_TRUE(row.From(from)) << taken[i];
          from = row.to;
        }
        EXPECT_EQ(from, drive.state());
        previous = controlword;
      }
      if (drive.state() != before && drive.last_transition() >= 0) {
        EXPECT_EQ(DriveTransitions()[drive.last_transition()].to, drive.state());
      }
    }
  }
}

// Puts a drive in `state` the way a real one gets there.
void Reach(DriveStateMachine& drive, S state) {
  int count = 0;
  drive.PowerOn();
  if (state == S::kNotReadyToSwitchOn) return;
  drive.InitialisationDone();
  if (state == S::kFaultReactionActive || state == S::kFault) {
    drive.RaiseFault();
    if (state == S::kFault) drive.FaultReactionDone();
    return;
  }
  const std::pair<S, std::uint16_t> kPath[] = {{S::kReadyToSwitchOn, 0x06},
                                               {S::kSwitchedOn, 0x07},
                                               {S::kOperationEnabled, 0x0F},
                                               {S::kQuickStopActive, 0x02}};
  for (const auto& [next, controlword] : kPath) {
    if (drive.state() == state) return;
    drive.ApplyControlword(controlword, &count);
    ASSERT_EQ(drive.state(), next);
  }
}

TEST(Master, ReachesOperationEnabledFromEveryStateCheckingEachTransition) {
  std::mt19937 random(16);
  for (S start : kAllStates) {
    for (int option_code = 0; option_code <= 8; ++option_code) {
      const auto option = static_cast<QuickStopOption>(option_code);
      SCOPED_TRACE(std::string(DriveStateName(start)) + ", option " + std::to_string(option_code));
      DriveStateMachine drive(option);
      Reach(drive, start);
      ASSERT_EQ(drive.state(), start);
      std::uint16_t previous = static_cast<std::uint16_t>(random() & 0xFFFF);
      int steps = 0;
      for (; steps < 12 && drive.state() != S::kOperationEnabled; ++steps) {
        const S state = *DecodeStatusword(drive.statusword());
        const std::optional<std::uint16_t> controlword =
            NextControlword(state, S::kOperationEnabled, previous, option);
        if (!controlword) {
          // The drive moves by itself; a fault's cause goes away.
          drive.InitialisationDone();
          drive.FaultReactionDone();
          drive.ClearFaultCause();
          continue;
        }
        const std::optional<C> command = NextCommand(state, S::kOperationEnabled, option);
        int count = 0;
        drive.ApplyControlword(*controlword, &count);
        previous = *controlword;
        const bool edge_preparation = *command == C::kFaultReset && !(*controlword & 0x80);
        if (edge_preparation) continue;
        bool pending = false;
        const Status check =
            CheckTransition(7, state, *command, *controlword, drive.state(), option, &pending);
        ASSERT_TRUE(check.ok()) << check.message();
        if (pending) {
          ASSERT_EQ(state, S::kFault) << "a synchronous drive acts at once but for a fault's cause";
          drive.ClearFaultCause();
        }
      }
      EXPECT_EQ(drive.state(), S::kOperationEnabled) << "after " << steps << " steps";
    }
  }
}

TEST(Master, AWrongTransitionIsReportedWithNodeCommandAndStates) {
  bool pending = false;
  Status status = CheckTransition(2, S::kReadyToSwitchOn, C::kSwitchOn, 0x0007,
                                  S::kSwitchOnDisabled, kHoldPositionQuickStop, &pending);
  EXPECT_EQ(status.message(),
            "node 2: after switch on (controlword 0x0007) in Ready to switch on, expected "
            "Switched on (transition 3), but the statusword says Switch on disabled");
  status = CheckTransition(2, S::kSwitchedOn, C::kEnableOperation, 0x000F, S::kFault,
                           kHoldPositionQuickStop, &pending);
  EXPECT_EQ(status.message(),
            "node 2: faulted (Fault) after enable operation (controlword 0x000F) in Switched on");
  EXPECT_TRUE(CheckTransition(2, S::kSwitchedOn, C::kEnableOperation, 0x000F, S::kSwitchedOn,
                              kHoldPositionQuickStop, &pending)
                  .ok());
  EXPECT_TRUE(pending);
  EXPECT_TRUE(CheckTransition(2, S::kOperationEnabled, C::kQuickStop, 0x0002, S::kSwitchOnDisabled,
                              QuickStopOption::kDisableDrive, &pending)
                  .ok())
      << "an option that does not hold may pass Quick stop active by";
  EXPECT_FALSE(CheckTransition(2, S::kOperationEnabled, C::kQuickStop, 0x0002, S::kSwitchOnDisabled,
                               kHoldPositionQuickStop, &pending)
                   .ok());
}

TEST(Master, FaultResetSendsTheEdge) {
  EXPECT_EQ(NextControlword(S::kFault, S::kOperationEnabled, 0x0080, kHoldPositionQuickStop),
            0x0000);
  EXPECT_EQ(NextControlword(S::kFault, S::kOperationEnabled, 0x0000, kHoldPositionQuickStop),
            0x0080);
  EXPECT_EQ(
      NextControlword(S::kSwitchOnDisabled, S::kOperationEnabled, 0x0080, kHoldPositionQuickStop),
      0x0006);
  EXPECT_EQ(
      NextControlword(S::kFaultReactionActive, S::kOperationEnabled, 0, kHoldPositionQuickStop),
      std::nullopt);
  EXPECT_EQ(NextCommand(S::kOperationEnabled, S::kSwitchOnDisabled, kHoldPositionQuickStop),
            C::kDisableVoltage);
}

TEST(Master, NoPathPassesOperationEnabledUnlessItEndsThere) {
  // Quick stop active to Switched on: 16 then 5 would be shorter, but enables motion on the way.
  EXPECT_EQ(NextCommand(S::kQuickStopActive, S::kSwitchedOn, kHoldPositionQuickStop),
            C::kDisableVoltage);
  EXPECT_EQ(NextCommand(S::kQuickStopActive, S::kOperationEnabled, kHoldPositionQuickStop),
            C::kEnableOperation);
  for (int from = 0; from < static_cast<int>(kDriveStateCount); ++from) {
    for (int to = 0; to < static_cast<int>(kDriveStateCount); ++to) {
      const auto target = static_cast<S>(to);
      if (target == S::kOperationEnabled) continue;
      const std::optional<C> command =
          NextCommand(static_cast<S>(from), target, kHoldPositionQuickStop);
      if (!command) continue;
      const std::optional<DriveTransition> transition =
          CommandedTransition(static_cast<S>(from), *command, kHoldPositionQuickStop);
      ASSERT_TRUE(transition.has_value());
      EXPECT_NE(transition->to, S::kOperationEnabled)
          << DriveStateName(static_cast<S>(from)) << " to " << DriveStateName(target);
    }
  }
}

}  // namespace
}  // namespace plexus::canopen
