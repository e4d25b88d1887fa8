// The simulated iPOS drive frame by frame: scripted conversations of a hand-written master
// (bring-up, mode change, SDO aborts, PDO remap, fault and reset) over a virtual bus whose
// recording is compared with candump golden files in testdata/ (PLEXUS_UPDATE_GOLDEN=1 rewrites
// them); random controlwords against cia402.h's transition table; malformed frames; injected
// faults; no allocation once running.
#include "canopen/ipos_sim/simulated_ipos.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "plexus/can/open.h"
#include "plexus/canopen/cia402.h"
#include "plexus/canopen/emcy.h"
#include "plexus/canopen/sdo.h"
#include "plexus/testing/allocation_counter.h"
#include "support/files.h"

namespace plexus::ipos_sim {
namespace {

using can::Frame;
using canopen::DriveState;
namespace abort_code = canopen::sdo_abort;

constexpr TimeNs kMs = 1'000'000;

Frame Sdo(std::uint8_t byte0, std::uint16_t index, std::uint8_t subindex, std::uint32_t value = 0,
          canopen::NodeId node = 1) {
  return canopen::EncodeSdoFrame(0x600 + node, byte0, index, subindex, value);
}
Frame Upload(std::uint16_t index, std::uint8_t subindex = 0) { return Sdo(0x40, index, subindex); }
// Expedited downloads of 1, 2 and 4 bytes.
Frame Write8(std::uint16_t index, std::uint8_t subindex, std::uint8_t value) {
  return Sdo(0x2F, index, subindex, value);
}
Frame Write16(std::uint16_t index, std::uint8_t subindex, std::uint16_t value) {
  return Sdo(0x2B, index, subindex, value);
}
Frame Write32(std::uint16_t index, std::uint8_t subindex, std::uint32_t value) {
  return Sdo(0x23, index, subindex, value);
}
Frame Nmt(std::uint8_t command, std::uint8_t node = 1) {
  return Frame::Standard(0x000, {command, node});
}
Frame Sync() { return Frame::Standard(0x080, {}); }
Frame Controlword(std::uint16_t word) {  // RPDO1, the default map: 0x6040
  return Frame::Standard(0x201,
                         {static_cast<std::uint8_t>(word), static_cast<std::uint8_t>(word >> 8)});
}
Frame WriteAck(std::uint16_t index, std::uint8_t subindex) {
  return canopen::EncodeSdoFrame(0x581, 0x60, index, subindex, 0);
}
Frame Abort(std::uint16_t index, std::uint8_t subindex, std::uint32_t code) {
  return canopen::EncodeSdoAbort(0x581, index, subindex, code);
}
std::uint16_t StatuswordOf(SimulatedIpos& drive) {
  return static_cast<std::uint16_t>(*drive.dictionary().Get(canopen::kStatuswordIndex, 0));
}

// A master endpoint (recording to a candump file) and the drive's endpoint on one virtual bus.
class Conversation {
 public:
  Conversation(const std::string& name, SimulatedIposConfig config = {})
      : name_(name), record_(directory_ / (name + ".log")), drive_(config) {
    auto master = can::OpenBus("virtual:" + name + "?record=" + record_);
    auto drive_bus = can::OpenBus("virtual:" + name);
    EXPECT_TRUE(master.ok() && drive_bus.ok());
    master_ = *std::move(master);
    drive_bus_ = *std::move(drive_bus);
    drive_.PowerOn(0);
  }

  // The master sends `frame` at `now`; what the drive sent by then (this exchange's answers).
  std::vector<Frame> Exchange(const Frame& frame, TimeNs now) {
    EXPECT_EQ(master_->Send(frame, now), can::SendResult::kQueued);
    return RunUntil(now);
  }
  // Time passes to `now`: what the drive sent meanwhile.
  std::vector<Frame> RunUntil(TimeNs now) {
    while (std::optional<Frame> frame = drive_bus_->Receive(now)) drive_.Handle(*frame, now);
    drive_.Advance(now);
    while (std::optional<Frame> frame = drive_.NextOutput()) drive_bus_->Send(*frame, now);
    std::vector<Frame> received;
    while (std::optional<Frame> frame = master_->Receive(now)) received.push_back(*frame);
    return received;
  }
  // The one SDO answer to a request (PDOs the request caused may come along).
  Frame Ask(const Frame& request, TimeNs now) {
    std::vector<Frame> answers;
    for (const Frame& frame : Exchange(request, now)) {
      if (frame.id == 0x581) answers.push_back(frame);
    }
    EXPECT_EQ(answers.size(), 1u) << "to " << std::hex << canopen::SdoIndex(request);
    return answers.empty() ? Frame{} : answers.front();
  }
  std::uint32_t Read(std::uint16_t index, std::uint8_t subindex, TimeNs now) {
    return canopen::SdoPayload(Ask(Upload(index, subindex), now));
  }

  // Closes both endpoints (the recording is complete) and compares it with testdata/NAME.log.
  void ExpectGolden() {
    master_.reset();
    drive_bus_.reset();
    const std::string golden = std::string(IPOS_SIM_TESTDATA_DIR) + "/" + name_ + ".log";
    const std::string recorded = testing::ReadFile(record_);
    if (std::getenv("PLEXUS_UPDATE_GOLDEN") != nullptr) {
      std::filesystem::copy_file(record_, golden,
                                 std::filesystem::copy_options::overwrite_existing);
    }
    EXPECT_EQ(recorded, testing::ReadFile(golden)) << "recording " << record_ << " vs " << golden;
  }

  SimulatedIpos& drive() { return drive_; }

