// canopen/Cia402Drive with canopen/Master on a virtual bus in lockstep, against a node scripted
// in the test (testing/scripted_node.h): the bring-up conversation against a golden candump file,
// PDO feedback in degrees, the CiA 402 walk, each safety reaction within its deadline with its log
// line, SDO timeout then retry, bus-off -> restart -> verification -> no motion before re-enable,
// and no allocation in Step().
#include "canopen/cia402_drive/cia402_drive.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "canopen/master/master.h"
#include "canopen/testing/scripted_node.h"
#include "plexus/testing/allocation_counter.h"
#include "plexus/testing/captured_log.h"
#include "plexus/testing/component_harness.h"
#include "support/files.h"

namespace plexus::canopen {
namespace {

using plexus::testing::ComponentHarness;
using ::testing::Contains;
using ::testing::HasSubstr;
using ::testing::Not;

constexpr TimeNs kCycle = 10'000'000;  // 100 Hz SYNC
constexpr NodeId kNode = 3;

class DriveTest : public ::testing::Test {
 protected:
  // `options` go on the master's URL only; the drive names the bus without them.
  void SetUpBus(const std::string& name, const std::string& options = "") {
    bus_ = "virtual:" + name;
    node_ = std::make_unique<testing::ScriptedNode>(bus_, kNode);
    ASSERT_TRUE(master_.Set("bus", bus_ + options).ok());
    ASSERT_TRUE(drive_.Set("bus", bus_).ok());
    ASSERT_TRUE(drive_.Set("node_id", std::to_string(kNode)).ok());
    ASSERT_TRUE(drive_.Set("encoder_lines", "500").ok());
    ASSERT_TRUE(drive_.Set("gear_ratio", "3.7").ok());
  }
  void Start() {
    // The drive first: the order of Configure() must not matter.
    ASSERT_TRUE(drive_.Start().ok());
    ASSERT_TRUE(master_.Start().ok());
  }

  // One SYNC cycle at `now`: the master, then the drive (triggered by the master's sync), then the
  // scripted node answers what it got.
  // One SYNC cycle; what the master's and the drive's steps in it allocated.
  struct Allocations {
    std::uint64_t master = 0;
    std::uint64_t drive = 0;
  };
  Allocations Cycle() {
    Allocations counted;
    master_.SetTime(now_);
    {
      const plexus::testing::AllocationScope scope;
      master_.Step(now_);
      counted.master = scope.allocations();
    }
    drive_.SetTime(now_);
    drive_.Feed(drive().sync(), master_.Latest(master().sync()));
    {
      const plexus::testing::AllocationScope scope;
      drive_.Step(now_);
      counted.drive = scope.allocations();
    }
    node_->Respond(now_);
    now_ += kCycle;
    return counted;
  }
  // Cycles until `done` or `limit` of graph time; the time it took, or -1.
  template <typename Done>
  TimeNs CycleUntil(Done done, TimeNs limit = 3'000'000'000) {
    const TimeNs start = now_;
    while (now_ - start <= limit) {
      Cycle();
      if (done()) return now_ - kCycle - start;
    }
    return -1;
  }
  const msg::Cia402Status& Status() { return drive_.Latest(drive().status()); }
  msg::Cia402Phase Phase() { return Status().phase(); }
  void BringUp() {
    ASSERT_GE(CycleUntil([&] { return Phase() == msg::CIA402_PHASE_READY; }), 0)
        << "phase " << Phase() << ", fault: " << Status().fault_text();
  }
  void Enable(bool value) {
    msg::Flag flag;
    flag.value(value);
    drive_.SetTime(now_);
    drive_.Feed(drive().enable(), flag);
  }
  void FaultReset() {
    msg::Flag flag;
    flag.value(false);
    drive_.SetTime(now_);
    drive_.Feed(drive().fault_reset(), flag);
    Cycle();
    flag.value(true);
    drive_.SetTime(now_);
    drive_.Feed(drive().fault_reset(), flag);
  }
  void Target(double value) {
    msg::Scalar sample;
    sample.value(value);
    drive_.SetTime(now_);
    drive_.Feed(drive().target(), sample);
  }
  void EnableAndOperate() {
    BringUp();
    Enable(false);
    Cycle();
    Enable(true);
    ASSERT_GE(CycleUntil([&] { return Phase() == msg::CIA402_PHASE_OPERATING; }), 0);
  }
  Master& master() { return master_.component<Master>(); }
  Cia402Drive& drive() { return drive_.component<Cia402Drive>(); }

