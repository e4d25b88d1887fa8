// canopen/Master on a virtual bus in lockstep (master.h): SYNC every step, frames to their
// node's inbox, a node never heard from, a bus URL that does not open, no allocation in Step().
#include "canopen/master/master.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <memory>

#include "plexus/can/open.h"
#include "plexus/testing/allocation_counter.h"
#include "plexus/testing/captured_log.h"
#include "plexus/testing/component_harness.h"

namespace plexus::canopen {
namespace {

using plexus::testing::ComponentHarness;
using ::testing::Contains;
using ::testing::ElementsAre;
using ::testing::HasSubstr;

constexpr TimeNs kCycle = 10'000'000;

TEST(Master, SendsSyncEveryStepAndRoutesFramesToTheirNode) {
  std::unique_ptr<can::Bus> node = std::move(*can::OpenBus("virtual:master_route"));
  ComponentHarness harness(std::make_unique<Master>(), "can_master");
  ASSERT_TRUE(harness.Set("bus", "virtual:master_route").ok());
  ASSERT_TRUE(harness.Start().ok());
  std::shared_ptr<Network> network = Network::Get("virtual:master_route");
  NodeLink* link = *network->Attach(2, "drive", {});
  Master& master = harness.component<Master>();

  plexus::testing::CapturedLog log;
  harness.Step(0);
  EXPECT_EQ(node->Receive(0)->id, 0x080u);
  node->Send(can::Frame::Standard(0x182, {1, 2}), 0);  // TPDO1 of node 2
  node->Send(can::Frame::Standard(0x585, {0x60}), 0);  // node 5 is not attached
  node->Send(can::Frame::Standard(0x202, {0}), 0);     // an RPDO: not a node's frame
  harness.Step(kCycle);
  EXPECT_EQ(link->Pop()->id, 0x182u);
  EXPECT_FALSE(link->Pop().has_value());
  EXPECT_EQ(harness.Latest(master.health()).unrouted_frames(), 2u);
  EXPECT_THAT(log.Lines("can_master"),
              ElementsAre(HasSubstr("bus virtual:master_route: a frame on COB-ID 0x585 (DLC 1) "
                                    "is for no node of this master")));
  EXPECT_EQ(harness.Latest(master.sync()).count(), 2u);
  EXPECT_TRUE(harness.Latest(master.sync()).sent());
  network->Detach(2);
}

TEST(Master, ANodeNeverHeardFromIsAFault) {
  ComponentHarness harness(std::make_unique<Master>(), "can_master");
  ASSERT_TRUE(harness.Set("bus", "virtual:master_silent").ok());
  std::shared_ptr<Network> network = Network::Get("virtual:master_silent");
  NodeLink* link = *network->Attach(7, "drive", {.heartbeat_consumer_time = 100'000'000});
  ASSERT_TRUE(harness.Start().ok());
  plexus::testing::CapturedLog log;
  TimeNs detected = -1;
  for (TimeNs now = 0; now <= 300'000'000 && detected < 0; now += kCycle) {
    harness.Step(now);
    if (link->heartbeat() == HeartbeatHealth::kNeverHeard) detected = now;
  }
  EXPECT_GE(detected, 100'000'000);
  EXPECT_LE(detected, 150'000'000);
  EXPECT_THAT(log.Lines("can_master"), Contains(HasSubstr("node 7: never heard from")));
  const msg::CanopenBusHealth& health = harness.Latest(harness.component<Master>().health());
  ASSERT_EQ(health.node_count(), 1);
  EXPECT_EQ(health.nodes()[0].node(), 7);
  EXPECT_EQ(health.nodes()[0].heartbeat(), msg::CANOPEN_HEARTBEAT_NEVER_HEARD);
  network->Detach(7);
}

TEST(Master, ABusThatDoesNotOpenIsRefusedAtConfigureNamingTheUrl) {
  ComponentHarness harness(std::make_unique<Master>(), "can_master");
  ASSERT_TRUE(harness.Set("bus", "nosuch:bus").ok());
  const Status status = harness.Start();
  EXPECT_FALSE(status.ok());
  EXPECT_THAT(status.message(), HasSubstr("nosuch:bus"));
}

TEST(Master, ClaimsTheMasterOfItsBus) {
  ComponentHarness master(std::make_unique<Master>(), "can_master");
  ASSERT_TRUE(master.Set("bus", "virtual:claimed?record=out.log").ok());
  const std::vector<Claim> claims = master.component<Master>().Claims();
  ASSERT_EQ(claims.size(), 1u);
  EXPECT_EQ(claims[0].resource, "CANopen master of virtual:claimed");
  EXPECT_EQ(claims[0].parameter, "bus");
}

TEST(Master, StepAllocatesNothing) {
  std::unique_ptr<can::Bus> node = std::move(*can::OpenBus("virtual:master_alloc"));
  ComponentHarness harness(std::make_unique<Master>(), "can_master");
  ASSERT_TRUE(harness.Set("bus", "virtual:master_alloc").ok());
  std::shared_ptr<Network> network = Network::Get("virtual:master_alloc");
  NodeLink* link = *network->Attach(1, "drive", {.heartbeat_consumer_time = 250'000'000});
  ASSERT_TRUE(harness.Start().ok());
  std::uint64_t allocations = 0;
  for (int i = 0; i < 300; ++i) {
    const TimeNs now = i * kCycle;
    while (node->Receive(now)) {
    }
    node->Send(can::Frame::Standard(0x181, {0x37, 0x00}), now);
    if (i % 10 == 0) node->Send(can::Frame::Standard(0x701, {0x05}), now);
    const plexus::testing::AllocationScope scope;
    harness.Step(now);
    allocations += scope.allocations();
    while (link->Pop()) {
    }
  }
  EXPECT_EQ(allocations, 0u);
  EXPECT_EQ(link->heartbeat(), HeartbeatHealth::kAlive);
  network->Detach(1);
}

}  // namespace
}  // namespace plexus::canopen
