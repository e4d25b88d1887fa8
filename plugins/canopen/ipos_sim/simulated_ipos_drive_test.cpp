// canopen/SimulatedIposDrive through the SDK's harness, in lockstep with a master endpoint on the
// same virtual bus: boot-up, an SDO answer, motion shown on the true-position output, injected
// faults from its parameters, a bad URL, and no allocation in Step().
#include "canopen/ipos_sim/simulated_ipos_drive.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <memory>
#include <vector>

#include "plexus/can/open.h"
#include "plexus/canopen/sdo.h"
#include "plexus/testing/allocation_counter.h"
#include "plexus/testing/captured_log.h"
#include "plexus/testing/component_harness.h"

namespace plexus::ipos_sim {
namespace {

using can::Frame;
using ::testing::AllOf;
using testing::ComponentHarness;
using ::testing::ElementsAre;
using ::testing::HasSubstr;

constexpr TimeNs kMs = 1'000'000;

class SimulatedIposDriveTest : public ::testing::Test {
 protected:
  void Start(const std::vector<std::pair<std::string, std::string>>& parameters = {}) {
    ASSERT_TRUE(harness_.Set("bus", "virtual:drive_test").ok());
    ASSERT_TRUE(harness_.Set("node", "3").ok());
    for (const auto& [name, value] : parameters) ASSERT_TRUE(harness_.Set(name, value).ok());
    ASSERT_TRUE(harness_.Start().ok());
    auto master = can::OpenBus("virtual:drive_test");
    ASSERT_TRUE(master.ok());
    master_ = *std::move(master);
  }
  // Steps the drive at 1 kHz up to `until`, collecting what the master receives.
  std::vector<Frame> RunUntil(TimeNs until) {
    std::vector<Frame> received;
    for (; now_ <= until; now_ += kMs) {
      EXPECT_EQ(harness_.Step(now_), StepResult::kOk);
      while (std::optional<Frame> frame = master_->Receive(now_)) received.push_back(*frame);
    }
    return received;
  }
  void Send(const Frame& frame) { ASSERT_EQ(master_->Send(frame, now_), can::SendResult::kQueued); }
  double Position() { return harness_.Latest<msg::Scalar>("position").value(); }

