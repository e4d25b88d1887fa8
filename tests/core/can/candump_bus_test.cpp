#include "can/candump_bus.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>

#include "plexus/can/open.h"
#include "plexus/testing/allocation_counter.h"
#include "support/files.h"

namespace plexus::can {
namespace {

constexpr TimeNs kMs = 1'000'000;

void Write(const std::string& path, const std::string& text) { std::ofstream(path) << text; }

std::unique_ptr<Bus> Open(const std::string& url) {
  Result<std::unique_ptr<Bus>> bus = OpenBus(url);
  EXPECT_TRUE(bus.ok()) << bus.message();
  return bus.ok() ? *std::move(bus) : nullptr;
}

TEST(CandumpBus, ReplaysByTheLogsTimestampsAgainstGraphTime) {
  testing::TemporaryDirectory directory;
  Write(directory / "in.log",
        "(1700000000.000000) can0 080#\n"
        "\n"
        "# a comment\n"
        "(1700000000.010000) can0 181#0102\n"
        "(1700000000.500000) can0 701#05\n");
  auto bus = Open("candump:" + directory / "in.log");
  const TimeNs origin = 100 * kMs;  // the first call's time
  std::optional<Frame> frame = bus->Receive(origin);
  ASSERT_TRUE(frame.has_value());
  EXPECT_EQ(*frame, Frame::Standard(0x080, {}));
  EXPECT_EQ(frame->timestamp_ns, origin);
  EXPECT_FALSE(bus->Receive(origin + 10 * kMs - 1).has_value());
  frame = bus->Receive(origin + 10 * kMs);
  ASSERT_TRUE(frame.has_value());
  EXPECT_EQ(*frame, Frame::Standard(0x181, {1, 2}));
  EXPECT_EQ(frame->timestamp_ns, origin + 10 * kMs);
  EXPECT_FALSE(bus->Receive(origin + 499 * kMs).has_value());
  EXPECT_TRUE(bus->Receive(origin + 500 * kMs).has_value());
  EXPECT_EQ(bus->counters().rx_frames, 3u);
  EXPECT_EQ(bus->Send(Frame::Standard(0x601, {0x40}), origin), SendResult::kQueued);
  EXPECT_EQ(bus->counters().tx_frames, 1u);
}

TEST(CandumpBus, ErrorFramesInTheLogDriveTheBusState) {
  testing::TemporaryDirectory directory;
  Write(directory / "in.log",
        "(0000000000.000000) can0 20000204#0020000000008000\n"
        "(0000000001.000000) can0 20000040#0000000000000000\n"
        "(0000000002.000000) can0 20000100#0000000000000000\n");
  auto bus = Open("candump:" + directory / "in.log");
  ASSERT_TRUE(bus->Receive(0).has_value());
  EXPECT_EQ(bus->state(), BusState::kErrorPassive);
  EXPECT_EQ(bus->counters().tx_error_counter, 128);
  ASSERT_TRUE(bus->Receive(SecondsToNs(1)).has_value());
  EXPECT_EQ(bus->state(), BusState::kBusOff);
  EXPECT_EQ(bus->Send(Frame::Standard(0x80, {}), SecondsToNs(1)), SendResult::kBusOff);
  ASSERT_TRUE(bus->Receive(SecondsToNs(2)).has_value());
  EXPECT_EQ(bus->state(), BusState::kErrorActive);
  const BusCounters counters = bus->counters();
  EXPECT_EQ(counters.error_frames, 3u);
  EXPECT_EQ(counters.bus_off, 1u);
  EXPECT_EQ(counters.restarts, 1u);
}

TEST(CandumpBus, ABadLineNamesTheFileLineAndColumn) {
  testing::TemporaryDirectory directory;
  const std::string path = directory / "bad.log";
  Write(path, "(0.000000) can0 080#\n(0.100000) can0 18#01\n");
  Result<std::unique_ptr<Bus>> bus = OpenBus("candump:" + path);
  ASSERT_FALSE(bus.ok());
  EXPECT_EQ(bus.message(), "CAN bus \"candump:" + path + "\": " + path +
                               ": line 2, column 17: identifier \"18\" has 2 hex digits; valid: 3 "
                               "(standard, up to 7FF) or 8 (extended, up to 1FFFFFFF; 2xxxxxxx "
                               "for an error frame)");
  Write(path, "(1.000000) can0 080#\n(0.500000) can0 081#\n");
  bus = OpenBus("candump:" + path);
  ASSERT_FALSE(bus.ok());
  EXPECT_NE(bus.message().find("timestamps go back in time (081# is before the first line)"),
            std::string::npos);
}

// The ids a replay gives by 1 s after its origin (0).
std::vector<std::uint32_t> ReplayedIds(Bus& bus) {
  std::vector<std::uint32_t> ids;
  for (TimeNs now : {TimeNs{0}, SecondsToNs(1)}) {
    while (std::optional<Frame> frame = bus.Receive(now)) ids.push_back(frame->id);
  }
  return ids;
}

TEST(CandumpBus, SelectsOneInterfaceAndTheReceivedLines) {
  testing::TemporaryDirectory directory;
  Write(directory / "in.log",
        "(0.000000) can0 080# T\n"
        "(0.001000) can1 181#01 R\n"
        "(0.002000) can0 182#02 R\n");
  auto can0 = Open("candump:" + directory / "in.log" + "?iface=can0");
  EXPECT_EQ(ReplayedIds(*can0), (std::vector<std::uint32_t>{0x080, 0x182}));
  auto received = Open("candump:" + directory / "in.log" + "?received_only");
  EXPECT_EQ(ReplayedIds(*received), (std::vector<std::uint32_t>{0x181, 0x182}));
}

// A conversation recorded by one endpoint is the golden file, line for line.
TEST(RecordingBus, WritesWhatTheEndpointSendsAndReceivesAsACandumpLog) {
  testing::TemporaryDirectory directory;
  const std::string path = directory / "conversation.log";
  {
    auto master = Open("virtual:rb_golden?record=" + path);
    auto drive = Open("virtual:rb_golden?delay=0.001");
    ASSERT_EQ(master->Send(Frame::Standard(0x000, {0x01, 0x01}), 0), SendResult::kQueued);
    ASSERT_EQ(master->Send(Frame::Standard(0x601, {0x40, 0x41, 0x60, 0x00, 0, 0, 0, 0}), 10 * kMs),
              SendResult::kQueued);
    while (drive->Receive(10 * kMs)) {
    }
    drive->Send(Frame::Standard(0x581, {0x4B, 0x41, 0x60, 0x00, 0x37, 0x02, 0, 0}), 12 * kMs);
    EXPECT_FALSE(master->Receive(12 * kMs).has_value());
    EXPECT_TRUE(master->Receive(13 * kMs).has_value());
    master->Send(Frame::Standard(0x080, {}), 20 * kMs);
  }  // closing writes the rest
  EXPECT_EQ(testing::ReadFile(path),
            "(0000000000.000000) rb_golden 000#0101 T\n"
            "(0000000000.010000) rb_golden 601#4041600000000000 T\n"
            "(0000000000.013000) rb_golden 581#4B41600037020000 R\n"
            "(0000000000.020000) rb_golden 080# T\n");
}

TEST(RecordingBus, ARecordingReplaysAndRecordsAgainUnchanged) {
  testing::TemporaryDirectory directory;
  const std::string first = directory / "first.log";
  const std::string second = directory / "second.log";
  Write(first,
        "(0000000000.000000) can0 701#00 R\n"
        "(0000000000.100000) can0 20000040#0000000000000000 R\n"
        "(0000000000.200000) can0 00000123#R3 R\n");
  {
    auto replay = Open("candump:" + first + "?record=" + second);
    for (TimeNs now = 0; now <= 200 * kMs; now += kMs) {
      while (replay->Receive(now)) {
      }
    }
  }
  EXPECT_EQ(testing::ReadFile(second), testing::ReadFile(first));
}

TEST(CandumpBus, ReplaySendAndReceiveAllocateNothing) {
  testing::TemporaryDirectory directory;
  std::string log;
  for (int ms = 0; ms < 1000; ++ms) {
    char line[64];
    std::snprintf(line, sizeof(line), "(0000000000.%06d) can0 181#%04X\n", ms * 1000, ms);
    log += line;
  }
  log += "(0000000001.000000) can0 20000004#0020000000000000\n";  // error-passive: filtered in too
  Write(directory / "in.log", log);
  auto bus = Open("candump:" + directory / "in.log");
  std::uint64_t received = 0;
  testing::AllocationScope scope;
  for (TimeNs step = 0; step <= 1000; ++step) {
    EXPECT_EQ(bus->Send(Frame::Standard(0x601, {0x40}), step * kMs), SendResult::kQueued);
    while (bus->Receive(step * kMs)) ++received;
  }
  EXPECT_EQ(scope.allocations(), 0u);
  EXPECT_EQ(received, 1001u);
  EXPECT_EQ(bus->state(), BusState::kErrorPassive);
}

TEST(RecordingBus, SendAndReceiveAllocateNothing) {
  testing::TemporaryDirectory directory;
  auto a = Open("virtual:rb_alloc?record=" + directory / "a.log");
  auto b = Open("virtual:rb_alloc");
  testing::AllocationScope scope;
  for (TimeNs step = 0; step < 1000; ++step) {
    a->Send(Frame::Standard(0x181, {1, 2}), step * kMs);
    b->Send(Frame::Standard(0x201, {3}), step * kMs);
    while (a->Receive(step * kMs)) {
    }
  }
  EXPECT_EQ(scope.allocations(), 0u);
  a.reset();
  EXPECT_EQ(testing::LinesOf(testing::ReadFile(directory / "a.log")).size(), 2000u);
}

}  // namespace
}  // namespace plexus::can
