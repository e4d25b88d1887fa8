// canopen/SimulatedIposDrive through the SDK's harness, in lockstep with a master endpoint on the
// same virtual bus: boot-up, an SDO answer, motion shown on the true-position output, injected
// faults from its parameters, a bad URL, and no allocation in Step(); two simulators sharing one
// cannelloni tunnel's port.
#include "canopen/ipos_sim/simulated_ipos_drive.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <chrono>
#include <memory>
#include <thread>
#include <vector>

#include "plexus/can/open.h"
#include "plexus/canopen/sdo.h"
#include "plexus/testing/allocation_counter.h"
#include "plexus/testing/captured_log.h"
#include "plexus/testing/component_harness.h"
#include "support/udp_ports.h"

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

// Two simulators on one cannelloni URL, as a plant graph behind a tunnel has them: the tunnel can
// listen on its UDP port only once, so they share one endpoint (a second one would fail with
// "address already in use"), and each still answers the peer for its own node. On the wall
// clock (a real socket): waits for each answer, at most 10 s.
TEST(SimulatedIposDriveSharedEndpoint, TwoNodesOnOneTunnelEachAnswerForTheirNode) {
  const auto [peer_port, drives_port] = testing::FreeUdpPorts();
  const auto tunnel = [](int remote, int local) {
    return "cannelloni:udp://127.0.0.1:" + std::to_string(remote) +
           "?local=" + std::to_string(local);
  };
  ComponentHarness one(std::make_unique<SimulatedIposDrive>());
  ComponentHarness two(std::make_unique<SimulatedIposDrive>());
  for (auto [harness, node] : {std::pair{&one, "1"}, std::pair{&two, "2"}}) {
    ASSERT_TRUE(harness->Set("bus", tunnel(peer_port, drives_port)).ok());
    ASSERT_TRUE(harness->Set("node", node).ok());
    const Status started = harness->Start();
    ASSERT_TRUE(started.ok()) << started.message();
  }
  auto peer = can::OpenBus(tunnel(drives_port, peer_port));
  ASSERT_TRUE(peer.ok()) << peer.message();

  TimeNs now = 0;
  // Steps both until the peer has received `expected`, or 10 s have passed.
  const auto wait_for = [&](const Frame& expected) {
    const auto give_up = std::chrono::steady_clock::now() + std::chrono::seconds(10);
    while (std::chrono::steady_clock::now() < give_up) {
      now += kMs;
      EXPECT_EQ(one.Step(now), StepResult::kOk);
      EXPECT_EQ(two.Step(now), StepResult::kOk);
      while (std::optional<Frame> frame = (*peer)->Receive(now)) {
        if (*frame == expected) return true;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
    return false;
  };
  EXPECT_TRUE(wait_for(Frame::Standard(0x702, {0x00})));  // node 2's boot-up
  for (const std::uint32_t node : {1u, 2u}) {
    ASSERT_EQ((*peer)->Send(canopen::EncodeSdoFrame(0x600 + node, 0x40, 0x1018, 4, 0), now),
              can::SendResult::kQueued);
    EXPECT_TRUE(wait_for(canopen::EncodeSdoFrame(0x580 + node, 0x43, 0x1018, 4, node)))
        << "node " << node << "'s serial number";
  }
}

}  // namespace
}  // namespace plexus::ipos_sim