  ComponentHarness harness_{std::make_unique<SimulatedIposDrive>()};
  std::unique_ptr<can::Bus> master_;
  TimeNs now_ = 0;
};

TEST_F(SimulatedIposDriveTest, BootsAndAnswersAnSdoUpload) {
  Start();
  std::vector<Frame> frames = RunUntil(0);
  ASSERT_EQ(frames.size(), 1u);
  EXPECT_EQ(frames[0], Frame::Standard(0x703, {0x00}));
  Send(canopen::EncodeSdoFrame(0x603, 0x40, 0x1018, 4, 0));  // serial number: the node id
  frames = RunUntil(now_);
  ASSERT_EQ(frames.size(), 1u);
  EXPECT_EQ(frames[0], canopen::EncodeSdoFrame(0x583, 0x43, 0x1018, 4, 3));
}

TEST_F(SimulatedIposDriveTest, MovesInCyclicSynchronousVelocityAndReportsTheTruePosition) {
  Start({{"gear_ratio", "1"}, {"encoder_lines", "1000"}});
  RunUntil(0);
  for (const Frame& frame :
       {canopen::EncodeSdoFrame(0x603, 0x2F, 0x6060, 0, 9), Frame::Standard(0x000, {0x01, 0x03}),
        Frame::Standard(0x203, {0x06, 0}), Frame::Standard(0x203, {0x07, 0}),
        Frame::Standard(0x203, {0x0F, 0})}) {
    Send(frame);
    RunUntil(now_ + kMs);
  }
  // 10 rpm = 60 deg/s: 4000 increments per revolution, 1 ms samples, 16.16.
  const std::int32_t iu = 10 * 4000 * 65536LL / 60 / 1000;  // about 10 rpm, truncated
  Frame target = Frame::Standard(0x503, {0x0F, 0x00});
  target.dlc = 6;
  for (int i = 0; i < 4; ++i) target.data[2 + i] = static_cast<std::uint8_t>(iu >> (8 * i));
  Send(target);
  const double before = Position();
  RunUntil(now_ + 1000 * kMs);
  const double rpm = iu / (4000.0 / 60 / 1000 * 65536);
  // One second at `rpm`, less the lag's 1/a seconds of it.
  EXPECT_NEAR(Position() - before, 6 * rpm * (1.0 - 1.0 / 54.89), 0.05);
  EXPECT_NEAR(harness_.Latest<msg::Scalar>("velocity").value(), rpm, 1e-6);
}

TEST_F(SimulatedIposDriveTest, MalformedFramesAreLoggedNamingNodeCobIdAndObject) {
  Start();
  RunUntil(0);
  plexus::testing::CapturedLog log;
  Frame short_request = canopen::EncodeSdoFrame(0x603, 0x40, 0x1000, 0, 0);
  short_request.dlc = 7;
  Send(short_request);
  RunUntil(now_);
  Send(canopen::EncodeSdoFrame(0x603, 0xE0, 0x1000, 0, 0));  // command specifier 7
  RunUntil(now_);
  EXPECT_THAT(log.Lines(),
              ElementsAre(AllOf(HasSubstr("node 3: wrong DLC on COB-ID 0x603 (SDO request)"),
                                HasSubstr("DLC 7, byte 7 (1 malformed frames in all)")),
                          AllOf(HasSubstr("node 3: SDO protocol error on COB-ID 0x603"),
                                HasSubstr("object 0x1000:0, abort 0x05040001"),
                                HasSubstr("(2 malformed frames in all)"))));
}

TEST_F(SimulatedIposDriveTest, InjectsItsFaultsFromTheFirstStep) {
  now_ = 5000 * kMs;  // the graph's clock need not start at 0
  // fault_code 29440 is 0x7300, sensor error.
  Start({{"fault_at", "0.05"},
         {"fault_code", "29440"},
         {"heartbeat_ms", "20"},
         {"silent_at", "0.1"}});
  std::vector<Frame> frames = RunUntil(now_ + 200 * kMs);
  int beats = 0;
  bool emcy = false;
  for (const Frame& frame : frames) {
    if (frame.id == 0x703 && frame.dlc == 1 && frame.data[0] == 0x7F) ++beats;
    if (frame.id == 0x083) {
      EXPECT_EQ(frame, Frame::Standard(0x083, {0x00, 0x73, 0x01, 0, 0, 0, 0, 0}));
      emcy = true;
    }
  }
  EXPECT_TRUE(emcy);
  EXPECT_EQ(beats, 4);  // at 20, 40, 60, 80 ms; silent from 100 ms
}

TEST_F(SimulatedIposDriveTest, ABadBusUrlIsRefusedAtConfigureWithTheUrl) {
  ASSERT_TRUE(harness_.Set("bus", "nonsense:thing").ok());
  const Status status = harness_.Start();
  EXPECT_FALSE(status.ok());
  EXPECT_NE(status.message().find("nonsense:thing"), std::string::npos) << status.message();
}

TEST(SimulatedIposDriveClaims, ClaimsASimulatedNodeDistinctFromTheDrivesNode) {
  ComponentHarness harness(std::make_unique<SimulatedIposDrive>());
  ASSERT_TRUE(harness.Set("bus", "virtual:neck?drop=0.1").ok());
  ASSERT_TRUE(harness.Set("node", "2").ok());
  const std::vector<Claim> claims = harness.component<SimulatedIposDrive>().Claims();
  ASSERT_EQ(claims.size(), 1u);
  EXPECT_EQ(claims[0].resource, "simulated CAN node 2 on virtual:neck");
  EXPECT_EQ(claims[0].parameter, "node");
}

TEST_F(SimulatedIposDriveTest, StepAllocatesNothing) {
  Start({{"heartbeat_ms", "10"}});
  RunUntil(10 * kMs);
  Send(Frame::Standard(0x000, {0x01, 0x03}));
  testing::AllocationScope scope;
  for (int i = 0; i < 500; ++i) {
    Send(Frame::Standard(0x080, {}));
    Send(canopen::EncodeSdoFrame(0x603, 0x40, 0x6041, 0, 0));
    EXPECT_EQ(harness_.Step(now_ += kMs), StepResult::kOk);
    while (master_->Receive(now_)) {
    }
  }
  EXPECT_EQ(scope.allocations(), 0u);
}

}  // namespace
}  // namespace plexus::ipos_sim