  std::string bus_;
  ComponentHarness master_{std::make_unique<Master>(), "can_master"};
  ComponentHarness drive_{std::make_unique<Cia402Drive>(), "yaw"};
  std::unique_ptr<testing::ScriptedNode> node_;
  TimeNs now_ = 0;
};

TEST_F(DriveTest, BringUpConversationMatchesTheGoldenFile) {
  const plexus::testing::TemporaryDirectory directory;
  const std::string recording = directory / "bring_up.log";
  SetUpBus("bringup", "?record=" + recording);
  Start();
  BringUp();
  Enable(true);
  ASSERT_GE(CycleUntil([&] { return Phase() == msg::CIA402_PHASE_OPERATING; }), 0);
  Cycle();
  master_.Deactivate();
  master_.Cleanup();  // closes the bus: the recording is complete
  const std::string golden = std::string(CANOPEN_TEST_DATA_DIR) + "/bring_up.log";
  if (std::getenv("CANOPEN_UPDATE_GOLDEN") != nullptr) {  // after a change made on purpose
    std::filesystem::copy_file(recording, golden,
                               std::filesystem::copy_options::overwrite_existing);
  }
  EXPECT_EQ(plexus::testing::ReadFile(recording), plexus::testing::ReadFile(golden))
      << "the bring-up conversation changed; if on purpose, rerun with CANOPEN_UPDATE_GOLDEN=1";
}

TEST_F(DriveTest, BringsTheNodeUpAndWalksTheStateMachineToOperationEnabledOnlyWhenEnabled) {
  SetUpBus("walk");
  Start();
  BringUp();
  EXPECT_EQ(Status().state(), msg::CIA402_SWITCHED_ON);
  EXPECT_EQ(node_->machine().state(), DriveState::kSwitchedOn);
  EXPECT_EQ(node_->object(0x6060, 0), 8u);           // csp
  EXPECT_EQ(node_->object(0x605A, 0), 6u);           // quick-stop ramp and hold, the default
  EXPECT_EQ(node_->object(0x1017, 0), 100u);         // heartbeat producer
  EXPECT_EQ(node_->object(0x1A00, 1), 0x60410010u);  // TPDO1: statusword
  EXPECT_EQ(node_->object(0x1601, 2), 0u);           // RPDO2 untouched
  EXPECT_EQ(node_->object(0x1600, 2), 0x607A0020u);  // RPDO1: target position
  // Ten cycles more and still not enabled: no enable command came.
  for (int i = 0; i < 10; ++i) Cycle();
  EXPECT_EQ(node_->machine().state(), DriveState::kSwitchedOn);
  Enable(true);
  ASSERT_GE(CycleUntil([&] { return Phase() == msg::CIA402_PHASE_OPERATING; }), 0);
  EXPECT_EQ(node_->machine().state(), DriveState::kOperationEnabled);
  EXPECT_EQ(Status().statusword() & 0x6F, 0x27);
  Enable(false);
  ASSERT_GE(CycleUntil([&] { return Phase() == msg::CIA402_PHASE_READY; }), 0);
  EXPECT_EQ(node_->machine().state(), DriveState::kSwitchedOn);
}

TEST_F(DriveTest, FeedbackComesByPdoAtSyncInOutputShaftDegrees) {
  SetUpBus("feedback");
  Start();
  BringUp();
  const int sdo_requests = node_->sdo_requests();
  node_->set_position(1850);    // a quarter of 500 * 4 * 3.7
  node_->set_velocity(-80828);  // -60 deg/s with the 1 ms slow loop, 16.16
  Cycle();
  Cycle();
  EXPECT_NEAR(drive_.Latest(drive().position()).value(), 90.0, 1e-9);
  EXPECT_NEAR(drive_.Latest(drive().velocity()).value(), -60.0, 1e-3);
  EXPECT_TRUE(Status().feedback_fresh());
  EXPECT_EQ(node_->sdo_requests(), sdo_requests) << "feedback must not poll by SDO";
}

TEST_F(DriveTest, TargetsGoOutInDriveUnitsOnlyWhileOperating) {
  SetUpBus("targets");
  Start();
  node_->set_position(740);  // 36 deg
  EnableAndOperate();
  // Enabling held the drive where it was.
  EXPECT_EQ(node_->last_target(), 740);
  Target(90.0);
  Cycle();
  Cycle();
  EXPECT_EQ(node_->last_target(), 1850);
}

TEST_F(DriveTest, ConfiguredPdosAreWrittenAndTheFeedbackAndCommandFollowThem) {
  SetUpBus("remapped");
  // All the feedback in TPDO1 at another COB-ID (that of node 35's TPDO1), TPDO2 unused, RPDO1
  // with the target first.
  ASSERT_TRUE(drive_.Set("tpdo1_map", "0x6064:00/32, 0x6041:00/16").ok());
  ASSERT_TRUE(drive_.Set("tpdo1_cob_id", "0x1A3").ok());
  ASSERT_TRUE(drive_.Set("tpdo1_transmission_type", "2").ok());
  ASSERT_TRUE(drive_.Set("tpdo2_map", "").ok());
  ASSERT_TRUE(drive_.Set("rpdo1_map", "0x607A:00/32, 0x6040:00/16").ok());
  ASSERT_TRUE(drive_.Set("rpdo1_cob_id", "0x2A3").ok());
  Start();
  node_->set_position(1850);
  BringUp();
  EXPECT_EQ(node_->object(0x1800, 1), 0x1A3u);
  EXPECT_EQ(node_->object(0x1800, 2), 2u);
  EXPECT_EQ(node_->object(0x1A00, 0), 2u);
  EXPECT_EQ(node_->object(0x1A00, 1), 0x60640020u);
  EXPECT_EQ(node_->object(0x1A00, 2), 0x60410010u);
  EXPECT_EQ(node_->object(0x1801, 1), 0x80000283u) << "TPDO2 invalidated";
  EXPECT_EQ(node_->object(0x1400, 1), 0x2A3u);
  EXPECT_EQ(node_->object(0x1600, 1), 0x607A0020u);
  EXPECT_EQ(node_->object(0x1600, 2), 0x60400010u);
  // The master routes 0x1A3 to node 3, and the drive decodes it by its map.
  EXPECT_NEAR(drive_.Latest(drive().position()).value(), 90.0, 1e-9);
  EXPECT_EQ(master_.Latest(master().health()).unrouted_frames(), 0u);
  Enable(false);
  Cycle();
  Enable(true);
  ASSERT_GE(CycleUntil([&] { return Phase() == msg::CIA402_PHASE_OPERATING; }), 0);
  Target(36.0);
  Cycle();
  Cycle();
  EXPECT_EQ(node_->last_target(), 740);
  EXPECT_EQ(node_->last_controlword() & 0x000F, 0x000F) << "Operation enabled by the new map";
}

TEST(DriveParameters, CheckParametersNamesThePdoParameterAndItsEntries) {
  ComponentHarness drive(std::make_unique<Cia402Drive>(), "yaw");
  ASSERT_TRUE(drive.Set("bus", "virtual:params").ok());
  ASSERT_TRUE(drive.Set("node_id", "3").ok());
  ASSERT_TRUE(drive.Set("tpdo1_map", "0x6041:00/16").ok());
  ASSERT_TRUE(drive.Set("tpdo2_map", "0x6064:00/32, 0x606C:00/32, 0x6061:00/8").ok());
  EXPECT_EQ(drive.component<Cia402Drive>().CheckParameters().message(),
            "tpdo2_map maps 72 bits (0x6064:00/32, 0x606C:00/32, 0x6061:00/8), more than the 64 "
            "bits (8 bytes) of a CAN frame");
  ASSERT_TRUE(drive.Set("tpdo2_map", "0x6064:00/32").ok());
  ASSERT_TRUE(drive.Set("mode", "csv").ok());
  ASSERT_TRUE(drive.Set("rpdo1_map", "0x6040:00/16, 0x607A:00/32").ok());
  EXPECT_EQ(drive.component<Cia402Drive>().CheckParameters().message(),
            "rpdo1_map entry 2 (0x607A:00/32): mode cyclic synchronous velocity (9) takes "
            "0x60FF:00 target velocity, not 0x607A:00 target position");
  ASSERT_TRUE(drive.Set("rpdo1_map", "").ok());
  ASSERT_TRUE(drive.Set("rpdo1_cob_id", "0x603").ok());
  EXPECT_EQ(drive.component<Cia402Drive>().CheckParameters().message(),
            "rpdo1_cob_id 0x603 is outside 0x181..0x57F, the PDO identifiers of the predefined "
            "connection set");
  ASSERT_TRUE(drive.Set("rpdo1_cob_id", "").ok());
  EXPECT_TRUE(drive.component<Cia402Drive>().CheckParameters().ok());
  // A refused map stops Start() too, with the same message.
  ASSERT_TRUE(drive.Set("tpdo1_map", "0x6041:00/8").ok());
  EXPECT_THAT(drive.Start().message(),
              ::testing::EndsWith(
                  "parameters refused: tpdo1_map entry 1 (0x6041:00/8): 0x6041:00 statusword has "
                  "16 bits"));
}

TEST(DriveParameters, ClaimsTheNodeAndEveryCobIdItUses) {
  ComponentHarness drive(std::make_unique<Cia402Drive>(), "yaw");
  ASSERT_TRUE(drive.Set("bus", "virtual:neck?record=x.log").ok());
  ASSERT_TRUE(drive.Set("node_id", "3").ok());
  ASSERT_TRUE(drive.Set("tpdo2_cob_id", "0x1A0").ok());
  std::vector<std::string> claims;
  for (const Claim& claim : drive.component<Cia402Drive>().Claims()) {
    claims.push_back(claim.resource + " by " + claim.parameter);
  }
  EXPECT_THAT(
      claims,
      ::testing::ElementsAre(
          "CAN node 3 on virtual:neck by node_id", "COB-ID 0x183 on virtual:neck by node_id",
          "COB-ID 0x1A0 on virtual:neck by tpdo2_cob_id", "COB-ID 0x203 on virtual:neck by node_id",
          "COB-ID 0x083 on virtual:neck by node_id", "COB-ID 0x583 on virtual:neck by node_id",
          "COB-ID 0x603 on virtual:neck by node_id", "COB-ID 0x703 on virtual:neck by node_id"));
  // An unused TPDO claims nothing.
  ASSERT_TRUE(drive.Set("tpdo2_map", "").ok());
  ASSERT_TRUE(drive.Set("tpdo1_map", "0x6041:00/16, 0x6064:00/32").ok());
  EXPECT_EQ(drive.component<Cia402Drive>().Claims().size(), 7u);
}

TEST_F(DriveTest, SdoTimeoutThenRetry) {
  const plexus::testing::TemporaryDirectory directory;
  const std::string recording = directory / "sdo_retry.log";
  SetUpBus("sdo_retry", "?record=" + recording);
  ASSERT_TRUE(drive_.Set("sdo_timeout_ms", "30").ok());
  Start();
  Cycle();                      // NMT reset
  node_->IgnoreSdoRequests(1);  // the first request (0x1000) goes unanswered
  BringUp();
  EXPECT_EQ(node_->object(0x1017, 0), 100u);
  EXPECT_EQ(Status().fault_reason(), msg::CIA402_FAULT_NONE);
  master_.Deactivate();
  master_.Cleanup();  // closes the bus: the recording is complete
  // The client aborted the timed-out attempt (0x05040000) no sooner than the timeout after it,
  // then asked again: the upload of 0x1000, its abort, the upload once more, in that order.
  const std::string kUpload = "603#4000100000000000";
  const std::string kTimeoutAbort = "603#8000100000000405";
  std::vector<std::pair<double, std::string>> transfers;
  for (const std::string& line : plexus::testing::LinesOf(plexus::testing::ReadFile(recording))) {
    for (const std::string& frame : {kUpload, kTimeoutAbort}) {
      if (line.find(" " + frame + " ") != std::string::npos) {
        transfers.emplace_back(std::stod(line.substr(1, line.find(')') - 1)), frame);
      }
    }
  }
  ASSERT_EQ(transfers.size(), 3u);
  EXPECT_EQ(transfers[0].second, kUpload);
  EXPECT_EQ(transfers[1].second, kTimeoutAbort);
  EXPECT_EQ(transfers[2].second, kUpload);
  EXPECT_GE(transfers[1].first - transfers[0].first, 0.030 - 1e-9);
  EXPECT_LE(transfers[1].first - transfers[0].first, 0.030 + 0.010 + 1e-9) << "one SYNC late";
}

// The node beats only once 0x1017 is written: two lost answers before it (2 x the 100 ms SDO
// timeout, with the default 2 retries) outlast the 250 ms consumer time, and must not count as
// a node never heard from; its boot-up showed it alive.
TEST_F(DriveTest, TwoLostSdoAnswersBeforeTheHeartbeatWriteAreRetriedWithoutAHeartbeatFault) {
  SetUpBus("sdo_retry_before_heartbeat");
  Start();
  Cycle();  // NMT reset
  // 0x1000 and its first retry go unanswered (and the aborts the client sends after each).
  node_->IgnoreSdoRequests(4);
  plexus::testing::CapturedLog log;
  const TimeNs took = CycleUntil([&] {
    return Phase() == msg::CIA402_PHASE_READY || Phase() == msg::CIA402_PHASE_FAILED ||
           Status().fault_reason() != msg::CIA402_FAULT_NONE;
  });
  ASSERT_EQ(Phase(), msg::CIA402_PHASE_READY) << "fault: " << Status().fault_text();
  EXPECT_GE(took, SecondsToNs(0.2)) << "two 100 ms timeouts";
  EXPECT_EQ(node_->object(0x1017, 0), 100u);
  EXPECT_EQ(Status().fault_reason(), msg::CIA402_FAULT_NONE);
  EXPECT_THAT(log.Lines("can_master"), Not(Contains(HasSubstr("heartbeat"))));
  EXPECT_THAT(log.Lines("can_master"), Not(Contains(HasSubstr("never heard"))));
  const msg::CanopenBusHealth& health = master_.Latest(master().health());
  ASSERT_EQ(health.node_count(), 1);
  EXPECT_EQ(health.nodes()[0].heartbeat(), msg::CANOPEN_HEARTBEAT_ALIVE);
  EXPECT_EQ(health.nodes()[0].heartbeat_faults(), 0u);
}

// The other side: from the 0x1017 write on, a node that does not beat is never heard from
// within a consumer time of the write.
TEST_F(DriveTest, ANodeSilentAfterTheHeartbeatWriteIsNeverHeardFromAConsumerTimeLater) {
  SetUpBus("silent_after_heartbeat_write");
  node_->set_beating(false);  // boot-up and SDO answers only
  Start();
  plexus::testing::CapturedLog log;
  TimeNs written_at = -1;
  const TimeNs took = CycleUntil([&] {
    if (written_at < 0 && node_->object(0x1017, 0) == 100u) written_at = now_ - kCycle;
    return Status().fault_reason() != msg::CIA402_FAULT_NONE;
  });
  ASSERT_GE(took, 0);
  ASSERT_GE(written_at, 0);
  EXPECT_EQ(Status().fault_reason(), msg::CIA402_FAULT_HEARTBEAT);
  // Armed when the drive took the write's answer (a cycle after it), detected at the first
  // master step past the consumer time, seen by the drive in that cycle.
  EXPECT_GT(took - written_at, SecondsToNs(0.25));
  EXPECT_LE(took - written_at, SecondsToNs(0.25) + 2 * kCycle);
  EXPECT_THAT(log.Lines("can_master"), Contains(HasSubstr("node 3: never heard from")));
}

TEST_F(DriveTest, AnSdoAbortFailsTheBringUpNamingNodeObjectAndCode) {
  SetUpBus("sdo_abort");
  node_->objects().erase({0x1000, 0});
  Start();
  plexus::testing::CapturedLog log;
  ASSERT_GE(CycleUntil([&] { return Phase() == msg::CIA402_PHASE_FAILED; }), 0);
  EXPECT_EQ(Status().fault_reason(), msg::CIA402_FAULT_BRING_UP);
  EXPECT_EQ(Status().fault_object(), 0x1000);
  EXPECT_EQ(Status().fault_code(), 0x06020000u);
  EXPECT_THAT(log.Lines("yaw"), Contains(HasSubstr("node 3 SDO upload 0x1000:00")));
  EXPECT_EQ(node_->machine().state(), DriveState::kSwitchOnDisabled);
}

// Each trigger: the reaction's log line names node, object and code, and the drive is out of
// Operation enabled (in Quick stop active, holding) within the deadline.
class SafetyTest : public DriveTest {
 protected:
  void ExpectSafeWithin(TimeNs deadline, msg::Cia402FaultReason reason) {
    const TimeNs took = CycleUntil(
        [&] {
          return Status().state() != msg::CIA402_OPERATION_ENABLED &&
                 Status().fault_reason() != msg::CIA402_FAULT_NONE;
        },
        deadline);
    ASSERT_GE(took, 0) << "not in a safe state within the deadline";
    EXPECT_EQ(Status().fault_reason(), reason);
    EXPECT_NE(node_->machine().state(), DriveState::kOperationEnabled);
  }
};

TEST_F(SafetyTest, AnEmcyQuickStopsHoldingPositionThenFaultResetAndReEnable) {
  SetUpBus("emcy");
  Start();
  EnableAndOperate();
  plexus::testing::CapturedLog log;
  node_->bus().Send(can::Frame::Standard(0x083, {0x11, 0x86, 0x21, 0, 0, 0, 0, 0}), now_ - kCycle);
  ExpectSafeWithin(SecondsToNs(0.05), msg::CIA402_FAULT_EMCY);
  EXPECT_EQ(node_->machine().state(), DriveState::kQuickStopActive);
  EXPECT_EQ(Status().fault_code(), 0x8611u);
  EXPECT_THAT(log.Lines("yaw"),
              Contains(AllOf(HasSubstr("node 3 EMCY 0x8611"), HasSubstr("0x6040 = 0x0002"),
                             HasSubstr("option 6"))));
  // Quick stop (bits 0-3 = 0b0010); option 6 is the one that holds position once stopped.
  EXPECT_EQ(node_->last_controlword() & 0x0F, 0x02);
  EXPECT_EQ(node_->object(0x605A, 0), 6u);
  FaultReset();
  ASSERT_GE(CycleUntil([&] { return Phase() == msg::CIA402_PHASE_READY; }), 0);
  EXPECT_EQ(node_->machine().state(), DriveState::kSwitchedOn);  // not enabled by the reset
  Enable(false);
  Cycle();
  Enable(true);
  ASSERT_GE(CycleUntil([&] { return Phase() == msg::CIA402_PHASE_OPERATING; }), 0);
}

TEST_F(SafetyTest, MalformedFramesOfTheNodeAreCountedLoggedAndChangeNothing) {
  SetUpBus("malformed");
  Start();
  EnableAndOperate();
  plexus::testing::CapturedLog log;
  // A fresh target every cycle, so that only the malformed frames could make the drive react.
  const auto cycle = [&] {
    Target(0.0);
    Cycle();
  };
  const struct {
    can::Frame frame;
    std::string logged;
  } kCases[] = {
      {can::Frame::Standard(0x083, {0x10, 0x43, 0x08}),
       "node 3: malformed frame on COB-ID 0x083 ignored: EMCY of node 3 has DLC 3, expected 8"},
      {can::Frame::Standard(0x703, {0x05, 0x00}),
       "node 3: malformed frame on COB-ID 0x703 ignored: heartbeat of node 3 has DLC 2, "
       "expected 1"},
      {can::Frame::Standard(0x183, {0x37}),
       "node 3: malformed frame on COB-ID 0x183 ignored: tpdo1 of 1 bytes, its map has 3"},
  };
  std::uint64_t count = 0;
  for (const auto& test : kCases) {
    SCOPED_TRACE(test.logged);
    node_->bus().Send(test.frame, now_);
    for (int i = 0; i < 3 && Status().malformed_frames() == count; ++i) cycle();
    EXPECT_EQ(Status().malformed_frames(), ++count);
    EXPECT_THAT(log.Lines("yaw"),
                Contains(AllOf(HasSubstr(test.logged),
                               HasSubstr("(" + std::to_string(count) + " malformed in all)"))));
  }
  // None of them was an EMCY, a boot-up or feedback: the drive goes on operating.
  for (int i = 0; i < 10; ++i) cycle();
  EXPECT_EQ(Phase(), msg::CIA402_PHASE_OPERATING) << Status().fault_text();
  EXPECT_EQ(Status().fault_reason(), msg::CIA402_FAULT_NONE);
  EXPECT_EQ(Status().malformed_frames(), count);
}

TEST_F(SafetyTest, ADriveFaultIsSaidWithTheStatusword) {
  SetUpBus("drive_fault");
  Start();
  EnableAndOperate();
  plexus::testing::CapturedLog log;
  node_->machine().RaiseFault();
  node_->machine().FaultReactionDone();
  ExpectSafeWithin(SecondsToNs(0.05), msg::CIA402_FAULT_DRIVE_FAULT);
  EXPECT_EQ(Status().fault_object(), 0x6041);
  EXPECT_THAT(log.Lines("yaw"), Contains(HasSubstr("node 3: drive fault: statusword 0x6041 = ")));
  node_->machine().ClearFaultCause();
  FaultReset();
  ASSERT_GE(CycleUntil([&] { return Phase() == msg::CIA402_PHASE_READY; }), 0);
  EXPECT_EQ(node_->machine().state(), DriveState::kSwitchedOn);
}

TEST_F(SafetyTest, AStaleCommandQuickStops) {
  SetUpBus("stale");
  ASSERT_TRUE(drive_.Set("command_timeout_ms", "50").ok());
  Start();
  EnableAndOperate();
  Target(36.0);
  plexus::testing::CapturedLog log;
  // No target after this one: stale after 50 ms, safe within the 50 ms deadline after that.
  ExpectSafeWithin(SecondsToNs(0.05 + 0.05), msg::CIA402_FAULT_STALE_COMMAND);
  EXPECT_EQ(Status().fault_object(), 0x607A);
  EXPECT_THAT(log.Lines("yaw"),
              Contains(HasSubstr("node 3: command stale: no new target (0x607A)")));
  EXPECT_EQ(node_->machine().state(), DriveState::kQuickStopActive);
}

TEST_F(SafetyTest, TheQuickStopInputHoldsTheSafeStateUntilItIsFalseAndAFaultResetFollows) {
  SetUpBus("quick_stop_input");
  Start();
  EnableAndOperate();
  plexus::testing::CapturedLog log;
  const auto quick_stop = [&](bool value) {
    msg::Flag flag;
    flag.value(value);
    drive_.SetTime(now_);
    drive_.Feed(drive().quick_stop(), flag);
  };
  quick_stop(false);  // a false level changes nothing
  for (int i = 0; i < 5; ++i) Cycle();
  ASSERT_EQ(Phase(), msg::CIA402_PHASE_OPERATING);
  quick_stop(true);
  ExpectSafeWithin(SecondsToNs(0.05), msg::CIA402_FAULT_QUICK_STOP_INPUT);
  EXPECT_EQ(node_->machine().state(), DriveState::kQuickStopActive);
  EXPECT_THAT(log.Lines("yaw"),
              Contains(HasSubstr("node 3: quick stop requested on input quick_stop")));
  // A reset while the input is still true is undone at once: the drive never leaves safety.
  FaultReset();
  for (int i = 0; i < 20; ++i) {
    Cycle();
    ASSERT_NE(node_->machine().state(), DriveState::kOperationEnabled);
  }
  EXPECT_EQ(Status().fault_reason(), msg::CIA402_FAULT_QUICK_STOP_INPUT);
  quick_stop(false);
  FaultReset();
  ASSERT_GE(CycleUntil([&] { return Phase() == msg::CIA402_PHASE_READY; }), 0);
  EXPECT_EQ(node_->machine().state(), DriveState::kSwitchedOn);  // enabling again is the operator's
}

TEST_F(SafetyTest, AQuickStopNotConfirmedInTimeDisablesVoltage) {
  SetUpBus("late");
  Start();
  EnableAndOperate();
  plexus::testing::CapturedLog log;
  // The node stops applying controlwords: the quick stop never shows.
  node_->machine().set_option(QuickStopOption::kQuickStopRampAndHold);
  node_->bus().Send(can::Frame::Standard(0x083, {0x10, 0x23, 0x03, 0, 0, 0, 0, 0}), now_ - kCycle);
  node_->IgnoreSdoRequests(0);
  // Freeze the node's state machine by making it ignore RPDOs: set a hold on its bus filters.
  const can::Filter only_sync[] = {{.id = 0x080, .mask = 0x7FF}, {.id = 0x000, .mask = 0x7FF}};
  ASSERT_TRUE(node_->bus().SetFilters(only_sync).ok());
  for (int i = 0; i < 8; ++i) Cycle();
  EXPECT_THAT(log.Lines("yaw"), Contains(HasSubstr("quick stop not confirmed within 50 ms")));
  EXPECT_EQ(Status().fault_reason(), msg::CIA402_FAULT_SAFE_STATE_LATE);
  EXPECT_EQ(Status().controlword() & 0x02, 0) << "disable voltage: bit 1 low";
}

TEST_F(SafetyTest, HeartbeatLossIsDetectedWithinOneAndAHalfConsumerTimes) {
  SetUpBus("heartbeat");
  Start();
  EnableAndOperate();
  plexus::testing::CapturedLog log;
  node_->set_beating(false);
  const TimeNs took = CycleUntil(
      [&] { return Status().fault_reason() == msg::CIA402_FAULT_HEARTBEAT; }, SecondsToNs(1));
  ASSERT_GE(took, 0);
  // The last heartbeat came at most one producer period (100 ms) before the silence: detected
  // within 1.5 consumer times (250 ms) of it whatever its phase, and not before a consumer time.
  EXPECT_LE(took + SecondsToNs(0.1), SecondsToNs(0.25 * 1.5)) << "detected after " << took;
  EXPECT_GE(took, SecondsToNs(0.25 - 0.1)) << "detected after " << took;
  EXPECT_THAT(log.Lines("can_master"), Contains(HasSubstr("node 3: no heartbeat for")));
  EXPECT_THAT(log.Lines("yaw"), Contains(HasSubstr("0x6040 = 0x0002")));
  const msg::CanopenBusHealth& health = master_.Latest(master().health());
  ASSERT_EQ(health.node_count(), 1);
  EXPECT_EQ(health.nodes()[0].heartbeat(), msg::CANOPEN_HEARTBEAT_TIMED_OUT);
  // Back, then fault reset: the node is brought up again from NMT reset.
  node_->set_beating(true);
  FaultReset();
  BringUp();
}

TEST_F(SafetyTest, BusOffRestartVerifiesAgainAndNothingMovesBeforeReEnable) {
  // The master's controller goes bus-off at 1.5 s; the master asks for a restart 100 ms later.
  SetUpBus("bus_off", "?bus_off_at=1.5");
  Start();
  EnableAndOperate();
  ASSERT_LT(now_, SecondsToNs(1.5)) << "bring-up took too long for the scheduled bus-off";
  plexus::testing::CapturedLog log;
  const std::uint64_t resets_before = node_->sdo_requests();
  ASSERT_GE(CycleUntil([&] { return Status().fault_reason() == msg::CIA402_FAULT_BUS_OFF; }), 0);
  EXPECT_THAT(log.Lines("yaw"), Contains(HasSubstr("node 3: bus virtual:bus_off")));
  ASSERT_GE(CycleUntil([&] { return Phase() == msg::CIA402_PHASE_READY; }), 0);
  EXPECT_GT(static_cast<std::uint64_t>(node_->sdo_requests()), resets_before)
      << "the node was verified again";
  EXPECT_EQ(master_.Latest(master().health()).generation(), 1u);
  // The enable input is still true from before: that is no new command.
  for (int i = 0; i < 20; ++i) Cycle();
  EXPECT_EQ(node_->machine().state(), DriveState::kSwitchedOn);
  Enable(false);
  Cycle();
  Enable(true);
  ASSERT_GE(CycleUntil([&] { return Phase() == msg::CIA402_PHASE_OPERATING; }), 0);
}

// ---- Profile modes. ----

TEST_F(DriveTest, ProfilePositionWritesTheProfileInDriveUnitsAndReadsItBack) {
  SetUpBus("pp_profile");
  ASSERT_TRUE(drive_.Set("mode", "profile_position").ok());
  ASSERT_TRUE(drive_.Set("profile_velocity", "60").ok());
  ASSERT_TRUE(drive_.Set("profile_acceleration", "1000").ok());
  ASSERT_TRUE(drive_.Set("profile_deceleration", "500").ok());
  Start();
  BringUp();
  const DriveUnits units({.encoder_lines = 500, .gear_ratio = 3.7, .slow_loop_s = 0.001});
  EXPECT_EQ(node_->object(0x6060, 0), 1u);
  EXPECT_EQ(node_->object(0x6081, 0), 80828u);  // 60 deg/s: 10 rpm at the output, 16.16
  EXPECT_EQ(node_->object(0x6083, 0), units.AccelerationToDrive(1000.0));
  EXPECT_EQ(node_->object(0x6084, 0), units.AccelerationToDrive(500.0));
  EXPECT_EQ(node_->object(0x6084, 0), 674u);  // 500 deg/s^2 = 673.6 units, rounded
}

TEST_F(DriveTest, ProfileVelocityWritesTheRampsButNotTheProfileVelocity) {
  SetUpBus("pv_profile");
  ASSERT_TRUE(drive_.Set("mode", "profile_velocity").ok());
  ASSERT_TRUE(drive_.Set("profile_acceleration", "200").ok());
  Start();
  BringUp();
  EXPECT_EQ(node_->object(0x6060, 0), 3u);
  EXPECT_EQ(node_->object(0x6083, 0), 269u);  // 200 deg/s^2 = 269.4 units
  EXPECT_EQ(node_->object(0x6084, 0), 135u);  // the default 100 deg/s^2
  EXPECT_FALSE(node_->objects().contains({0x6081, 0})) << "0x6081 is profile position's";
}

TEST_F(DriveTest, CspWritesNoProfile) {
  SetUpBus("csp_profile");
  Start();
  BringUp();
  for (std::uint16_t index : {0x6081, 0x6083, 0x6084}) {
    EXPECT_FALSE(node_->objects().contains({index, 0})) << std::hex << index;
  }
}

TEST_F(DriveTest, AProfileValueReadBackOtherwiseFailsTheBringUpNamingNodeObjectAndValue) {
  SetUpBus("pp_read_back");
  ASSERT_TRUE(drive_.Set("mode", "profile_position").ok());
  Start();
  plexus::testing::CapturedLog log;
  // A drive that caps the acceleration it is given: the read-back shows it.
  const TimeNs took = CycleUntil([&] {
    if (node_->objects().contains({0x6083, 0})) node_->objects()[{0x6083, 0}] = 100;
    return Phase() == msg::CIA402_PHASE_FAILED || Phase() == msg::CIA402_PHASE_READY;
  });
  ASSERT_GE(took, 0);
  EXPECT_EQ(Phase(), msg::CIA402_PHASE_FAILED);
  EXPECT_EQ(Status().fault_object(), 0x6083);
  EXPECT_EQ(Status().fault_code(), 100u);
  EXPECT_THAT(log.Lines("yaw"),
              Contains(HasSubstr("node 3: 0x6083:00 reads back as 100, expected 135")));
}

// Profile position: a new target goes out with bits 4 and 5, bit 4 held until the drive sets
// bit 12, then cleared; the next target waits for bit 12 to fall.
TEST_F(DriveTest, ProfilePositionHandsEachTargetOverByTheSetpointHandshake) {
  SetUpBus("pp_handshake");
  ASSERT_TRUE(drive_.Set("mode", "profile_position").ok());
  ASSERT_TRUE(drive_.Set("command_timeout_ms", "0").ok());
  Start();
  node_->set_position(740);
  EnableAndOperate();
  EXPECT_EQ(node_->last_target(), 740) << "enabled holding where it is";
  EXPECT_EQ(node_->last_controlword() & 0x0030, 0) << "no set-point before a target";

  node_->set_acknowledge_setpoints(false);
  Target(90.0);
  for (int i = 0; i < 5; ++i) {
    Cycle();
    if (i == 0) continue;  // the RPDO of the first step reaches the node in the next
    EXPECT_EQ(node_->last_controlword() & 0x003F, 0x003F) << "bits 4 and 5 held, cycle " << i;
    EXPECT_EQ(node_->last_target(), 1850);
  }
  Target(36.0);  // while the first is not acknowledged: it waits
  Cycle();
  Cycle();
  EXPECT_EQ(node_->last_target(), 1850);
  node_->set_acknowledge_setpoints(true);
  ASSERT_GE(CycleUntil([&] { return (node_->last_controlword() & 0x0010) == 0; }), 0);
  EXPECT_EQ(node_->last_target(), 1850) << "bit 4 falls with the acknowledged target";
  // Bit 12 falls with bit 4; then the waiting target goes out.
  ASSERT_GE(CycleUntil([&] { return node_->last_target() == 740; }, SecondsToNs(0.1)), 0);
  EXPECT_EQ(node_->last_controlword() & 0x0030, 0x0030);
  ASSERT_GE(CycleUntil([&] { return (node_->last_controlword() & 0x0010) == 0; }), 0);
  EXPECT_EQ(Status().fault_reason(), msg::CIA402_FAULT_NONE);
}

TEST_F(DriveTest, AProfilePositionSetpointNeverAcknowledgedIsAFaultNamingBit12) {
  SetUpBus("pp_no_ack");
  ASSERT_TRUE(drive_.Set("mode", "profile_position").ok());
  ASSERT_TRUE(drive_.Set("command_timeout_ms", "0").ok());
  ASSERT_TRUE(drive_.Set("transition_timeout_ms", "100").ok());
  Start();
  EnableAndOperate();
  node_->set_acknowledge_setpoints(false);
  plexus::testing::CapturedLog log;
  Target(10.0);
  const TimeNs took = CycleUntil([&] { return Status().fault_reason() != msg::CIA402_FAULT_NONE; });
  ASSERT_GE(took, 0);
  EXPECT_GT(took, SecondsToNs(0.1));
  EXPECT_LE(took, SecondsToNs(0.1) + 2 * kCycle);
  EXPECT_EQ(Status().fault_reason(), msg::CIA402_FAULT_BRING_UP);
  EXPECT_EQ(Status().fault_object(), 0x6041);
  EXPECT_THAT(log.Lines("yaw"),
              Contains(HasSubstr("node 3: profile position set-point 206 (0x607A) not "
                                 "acknowledged within 100 ms")));
}

TEST_F(DriveTest, TargetReachedIsBit10OnceTheDriveHasTheLatestTarget) {
  SetUpBus("pp_reached");
  ASSERT_TRUE(drive_.Set("mode", "profile_position").ok());
  ASSERT_TRUE(drive_.Set("command_timeout_ms", "0").ok());
  Start();
  EnableAndOperate();
  node_->set_statusword_bits(0x0400);  // a drive that reports every target reached at once
  Cycle();
  Cycle();
  EXPECT_TRUE(Status().target_reached()) << "at the hold position";
  Target(45.0);
  Cycle();
  EXPECT_FALSE(Status().target_reached()) << "the drive has not got the new target yet";
  ASSERT_GE(CycleUntil([&] { return Status().target_reached(); }), 0);
  EXPECT_EQ(node_->last_target(), 925);
  node_->set_statusword_bits(0);
  Cycle();
  Cycle();
  EXPECT_FALSE(Status().target_reached());
}

TEST_F(DriveTest, TargetReachedIsFalseInCspWhateverBit10Says) {
  SetUpBus("csp_reached");
  Start();
  EnableAndOperate();
  node_->set_statusword_bits(0x0400);
  Cycle();
  Cycle();
  EXPECT_FALSE(Status().target_reached());
}

TEST_F(DriveTest, ProfileVelocityTargetReachedWaitsForTheNewTargetsFeedback) {
  SetUpBus("pv_reached");
  ASSERT_TRUE(drive_.Set("mode", "profile_velocity").ok());
  ASSERT_TRUE(drive_.Set("command_timeout_ms", "0").ok());
  Start();
  EnableAndOperate();
  node_->set_statusword_bits(0x0400);
  Cycle();
  Cycle();
  EXPECT_TRUE(Status().target_reached());
  Target(60.0);
  Cycle();
  EXPECT_FALSE(Status().target_reached()) << "bit 10 of the statusword is about the old target";
  Cycle();
  Cycle();
  EXPECT_TRUE(Status().target_reached());
  EXPECT_EQ(node_->last_target(), 80828);
}

TEST(DriveParameters, AProfileValueThatDoesNotFitItsObjectOrRoundsToZeroIsRefused) {
  ComponentHarness drive(std::make_unique<Cia402Drive>(), "yaw");
  ASSERT_TRUE(drive.Set("bus", "virtual:profile_params").ok());
  ASSERT_TRUE(drive.Set("node_id", "3").ok());
  ASSERT_TRUE(drive.Set("encoder_lines", "500").ok());
  ASSERT_TRUE(drive.Set("gear_ratio", "3.7").ok());
  ASSERT_TRUE(drive.Set("mode", "profile_position").ok());
  ASSERT_TRUE(drive.Set("profile_velocity", "4e6").ok());
  const auto check = [&] { return drive.component<Cia402Drive>().CheckParameters().message(); };
  EXPECT_EQ(check(),
            "profile_velocity 4e+06 deg/s does not fit 0x6081 (UNSIGNED32) in the drive's units: "
            "at most 3.18824e+06 deg/s with encoder_lines 500, gear_ratio 3.7, slow_loop_ms 1");
  ASSERT_TRUE(drive.Set("profile_velocity", "30").ok());
  ASSERT_TRUE(drive.Set("profile_deceleration", "0.0001").ok());
  EXPECT_EQ(check(),
            "profile_deceleration 0.0001 deg/s^2 is 0 in the drive's units (0x6084: 1 unit is "
            "0.742319 deg/s^2 here), and the drive would not move; at least 0.37116 deg/s^2");
  // Outside the profile modes the values are not used, so not refused.
  ASSERT_TRUE(drive.Set("mode", "csp").ok());
  EXPECT_TRUE(drive.component<Cia402Drive>().CheckParameters().ok());
  ASSERT_TRUE(drive.Set("mode", "profile_velocity").ok());
  EXPECT_THAT(check(), ::testing::StartsWith("profile_deceleration 0.0001 deg/s^2 is 0"));
  ASSERT_TRUE(drive.Set("profile_deceleration", "100").ok());
  ASSERT_TRUE(drive.Set("profile_velocity", "4e6").ok());
  EXPECT_TRUE(drive.component<Cia402Drive>().CheckParameters().ok())
      << "profile velocity is profile position's only";
  EXPECT_FALSE(drive.Set("profile_acceleration", "-1").ok()) << "the declared range";
}

// ---- auto_enable and the enable input. ----

TEST_F(DriveTest, AutoEnableEnablesOnceWhenTheEnableInputHasSaidNothing) {
  SetUpBus("auto_enable_alone");
  ASSERT_TRUE(drive_.Set("auto_enable", "true").ok());
  Start();
  ASSERT_GE(CycleUntil([&] { return Phase() == msg::CIA402_PHASE_OPERATING; }), 0);
  // A later false on enable disables, as always; a rising edge enables again.
  Enable(false);
  ASSERT_GE(CycleUntil([&] { return Phase() == msg::CIA402_PHASE_READY; }), 0);
  Enable(true);
  ASSERT_GE(CycleUntil([&] { return Phase() == msg::CIA402_PHASE_OPERATING; }), 0);
}

TEST_F(DriveTest, AnEnableInputHoldingFalseWinsOverAutoEnable) {
  SetUpBus("auto_enable_held");
  ASSERT_TRUE(drive_.Set("auto_enable", "true").ok());
  Start();
  Enable(false);  // before the bring-up ends: an operator holds the drive
  BringUp();
  for (int i = 0; i < 20; ++i) Cycle();
  EXPECT_EQ(Phase(), msg::CIA402_PHASE_READY);
  EXPECT_EQ(node_->machine().state(), DriveState::kSwitchedOn);
  Enable(true);
  ASSERT_GE(CycleUntil([&] { return Phase() == msg::CIA402_PHASE_OPERATING; }), 0);
}

// Leaving Quick stop active for Switched on must not pass through Operation enabled (16, then
// 5): for a cycle the drive would follow a target without an enable.
TEST_F(SafetyTest, AFaultResetFromQuickStopGoesBySwitchOnDisabledNeverOperationEnabled) {
  SetUpBus("reset_path");
  Start();
  EnableAndOperate();
  node_->bus().Send(can::Frame::Standard(0x083, {0x11, 0x86, 0x21, 0, 0, 0, 0, 0}), now_ - kCycle);
  ExpectSafeWithin(SecondsToNs(0.05), msg::CIA402_FAULT_EMCY);
  ASSERT_EQ(node_->machine().state(), DriveState::kQuickStopActive);
  FaultReset();
  bool disabled_on_the_way = false;
  const TimeNs took = CycleUntil([&] {
    EXPECT_NE(node_->machine().state(), DriveState::kOperationEnabled);
    disabled_on_the_way |= node_->machine().state() == DriveState::kSwitchOnDisabled;
    return Phase() == msg::CIA402_PHASE_READY;
  });
  ASSERT_GE(took, 0);
  EXPECT_TRUE(disabled_on_the_way);
  EXPECT_EQ(node_->machine().state(), DriveState::kSwitchedOn);
}

TEST_F(DriveTest, StepAllocatesNothingThroughProfilePositionHandshakes) {
  SetUpBus("pp_alloc");
  ASSERT_TRUE(drive_.Set("mode", "profile_position").ok());
  ASSERT_TRUE(drive_.Set("command_timeout_ms", "0").ok());
  Start();
  EnableAndOperate();
  std::uint64_t allocations = 0;
  int setpoints = 0;
  for (int i = 0; i < 200; ++i) {
    if (i % 10 == 0) Target(i);
    allocations += Cycle().drive;
    if (node_->last_controlword() & 0x0010) ++setpoints;
  }
  EXPECT_EQ(allocations, 0u);
  EXPECT_GE(setpoints, 20) << "bit 4 high in at least one cycle of each of the 20 handshakes";
  EXPECT_EQ(Phase(), msg::CIA402_PHASE_OPERATING);
}

TEST_F(DriveTest, StepAllocatesNothingWhileOperating) {
  SetUpBus("alloc");
  Start();
  EnableAndOperate();
  std::uint64_t allocations = 0;
  std::uint64_t master_allocations = 0;
  for (int i = 0; i < 200; ++i) {
    Target(0.1 * i);
    const Allocations counted = Cycle();
    master_allocations += counted.master;
    allocations += counted.drive;
  }
  EXPECT_EQ(master_allocations, 0u);
  EXPECT_EQ(allocations, 0u);
  // Among the frames those steps handled: a heartbeat every 100 ms, each decoded by the drive.
  EXPECT_GE(master_.Latest(master().health()).nodes()[0].heartbeats(), 20u);
  EXPECT_EQ(Phase(), msg::CIA402_PHASE_OPERATING);
}

}  // namespace
}  // namespace plexus::canopen