 private:
  testing::TemporaryDirectory directory_;
  std::string name_;
  std::string record_;
  SimulatedIpos drive_;
  std::unique_ptr<can::Bus> master_;
  std::unique_ptr<can::Bus> drive_bus_;
};

// Pre-operational -> operational -> Operation enabled in `mode`, answered as the table says.
void BringUp(Conversation& c, std::int8_t mode, TimeNs& t) {
  EXPECT_EQ(c.Ask(Write8(0x6060, 0, static_cast<std::uint8_t>(mode)), t += kMs),
            WriteAck(0x6060, 0));
  std::vector<Frame> started = c.Exchange(Nmt(0x01), t += kMs);
  started = c.RunUntil(t += kMs);  // event TPDOs go out at the next sample
  ASSERT_EQ(started.size(), 2u);
  EXPECT_EQ(started[0], Frame::Standard(0x181, {0x50, 0x02}));  // Switch on disabled
  EXPECT_EQ(started[1], Frame::Standard(0x281, {0x50, 0x02, static_cast<std::uint8_t>(mode)}));
  // Operation enabled: axis on (bit 15); in profile velocity at target 0, target reached too.
  const int enabled = mode == 3 ? 0x8637 : 0x8237;
  for (const auto& [controlword, statusword] :
       {std::pair{0x06, 0x0231}, std::pair{0x07, 0x0233}, std::pair{0x0F, enabled}}) {
    c.Exchange(Controlword(static_cast<std::uint16_t>(controlword)), t += kMs);
    std::vector<Frame> tpdos = c.RunUntil(t += kMs);
    ASSERT_GE(tpdos.size(), 1u);
    EXPECT_EQ(tpdos[0], Frame::Standard(0x181, {static_cast<std::uint8_t>(statusword),
                                                static_cast<std::uint8_t>(statusword >> 8)}));
  }
  EXPECT_EQ(c.drive().drive_state(), DriveState::kOperationEnabled);
}

TEST(SimulatedIposConversationTest, BringUp) {
  Conversation c("bring_up", {.heartbeat_ms = 0});
  TimeNs t = 0;
  std::vector<Frame> boot = c.RunUntil(t);
  ASSERT_EQ(boot.size(), 1u);
  EXPECT_EQ(boot[0], Frame::Standard(0x701, {0x00}));
  // Identify: device type, vendor, product; then the heartbeat.
  EXPECT_EQ(c.Ask(Upload(0x1000), t += kMs),
            Frame::Standard(0x581, {0x43, 0x00, 0x10, 0x00, 0x92, 0x01, 0x02, 0x00}));
  EXPECT_EQ(c.Read(0x1018, 1, t += kMs), kTechnosoftVendorId);
  EXPECT_EQ(c.Read(0x1018, 2, t += kMs), kSimulatedProductCode);
  EXPECT_EQ(c.Ask(Write16(0x1017, 0, 100), t += kMs), WriteAck(0x1017, 0));
  EXPECT_EQ(c.Ask(Write16(0x605A, 0, 6), t += kMs), WriteAck(0x605A, 0));
  BringUp(c, 3, t);
  // The heartbeat 100 ms after it was set (at 4 ms), now operational.
  std::vector<Frame> beat = c.RunUntil(104 * kMs);
  ASSERT_EQ(beat.size(), 1u);
  EXPECT_EQ(beat[0], Frame::Standard(0x701, {0x05}));
  c.ExpectGolden();
}

TEST(SimulatedIposConversationTest, ModeChange) {
  Conversation c("mode_change");
  TimeNs t = 0;
  c.RunUntil(t);
  BringUp(c, 3, t);
  // Profile velocity: 10 rpm through RPDO4 (0x6040 + 0x60FF), no ramp by default.
  const std::int32_t ten_rpm =
      c.drive().units().VelocityToDrive(10.0 * canopen::kDegreesPerSecondPerRpm);
  Frame rpdo4 = Frame::Standard(0x501, {0x0F, 0x00});
  rpdo4.dlc = 6;
  for (int i = 0; i < 4; ++i) rpdo4.data[2 + i] = static_cast<std::uint8_t>(ten_rpm >> (8 * i));
  c.Exchange(rpdo4, t += kMs);
  c.RunUntil(t = 200 * kMs);
  EXPECT_NEAR(c.drive().velocity_rpm(), 10.0, 1e-3);
  EXPECT_NEAR(static_cast<std::int32_t>(c.Read(0x606C, 0, t += kMs)), ten_rpm, 2);
  // To CSP (8): 0x6061 follows at once; the target is where the motor is, so it stays put.
  const std::int32_t here = static_cast<std::int32_t>(c.Read(0x6064, 0, t += kMs));
  EXPECT_EQ(c.Ask(Write32(0x607A, 0, static_cast<std::uint32_t>(here)), t += kMs),
            WriteAck(0x607A, 0));
  std::vector<Frame> answers = c.Exchange(Write8(0x6060, 0, 8), t += kMs);
  ASSERT_GE(answers.size(), 1u);
  EXPECT_EQ(answers[0], WriteAck(0x6060, 0));
  EXPECT_EQ(c.Read(0x6061, 0, t += kMs), 8u);
  c.RunUntil(t = 400 * kMs);
  const double error_deg = c.drive().units().Degrees(here) - c.drive().position_deg();
  EXPECT_LT(std::abs(error_deg), 0.5);  // the motor was still coasting from 10 rpm at the switch
  EXPECT_EQ(c.drive().drive_state(), DriveState::kOperationEnabled);
  c.ExpectGolden();
}

TEST(SimulatedIposConversationTest, SdoAbortPaths) {
  Conversation c("sdo_aborts");
  TimeNs t = 0;
  c.RunUntil(t);
  EXPECT_EQ(c.Ask(Upload(0x2345), t += kMs), Abort(0x2345, 0, abort_code::kObjectDoesNotExist));
  EXPECT_EQ(c.Ask(Upload(0x1018, 7), t += kMs),
            Abort(0x1018, 7, abort_code::kSubindexDoesNotExist));
  EXPECT_EQ(c.Ask(Write16(0x6041, 0, 0x0F), t += kMs),
            Abort(0x6041, 0, abort_code::kWriteOfReadOnly));
  EXPECT_EQ(c.Ask(Write32(0x6040, 0, 0x0F), t += kMs),
            Abort(0x6040, 0, abort_code::kLengthTooHigh));
  EXPECT_EQ(c.Ask(Write8(0x1017, 0, 1), t += kMs), Abort(0x1017, 0, abort_code::kLengthTooLow));
  EXPECT_EQ(c.Ask(Write16(0x605A, 0, 9), t += kMs), Abort(0x605A, 0, abort_code::kValueTooHigh));
  EXPECT_EQ(c.Ask(Write8(0x6060, 0, 4), t += kMs), Abort(0x6060, 0, abort_code::kInvalidValue));
  EXPECT_EQ(c.Ask(Write32(0x1000, 0, 0), t += kMs), Abort(0x1000, 0, abort_code::kWriteOfReadOnly));
  // Refused writes changed nothing.
  EXPECT_EQ(c.Read(0x6061, 0, t += kMs), 0u);
  EXPECT_EQ(c.Read(0x605A, 0, t += kMs), 2u);
  // A segmented upload of the device name, toggling 0x60, 0x70, ...
  const Frame initiate = c.Ask(Upload(0x1008), t += kMs);
  EXPECT_EQ(initiate.data[0], 0x41);
  const std::uint32_t size = canopen::SdoPayload(initiate);
  std::string name;
  for (int segment = 0; name.size() < size; ++segment) {
    const Frame reply = c.Ask(
        Frame::Standard(
            0x601, {static_cast<std::uint8_t>(segment % 2 ? 0x70 : 0x60), 0, 0, 0, 0, 0, 0, 0}),
        t += kMs);
    const int count = 7 - (reply.data[0] >> 1 & 0x7);
    name.append(reinterpret_cast<const char*>(&reply.data[1]), count);
    if (reply.data[0] & 1) break;
  }
  EXPECT_EQ(name, "iPOS4808 MX-CAN (simulated by Plexus)");
  EXPECT_EQ(c.drive().counters().FrameErrors(), 0u);  // aborts of valid requests are no errors
  c.ExpectGolden();
}

TEST(SimulatedIposConversationTest, PdoRemap) {
  Conversation c("pdo_remap");
  TimeNs t = 0;
  c.RunUntil(t);
  // TPDO2 to position and velocity at every SYNC, in CiA 301's order.
  EXPECT_EQ(c.Ask(Write32(0x1A01, 1, 0x60640020), t += kMs),
            Abort(0x1A01, 1, abort_code::kUnsupportedAccess));  // still valid: refused
  EXPECT_EQ(c.Ask(Write32(0x1801, 1, 0x80000281), t += kMs), WriteAck(0x1801, 1));
  EXPECT_EQ(c.Ask(Write8(0x1801, 2, 1), t += kMs), WriteAck(0x1801, 2));
  EXPECT_EQ(c.Ask(Write8(0x1A01, 0, 0), t += kMs), WriteAck(0x1A01, 0));
  EXPECT_EQ(c.Ask(Write32(0x1A01, 1, 0x60640020), t += kMs), WriteAck(0x1A01, 1));
  EXPECT_EQ(c.Ask(Write32(0x1A01, 2, 0x606C0020), t += kMs), WriteAck(0x1A01, 2));
  EXPECT_EQ(c.Ask(Write32(0x1A01, 3, 0x60400010), t += kMs),
            WriteAck(0x1A01, 3));  // written, but beyond the count it stays unused
  EXPECT_EQ(c.Ask(Write8(0x1A01, 0, 3), t += kMs),
            Abort(0x1A01, 0, abort_code::kPdoLengthExceeded));  // 80 bits
  EXPECT_EQ(c.Ask(Write8(0x1A01, 0, 2), t += kMs), WriteAck(0x1A01, 0));
  EXPECT_EQ(c.Ask(Write32(0x1801, 1, 0x00000281), t += kMs), WriteAck(0x1801, 1));
  // Not mappable (0x1000), and a read-only object in an RPDO.
  EXPECT_EQ(c.Ask(Write32(0x1403, 1, 0x80000501), t += kMs), WriteAck(0x1403, 1));
  EXPECT_EQ(c.Ask(Write8(0x1603, 0, 0), t += kMs), WriteAck(0x1603, 0));
  EXPECT_EQ(c.Ask(Write32(0x1603, 1, 0x10000020), t += kMs),
            Abort(0x1603, 1, abort_code::kCannotBeMapped));
  EXPECT_EQ(c.Ask(Write32(0x1603, 1, 0x60640020), t += kMs),
            Abort(0x1603, 1, abort_code::kCannotBeMapped));
  // RPDO4 synchronous: 0x60FF alone, applied at the SYNC after it.
  EXPECT_EQ(c.Ask(Write32(0x1603, 1, 0x60FF0020), t += kMs), WriteAck(0x1603, 1));
  EXPECT_EQ(c.Ask(Write8(0x1603, 0, 1), t += kMs), WriteAck(0x1603, 0));
  EXPECT_EQ(c.Ask(Write8(0x1403, 2, 1), t += kMs), WriteAck(0x1403, 2));
  EXPECT_EQ(c.Ask(Write32(0x1403, 1, 0x00000501), t += kMs), WriteAck(0x1403, 1));

  c.Exchange(Nmt(0x01), t += kMs);
  c.RunUntil(t += kMs);
  c.Exchange(Frame::Standard(0x501, {0x34, 0x12, 0x00, 0x00}), t += kMs);
  EXPECT_EQ(c.Read(0x60FF, 0, t += kMs), 0u);  // waits for the SYNC
  std::vector<Frame> at_sync = c.Exchange(Sync(), t += kMs);
  ASSERT_EQ(at_sync.size(), 1u);
  EXPECT_EQ(at_sync[0], Frame::Standard(0x281, {0, 0, 0, 0, 0, 0, 0, 0}));
  EXPECT_EQ(c.Read(0x60FF, 0, t += kMs), 0x1234u);
  // A short RPDO is not applied: EMCY 0x8210.
  std::vector<Frame> short_pdo = c.Exchange(Frame::Standard(0x501, {0x01, 0x02}), t += kMs);
  ASSERT_EQ(short_pdo.size(), 1u);
  EXPECT_EQ(short_pdo[0], Frame::Standard(0x081, {0x10, 0x82, 0x11, 0, 0, 0, 0, 0}));
  c.ExpectGolden();
}

TEST(SimulatedIposPdoTest, AnRpdoMovedToAnotherCobIdIsReceivedThereOnly) {
  SimulatedIpos drive({});
  TimeNs t = 0;
  drive.PowerOn(t);
  // RPDO1 (the controlword) from 0x201 to 0x2A1, which is node 0x21's TPDO2 by default.
  drive.Handle(Write32(0x1400, 1, 0x80000201), t += kMs);
  drive.Handle(Write32(0x1400, 1, 0x000002A1), t += kMs);
  EXPECT_EQ(*drive.dictionary().Get(0x1400, 1), 0x2A1);
  drive.Handle(Nmt(0x01), t += kMs);
  ASSERT_EQ(drive.drive_state(), DriveState::kSwitchOnDisabled);
  drive.Handle(Controlword(0x06), t += kMs);  // the old identifier: not this RPDO any more
  EXPECT_EQ(drive.drive_state(), DriveState::kSwitchOnDisabled);
  drive.Handle(Frame::Standard(0x2A1, {0x06, 0x00}), t += kMs);
  EXPECT_EQ(drive.drive_state(), DriveState::kReadyToSwitchOn);
}

TEST(SimulatedIposConversationTest, FollowingErrorFaultAndReset) {
  Conversation c("fault_reset");
  TimeNs t = 0;
  c.RunUntil(t);
  EXPECT_EQ(c.Ask(Write32(0x6065, 0, 100), t += kMs), WriteAck(0x6065, 0));
  EXPECT_EQ(c.Ask(Write16(0x6066, 0, 10), t += kMs), WriteAck(0x6066, 0));
  BringUp(c, 8, t);
  // A CSP target 90 degrees away: the error passes 100 increments at once, the fault 10 ms on.
  c.Exchange(Frame::Standard(0x401, {0x0F, 0x00, 0x3A, 0x07, 0x00, 0x00}), t += kMs);
  std::vector<Frame> frames = c.RunUntil(t += 9 * kMs);
  ASSERT_GE(frames.size(), 1u);
  EXPECT_EQ(frames[0], Frame::Standard(0x181, {0x37, 0xA2}));  // following error bit 13
  frames = c.RunUntil(t += 3 * kMs);
  ASSERT_GE(frames.size(), 1u);
  EXPECT_EQ(frames[0], Frame::Standard(0x081, {0x11, 0x86, 0x21, 0, 0, 0, 0, 0}));
  EXPECT_EQ(c.drive().drive_state(), DriveState::kFault);
  EXPECT_EQ(c.Read(0x603F, 0, t += kMs), 0x8611u);
  EXPECT_EQ(c.Read(0x1001, 0, t += kMs), 0x21u);
  // Fault reset: bit 7's edge (the controlword held 0x0F before), then Switch on disabled.
  frames = c.Exchange(Controlword(0x0080), t += kMs);
  ASSERT_EQ(frames.size(), 1u);
  EXPECT_EQ(frames[0], Frame::Standard(0x081, {0, 0, 0, 0, 0, 0, 0, 0}));  // error reset
  frames = c.RunUntil(t += kMs);
  ASSERT_GE(frames.size(), 1u);
  EXPECT_EQ(frames[0], Frame::Standard(0x181, {0x50, 0x02}));
  EXPECT_EQ(c.Read(0x1001, 0, t += kMs), 0u);
  c.ExpectGolden();
}

// ---- The state machine against cia402.h's table ----

TEST(SimulatedIposStateMachineTest, RandomControlwordsFollowTheTransitionTable) {
  std::mt19937 random(13);
  const std::uint16_t meaningful[] = {0x00, 0x02, 0x06, 0x07, 0x0F, 0x80, 0x86, 0x1F};
  int transitions = 0;
  for (int run = 0; run < 20; ++run) {
    SimulatedIpos drive({});
    TimeNs t = 0;
    drive.PowerOn(t);
    const auto option = static_cast<canopen::QuickStopOption>(random() % 9);
    drive.Handle(Write16(0x605A, 0, static_cast<std::uint16_t>(option)), t += kMs);
    std::uint16_t previous = 0;
    for (int step = 0; step < 200; ++step) {
      if (random() % 40 == 0) {
        ASSERT_TRUE(drive.InjectDriveFault(t + kMs, 0x2310, (random() % 3) * kMs).ok());
        drive.Advance(t += 5 * kMs);
        ASSERT_EQ(drive.drive_state(), DriveState::kFault);
      }
      const std::uint16_t controlword =
          random() % 4 == 0 ? static_cast<std::uint16_t>(random()) : meaningful[random() % 8];
      const DriveState from = *canopen::DecodeStatusword(StatuswordOf(drive));
      drive.Handle(Write16(0x6040, 0, controlword), t += kMs);
      drive.Advance(t += 5 * kMs);  // the quick stop's ramp (none: the motor stands) is done
      const std::optional<DriveState> observed = canopen::DecodeStatusword(StatuswordOf(drive));
      ASSERT_TRUE(observed.has_value()) << std::hex << StatuswordOf(drive);
      const std::optional<canopen::DriveCommand> command =
          canopen::DecodeControlword(controlword, previous);
      previous = controlword;
      if (!command) {
        ASSERT_EQ(*observed, from) << "controlword " << std::hex << controlword;
        continue;
      }
      std::optional<canopen::DriveTransition> expected =
          canopen::CommandedTransition(from, *command, option);
      DriveState wanted = expected ? expected->to : from;
      if (expected && expected->number == 3 &&
          *command == canopen::DriveCommand::kEnableOperation) {
        wanted = DriveState::kOperationEnabled;
      }
      if (wanted == DriveState::kQuickStopActive && !canopen::QuickStopHolds(option)) {
        wanted = DriveState::kSwitchOnDisabled;  // transition 12 follows by itself
      }
      if (expected && expected->number == 15 && from == DriveState::kFault &&
          *observed == DriveState::kFault) {
        wanted = DriveState::kFault;  // the cause was still there
      }
      bool pending = false;
      ASSERT_TRUE(
          canopen::CheckTransition(1, from, *command, controlword, *observed, option, &pending)
              .ok());
      ASSERT_EQ(*observed, wanted)
          << canopen::DriveStateName(from) << " + " << canopen::DriveCommandName(*command) << " (0x"
          << std::hex << controlword << "), option " << std::dec << static_cast<int>(option);
      if (*observed != from) ++transitions;
    }
  }
  EXPECT_GT(transitions, 300);  // the walk went somewhere
}

TEST(SimulatedIposStateMachineTest, QuickStopHoldsWithOptionSixAndRampsWithTwo) {
  for (const auto& [option, holds] : {std::pair{6, true}, std::pair{2, false}}) {
    SimulatedIpos drive({});
    TimeNs t = 0;
    drive.PowerOn(t);
    drive.Handle(Write16(0x605A, 0, static_cast<std::uint16_t>(option)), t += kMs);
    drive.Handle(Write8(0x6060, 0, 9), t += kMs);
    drive.Handle(Write32(0x6085, 0, 200), t += kMs);  // quick-stop ramp, 16.16 IU
    for (std::uint16_t word : {0x06, 0x07, 0x0F}) drive.Handle(Write16(0x6040, 0, word), t += kMs);
    drive.Handle(Write32(0x60FF, 0,
                         static_cast<std::uint32_t>(
                             drive.units().VelocityToDrive(30 * canopen::kDegreesPerSecondPerRpm))),
                 t += kMs);
    drive.Advance(t += 300 * kMs);
    ASSERT_NEAR(drive.velocity_rpm(), 30.0, 1e-3);
    drive.Handle(Write16(0x6040, 0, 0x02), t += kMs);
    EXPECT_EQ(drive.drive_state(), DriveState::kQuickStopActive);
    drive.Advance(t += 5 * kMs);
    EXPECT_EQ(drive.drive_state(), DriveState::kQuickStopActive);  // still ramping
    EXPECT_GT(drive.velocity_rpm(), 1.0);
    drive.Advance(t += 2000 * kMs);
    EXPECT_EQ(drive.drive_state(),
              holds ? DriveState::kQuickStopActive : DriveState::kSwitchOnDisabled);
    EXPECT_NEAR(drive.velocity_rpm(), 0.0, 1e-3);
    if (holds) {
      const double held = drive.position_deg();
      drive.Advance(t += 1000 * kMs);
      EXPECT_NEAR(drive.position_deg(), held, 1e-3);
      drive.Handle(Write16(0x6040, 0, 0x0F), t += kMs);  // transition 16
      EXPECT_EQ(drive.drive_state(), DriveState::kOperationEnabled);
    }
  }
}

// Powers the drive on in profile position (0x6060 = 1) with the profile's velocity and both
// ramps (0x6081, 0x6083 = 0x6084) in drive units.
void EnterProfilePosition(SimulatedIpos& drive, TimeNs& t, std::uint32_t velocity,
                          std::uint32_t acceleration) {
  drive.PowerOn(t);
  drive.Handle(Write8(0x6060, 0, 1), t += kMs);
  drive.Handle(Write32(0x6081, 0, velocity), t += kMs);
  drive.Handle(Write32(0x6083, 0, acceleration), t += kMs);
  drive.Handle(Write32(0x6084, 0, acceleration), t += kMs);
}

TEST(SimulatedIposStateMachineTest, ProfilePositionReachesTheSetPointAndSaysSo) {
  SimulatedIpos drive({});
  TimeNs t = 0;
  const canopen::DriveUnits& units = drive.units();
  EnterProfilePosition(
      drive, t,
      static_cast<std::uint32_t>(units.VelocityToDrive(20 * canopen::kDegreesPerSecondPerRpm)),
      400);
  for (std::uint16_t word : {0x06, 0x07, 0x0F}) drive.Handle(Write16(0x6040, 0, word), t += kMs);
  drive.Handle(Write32(0x607A, 0, static_cast<std::uint32_t>(units.PositionToDrive(45))), t += kMs);
  drive.Handle(Write16(0x6040, 0, 0x1F), t += kMs);  // new set-point
  EXPECT_TRUE(StatuswordOf(drive) & 0x1000);         // acknowledged
  EXPECT_FALSE(StatuswordOf(drive) & canopen::statusword::kTargetReached);
  drive.Handle(Write16(0x6040, 0, 0x0F), t += kMs);
  drive.Advance(t += 500 * kMs);
  EXPECT_GT(drive.position_deg(), 10.0);
  EXPECT_LT(drive.position_deg(), 40.0);
  drive.Advance(t += 5000 * kMs);
  EXPECT_NEAR(drive.position_deg(), 45.0, 0.01);
  EXPECT_TRUE(StatuswordOf(drive) & canopen::statusword::kTargetReached);
}

// The master's handshake in one RPDO (RPDO3's default map: 0x6040, then 0x607A): bit 4's rising
// edge takes the target of its own frame, bit 12 shows while bit 4 is high and falls with it.
TEST(SimulatedIposStateMachineTest, ANewSetpointTakesTheTargetOfItsOwnRpdo) {
  SimulatedIpos drive({});
  TimeNs t = 0;
  const canopen::DriveUnits& units = drive.units();
  EnterProfilePosition(drive, t, units.ProfileVelocityToDrive(60), units.AccelerationToDrive(200));
  drive.Handle(Nmt(0x01), t += kMs);
  for (std::uint16_t word : {0x06, 0x07, 0x0F}) drive.Handle(Controlword(word), t += kMs);
  ASSERT_EQ(drive.drive_state(), DriveState::kOperationEnabled);
  const auto rpdo3 = [](std::uint16_t controlword, std::int32_t target) {
    const auto u = static_cast<std::uint32_t>(target);
    return Frame::Standard(
        0x401, {static_cast<std::uint8_t>(controlword), static_cast<std::uint8_t>(controlword >> 8),
                static_cast<std::uint8_t>(u), static_cast<std::uint8_t>(u >> 8),
                static_cast<std::uint8_t>(u >> 16), static_cast<std::uint8_t>(u >> 24)});
  };
  drive.Handle(rpdo3(0x3F, units.PositionToDrive(30)), t += kMs);  // bits 4 and 5
  EXPECT_TRUE(StatuswordOf(drive) & 0x1000);
  drive.Advance(t += 10 * kMs);
  EXPECT_TRUE(StatuswordOf(drive) & 0x1000) << "held while bit 4 is";
  drive.Handle(rpdo3(0x0F, units.PositionToDrive(30)), t += kMs);
  EXPECT_FALSE(StatuswordOf(drive) & 0x1000);
  drive.Advance(t += 2000 * kMs);
  EXPECT_NEAR(drive.position_deg(), 30.0, 0.05) << "the set-point of the frame with bit 4";
  EXPECT_TRUE(StatuswordOf(drive) & canopen::statusword::kTargetReached);
}

// The actual values live outside the dictionary between two reads: an SDO upload, an
// event-driven TPDO and dictionary() must all show those of the last slow-loop sample.
TEST(SimulatedIposPdoTest, SdoAndTpdoReadTheActualValuesOfTheLastSample) {
  SimulatedIpos drive({});
  const canopen::DriveUnits& units = drive.units();
  TimeNs t = 0;
  drive.PowerOn(t);
  const auto answer = [&](const Frame& request) {
    drive.Handle(request, t += kMs);
    std::optional<Frame> response;
    while (std::optional<Frame> frame = drive.NextOutput()) {
      if (frame->id == 0x581) response = *frame;
    }
    EXPECT_TRUE(response.has_value()) << "to " << std::hex << canopen::SdoIndex(request);
    return response ? canopen::SdoPayload(*response) : 0u;
  };
  answer(Write8(0x6060, 0, 3));  // profile velocity, no ramp
  answer(Write32(
      0x60FF, 0,
      static_cast<std::uint32_t>(units.VelocityToDrive(10 * canopen::kDegreesPerSecondPerRpm))));
  for (std::uint16_t word : {0x06, 0x07, 0x0F}) answer(Write16(0x6040, 0, word));
  answer(Write32(0x1802, 1, 0x381));  // TPDO3 (0x6041 + 0x6064, on change) valid
  drive.Handle(Nmt(0x01), t += kMs);
  for (TimeNs until : {50 * kMs, 123 * kMs, 400 * kMs}) {
    std::optional<Frame> tpdo3;
    while (t < until) {  // a sample at a time: the output queue holds 64 frames
      drive.Advance(t += kMs);
      while (std::optional<Frame> frame = drive.NextOutput()) {
        if (frame->id == 0x381) tpdo3 = *frame;
      }
    }
    ASSERT_TRUE(tpdo3.has_value()) << "the motor moves: TPDO3 goes out at every sample";
    const std::int32_t position = units.PositionToDrive(drive.position_deg());
    const std::uint16_t statusword = StatuswordOf(drive);
    EXPECT_EQ(tpdo3->data[0] | tpdo3->data[1] << 8, statusword);
    std::uint32_t tpdo_position = 0;
    for (int i = 0; i < 4; ++i) tpdo_position |= std::uint32_t{tpdo3->data[2 + i]} << (8 * i);
    EXPECT_EQ(static_cast<std::int32_t>(tpdo_position), position) << "at " << until;
    EXPECT_EQ(*drive.dictionary().Get(0x6064, 0), position);
    // The SDO requests come a millisecond later: one more sample.
    const std::uint32_t position_by_sdo = answer(Upload(0x6064));
    EXPECT_EQ(static_cast<std::int32_t>(position_by_sdo),
              units.PositionToDrive(drive.position_deg()));
    const std::uint32_t velocity_by_sdo = answer(Upload(0x606C));
    EXPECT_EQ(static_cast<std::int32_t>(velocity_by_sdo),
              units.VelocityToDrive(drive.velocity_rpm() * canopen::kDegreesPerSecondPerRpm));
    const std::uint32_t statusword_by_sdo = answer(Upload(0x6041));
    EXPECT_EQ(statusword_by_sdo, StatuswordOf(drive));
    EXPECT_EQ(answer(Upload(0x60F4)), 0u) << "no following error outside the position modes";
  }
  EXPECT_GT(drive.position_deg(), 10.0);
}

// ---- Malformed frames ----

TEST(SimulatedIposMalformedTest, EveryKindIsCountedNamedAndSurvived) {
  SimulatedIpos drive({});
  TimeNs t = 0;
  drive.PowerOn(t);
  const auto drain = [&] {
    std::vector<Frame> frames;
    while (std::optional<Frame> frame = drive.NextOutput()) frames.push_back(*frame);
    return frames;
  };
  drain();
  const auto expect_error = [&](FrameError kind, const std::string& text, std::uint64_t count = 1) {
    ASSERT_TRUE(drive.last_error().has_value());
    EXPECT_EQ(drive.last_error()->kind, kind);
    EXPECT_EQ(drive.counters().frame_errors[static_cast<std::size_t>(kind)], count);
    EXPECT_NE(FrameErrorText(1, *drive.last_error()).find(text), std::string::npos)
        << FrameErrorText(1, *drive.last_error());
  };
  // Wrong DLC: an SDO request of 7 bytes (no answer: it names no object).
  Frame short_sdo = Upload(0x1000);
  short_sdo.dlc = 7;
  drive.Handle(short_sdo, t += kMs);
  EXPECT_TRUE(drain().empty());
  expect_error(FrameError::kWrongDlc, "node 1: wrong DLC on COB-ID 0x601 (SDO request)");
  // Unknown COB-ID for this node: a TPDO1 of "node 1", which is itself.
  drive.Handle(Frame::Standard(0x181, {1, 2}), t += kMs);
  expect_error(FrameError::kUnexpectedCobId, "unexpected COB-ID on COB-ID 0x181 (TPDO1)");
  // A bad command specifier (7): abort 0x05040001.
  drive.Handle(Sdo(0xE0, 0x1000, 0), t += kMs);
  EXPECT_EQ(drain(), std::vector<Frame>{Abort(0x1000, 0, abort_code::kInvalidCommandSpecifier)});
  expect_error(FrameError::kSdoProtocol, "object 0x1000:0, abort 0x05040001");
  // A toggle-bit error in a segmented upload.
  drive.Handle(Upload(0x1008), t += kMs);
  drain();
  drive.Handle(Frame::Standard(0x601, {0x70, 0, 0, 0, 0, 0, 0, 0}), t += kMs);
  EXPECT_EQ(drain(), std::vector<Frame>{Abort(0x1008, 0, abort_code::kToggleBitNotAlternated)});
  EXPECT_EQ(drive.last_error()->sdo_abort, abort_code::kToggleBitNotAlternated);
  // A segmented download cut short: the client falls silent; the server aborts a second later.
  drive.Handle(Sdo(0x21, 0x6081, 0, 4), t += kMs);
  EXPECT_EQ(drain(), std::vector<Frame>{WriteAck(0x6081, 0)});
  drive.Advance(t += 1100 * kMs);
  EXPECT_EQ(drain(), std::vector<Frame>{Abort(0x6081, 0, abort_code::kTimedOut)});
  expect_error(FrameError::kSdoTimeout, "SDO transfer cut short");
  // ... and one whose last segment brings less than announced.
  drive.Handle(Sdo(0x21, 0x6081, 0, 4), t += kMs);
  drive.Handle(Frame::Standard(0x601, {0x0B, 0x01, 0x02, 0, 0, 0, 0, 0}),
               t += kMs);  // 2 bytes, last
  EXPECT_EQ(drain(),
            (std::vector<Frame>{WriteAck(0x6081, 0), Abort(0x6081, 0, abort_code::kLengthTooLow)}));
  EXPECT_EQ(drive.last_error()->sdo_abort, abort_code::kLengthTooLow);
  // NMT of 3 bytes, an unknown NMT command, a remote frame, a SYNC with 2 bytes.
  drive.Handle(Frame::Standard(0x000, {0x01, 0x01, 0x00}), t += kMs);
  expect_error(FrameError::kWrongDlc, "wrong DLC on COB-ID 0x000 (NMT)", 2);
  drive.Handle(Frame::Standard(0x000, {0x03, 0x01}), t += kMs);
  expect_error(FrameError::kBadNmtCommand, "byte 0");
  Frame remote = Frame::Standard(0x701, {});
  remote.remote = true;
  drive.Handle(remote, t += kMs);
  expect_error(FrameError::kRemoteFrame, "heartbeat");
  drive.Handle(Frame::Standard(0x080, {1, 2}), t += kMs);
  EXPECT_EQ(drain(), std::vector<Frame>{Frame::Standard(0x081, {0x40, 0x82, 0x11, 0, 0, 0, 0, 0})});
  // Nothing of it moved the drive, and it still answers.
  EXPECT_EQ(drive.nmt_state(), canopen::NmtState::kPreOperational);
  drive.Handle(Upload(0x1000), t += kMs);
  EXPECT_EQ(drain().size(), 1u);
}

TEST(SimulatedIposMalformedTest, RandomFramesNeverCrashIt) {
  std::mt19937 random(7);
  SimulatedIpos drive({});
  TimeNs t = 0;
  drive.PowerOn(t);
  drive.Handle(Nmt(0x01), t);
  std::uint64_t handled = 1;
  for (int i = 0; i < 20000; ++i) {
    Frame frame;
    const std::uint32_t bases[] = {0x000, 0x080, 0x180, 0x200, 0x300, 0x400, 0x500, 0x600, 0x700};
    frame.id = bases[random() % 9] + (random() % 4 == 0 ? random() % 128 : 1);
    frame.id = std::min<std::uint32_t>(frame.id, 0x7FF);
    frame.dlc = static_cast<std::uint8_t>(random() % 9);
    frame.remote = random() % 50 == 0;
    for (auto& byte : frame.data) byte = static_cast<std::uint8_t>(random());
    if (frame.id == 0x000 && frame.data[0] >= 0x80) continue;  // resets: fine, but slow to read
    drive.Handle(frame, t += 100'000);
    ++handled;
    while (drive.NextOutput()) {
    }
  }
  EXPECT_GT(drive.counters().FrameErrors(), 100u);
  EXPECT_EQ(drive.counters().frames_in, handled);
  EXPECT_EQ(drive.counters().output_overflows, 0u);
}

// ---- Injected faults ----

TEST(SimulatedIposFaultTest, SilenceStopsTheHeartbeatAndItComesBack) {
  SimulatedIpos drive({.heartbeat_ms = 50});
  ASSERT_TRUE(drive.InjectSilence(200 * kMs, 300 * kMs).ok());
  drive.PowerOn(0);
  std::vector<TimeNs> beats;
  for (TimeNs t = 0; t <= 800 * kMs; t += kMs) {
    drive.Advance(t);
    while (std::optional<Frame> frame = drive.NextOutput()) {
      if (frame->id == 0x701 && frame->data[0] == 0x7F) beats.push_back(t / kMs);
    }
  }
  EXPECT_EQ(beats, (std::vector<TimeNs>{50, 100, 150, 500, 550, 600, 650, 700, 750, 800}));
}

TEST(SimulatedIposFaultTest, DropsTheSdoResponsesItWasToldTo) {
  SimulatedIpos drive({});
  ASSERT_TRUE(drive.InjectDroppedSdoResponses(10 * kMs, 2).ok());
  drive.PowerOn(0);
  while (drive.NextOutput()) {
  }
  int answered = 0;
  for (int i = 1; i <= 5; ++i) {
    drive.Handle(Upload(0x1000), i * 5 * kMs);
    while (drive.NextOutput()) ++answered;
  }
  EXPECT_EQ(answered, 3);  // at 5 ms, then not at 10 and 15, then at 20 and 25
  EXPECT_EQ(drive.counters().sdo_responses_dropped, 2u);
}

TEST(SimulatedIposFaultTest, AnInjectedFaultSendsItsEmcyAndRefusesAResetWhileItsCauseLasts) {
  SimulatedIpos drive({});
  ASSERT_TRUE(drive.InjectDriveFault(20 * kMs, 0x4310, 50 * kMs).ok());
  ASSERT_TRUE(drive.InjectEmcy(5 * kMs, 0x3220).ok());
  drive.PowerOn(0);
  std::vector<Frame> frames;
  const auto run = [&](TimeNs until) {
    drive.Advance(until);
    while (std::optional<Frame> frame = drive.NextOutput()) frames.push_back(*frame);
  };
  run(10 * kMs);
  EXPECT_EQ(frames.back(), Frame::Standard(0x081, {0x20, 0x32, 0x05, 0, 0, 0, 0, 0}));
  EXPECT_EQ(drive.drive_state(), DriveState::kSwitchOnDisabled);  // an EMCY alone changes nothing
  run(30 * kMs);
  EXPECT_EQ(frames.back(), Frame::Standard(0x081, {0x10, 0x43, 0x09, 0, 0, 0, 0, 0}));
  EXPECT_EQ(drive.drive_state(), DriveState::kFault);
  drive.Handle(Write16(0x6040, 0, 0x80), 40 * kMs);
  EXPECT_EQ(drive.drive_state(), DriveState::kFault);  // the cause lasts until 70 ms
  drive.Handle(Write16(0x6040, 0, 0x00), 80 * kMs);
  drive.Handle(Write16(0x6040, 0, 0x80), 81 * kMs);
  EXPECT_EQ(drive.drive_state(), DriveState::kSwitchOnDisabled);
}

TEST(SimulatedIposFaultTest, ResetNodeBootsAgainWithTheDefaults) {
  SimulatedIpos drive({});
  drive.PowerOn(0);
  drive.Handle(Write16(0x605A, 0, 6), kMs);
  drive.Handle(Write16(0x1017, 0, 100), 2 * kMs);
  drive.Handle(Nmt(0x01), 3 * kMs);
  drive.Advance(4 * kMs);
  while (drive.NextOutput()) {  // the event TPDOs of operational
  }
  drive.Handle(Nmt(0x81, 0), 4 * kMs);
  EXPECT_EQ(drive.NextOutput(), Frame::Standard(0x701, {0x00}));
  EXPECT_EQ(drive.nmt_state(), canopen::NmtState::kPreOperational);
  EXPECT_EQ(*drive.dictionary().Get(0x605A, 0), 2);
  EXPECT_EQ(*drive.dictionary().Get(0x1017, 0), 0);
  // Reset communication keeps the application's objects.
  drive.Handle(Write16(0x605A, 0, 6), 5 * kMs);
  drive.Handle(Nmt(0x82), 6 * kMs);
  EXPECT_EQ(*drive.dictionary().Get(0x605A, 0), 6);
}

// ---- Real time ----

TEST(SimulatedIposRealTimeTest, HandleAdvanceAndOutputsAllocateNothing) {
  SimulatedIpos drive({});
  TimeNs t = 0;
  drive.PowerOn(t);
  drive.Handle(Write8(0x1801, 2, 1), t += kMs);  // TPDO2 at every SYNC
  drive.Handle(Write8(0x6060, 0, 9), t += kMs);
  drive.Handle(Nmt(0x01), t += kMs);
  for (std::uint16_t word : {0x06, 0x07, 0x0F}) drive.Handle(Controlword(word), t += kMs);
  Frame rpdo4 = Frame::Standard(0x501, {0x0F, 0x00, 0x00, 0x00, 0x10, 0x00});
  testing::AllocationScope scope;
  std::uint64_t sent = 0;
  for (int cycle = 0; cycle < 1000; ++cycle) {
    drive.Handle(rpdo4, t += 10 * kMs);
    drive.Handle(Sync(), t);
    drive.Handle(Upload(0x6064), t);
    drive.Advance(t + 5 * kMs);
    while (drive.NextOutput()) ++sent;
  }
  EXPECT_EQ(scope.allocations(), 0u);
  EXPECT_GT(sent, 2000u);
  EXPECT_GT(drive.velocity_rpm(), 0.0);
}

}  // namespace
}  // namespace plexus::ipos_sim
