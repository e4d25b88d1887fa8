// Tests of hand/bno055/bno055_uart: the commands' bytes, the reply parser (every status named,
// every malformed reply named by its byte offset) and the engine's chunks, timeouts and retries,
// against the simulated chip in simulated time (SimulatedUartLine).
#include "hand/bno055/bno055_uart.h"

#include <gtest/gtest.h>

#include "hand/bno055/bno055_uart_device.h"

namespace plexus::hand::bno055 {
namespace {

using std::chrono::milliseconds;

std::string Bytes(std::initializer_list<int> bytes) {
  std::string out;
  for (const int b : bytes) out += static_cast<char>(b);
  return out;
}

TEST(Bno055Uart, CommandsOnTheWire) {
  const std::uint8_t data[2] = {0x0C, 0x01};
  EXPECT_EQ(EncodeWrite(0x3D, data), Bytes({0xAA, 0x00, 0x3D, 0x02, 0x0C, 0x01}));
  EXPECT_EQ(EncodeRead(0x08, 46), Bytes({0xAA, 0x01, 0x08, 46}));
}

TEST(Bno055Uart, ReadReplyCompletesAfterItsData) {
  const std::string reply = Bytes({0xBB, 0x02, 0xA0, 0xFB});
  for (std::size_t n = 0; n < reply.size(); ++n) {
    EXPECT_EQ(ParseReply(std::string_view(reply).substr(0, n), 2).state,
              ParsedReply::State::kIncomplete);
  }
  const ParsedReply done = ParseReply(reply, 2);
  EXPECT_EQ(done.state, ParsedReply::State::kComplete);
  EXPECT_EQ(done.consumed, 4u);
  const ParsedReply write = ParseReply(Bytes({0xEE, 0x01}), 0);
  EXPECT_EQ(write.state, ParsedReply::State::kComplete);
}

TEST(Bno055Uart, EveryStatusButWriteSuccessIsANamedFailure) {
  for (int status = 0x02; status <= 0x0A; ++status) {
    for (const std::size_t length : {std::size_t{0}, std::size_t{3}}) {
      const ParsedReply reply = ParseReply(Bytes({0xEE, status}), length);
      EXPECT_EQ(reply.state, ParsedReply::State::kFailed);
      EXPECT_EQ(reply.fault, ReplyFault::kStatus);
      EXPECT_EQ(reply.status, status);
      EXPECT_TRUE(reply.message.starts_with("byte 1: status ")) << reply.message;
      EXPECT_NE(reply.message.find(UartStatusName(static_cast<std::uint8_t>(status))),
                std::string::npos);
    }
  }
  EXPECT_EQ(ParseReply(Bytes({0xEE, 0x07}), 0).message, "byte 1: status 0x07 BUS_OVER_RUN_ERROR");
  EXPECT_EQ(UartStatusName(0x0B), "unknown status 0x0B");
  EXPECT_EQ(UartStatusName(0x0A), "RECEIVE_CHARACTER_TIMEOUT");
}

TEST(Bno055Uart, MalformedRepliesNameTheirByte) {
  const ParsedReply garbage = ParseReply(Bytes({0x5A, 0xBB}), 1);
  EXPECT_EQ(garbage.fault, ReplyFault::kGarbage);
  EXPECT_EQ(garbage.message, "byte 0: 0x5A starts no reply (expected BB or EE)");
  const ParsedReply length = ParseReply(Bytes({0xBB, 0x05}), 6);
  EXPECT_EQ(length.fault, ReplyFault::kMalformed);
  EXPECT_EQ(length.message, "byte 1: read response of 5 bytes where 6 were asked");
  EXPECT_EQ(ParseReply(Bytes({0xBB}), 0).message,
            "byte 0: a read response (BB) in answer to a write");
  EXPECT_EQ(ParseReply(Bytes({0xEE, 0x01}), 1).fault, ReplyFault::kMalformed);
}

TEST(Bno055Uart, RetriableStatusesAreTheReceiversAndBusyOnes) {
  EXPECT_TRUE(IsRetriable(0x07));
  EXPECT_TRUE(IsRetriable(0x0A));
  EXPECT_TRUE(IsRetriable(0x02));
  EXPECT_FALSE(IsRetriable(0x04));
  EXPECT_FALSE(IsRetriable(0x05));
  EXPECT_FALSE(IsRetriable(0x08));
}

TEST(Bno055Uart, ReadsAChipInChunksWithinTheBudget) {
  SimulatedUartLine line;
  UartBus bus(line);
  std::array<std::uint8_t, 1> id{};
  ASSERT_TRUE(bus.Read(kChipId, id).ok());
  EXPECT_EQ(id[0], kChipIdValue);
  // The burst of a sample: 2 chunks, one 2.5 ms pause, 48 bytes back: under 10 ms.
  const auto start = line.now();
  std::array<std::uint8_t, kBurstSize> burst{};
  ASSERT_TRUE(bus.Read(kBurstFirst, burst).ok());
  EXPECT_LT(line.now() - start, milliseconds(10));
  EXPECT_EQ(bus.counts().attempts, 2u);
  EXPECT_EQ(bus.counts().retries, 0u);
}

TEST(Bno055Uart, AWholeCommandAtOnceOverrunsTheChip) {
  SimulatedUartLine line;
  UartBus bus(line, {.chunk_size = 0});
  const std::uint8_t config[1] = {0x00};
  const Status written = bus.Write(kOprMode, config);
  ASSERT_FALSE(written.ok());
  EXPECT_EQ(written.message(),
            "write of 1 bytes at 0x3D: byte 1: status 0x07 BUS_OVER_RUN_ERROR (after 5 attempts)");
  EXPECT_EQ(bus.counts().status[0x07], 5u);
  EXPECT_EQ(line.device().overruns(), 5u);
  // In 2-byte chunks it goes through.
  UartBus chunked(line);
  EXPECT_TRUE(chunked.Write(kOprMode, config).ok());
}

TEST(Bno055Uart, GarbageAndTruncatedRepliesAreRetried) {
  SimulatedUartLine line;
  UartBus bus(line);
  std::array<std::uint8_t, 4> ids{};
  line.device().InjectFault(UartFault::kGarbage);
  ASSERT_TRUE(bus.Read(kChipId, ids).ok());
  EXPECT_EQ(ids[0], kChipIdValue);
  EXPECT_EQ(bus.counts().garbage, 1u);
  EXPECT_GE(bus.counts().bytes_discarded, 2u);  // the garbage's other bytes and the late reply
  line.device().InjectFault(UartFault::kTruncate);
  ASSERT_TRUE(bus.Read(kChipId, ids).ok());
  EXPECT_EQ(bus.counts().truncated, 1u);
  line.device().InjectFault(UartFault::kStatus, 0x0A);
  ASSERT_TRUE(bus.Read(kChipId, ids).ok());
  EXPECT_EQ(bus.counts().status[0x0A], 1u);
  EXPECT_EQ(bus.counts().retries, 3u);
  EXPECT_EQ(bus.counts().failures, 0u);
}

TEST(Bno055Uart, SilenceTimesOutAfterEveryAttempt) {
  SimulatedUartLine line;
  UartBus bus(line);
  line.device().set_silent(true);
  std::array<std::uint8_t, 1> id{};
  const auto start = line.now();
  const Status read = bus.Read(kChipId, id);
  EXPECT_EQ(read.code(), StatusCode::kUnavailable);
  EXPECT_EQ(read.message(),
            "read of 1 bytes at 0x00: byte 0: no reply within 100 ms (after 5 attempts)");
  EXPECT_EQ(bus.counts().timeouts, 5u);
  EXPECT_GE(line.now() - start, milliseconds(500));
}

TEST(Bno055Uart, RequestErrorsAreNotRetried) {
  SimulatedUartLine line;
  UartBus bus(line);
  const std::uint8_t value[1] = {0x00};
  const Status written = bus.Write(kChipId, value);
  EXPECT_EQ(written.code(), StatusCode::kFailedPrecondition);
  EXPECT_NE(written.message().find("REGMAP_WRITE_DISABLED (after 1 attempt)"), std::string::npos);
  std::array<std::uint8_t, 129> too_long{};
  EXPECT_EQ(bus.Read(0x00, too_long).code(), StatusCode::kInvalidArgument);
}

TEST(Bno055Uart, AResetWriteGetsNoAnswer) {
  SimulatedUartLine line;
  UartBus bus(line);
  const std::uint8_t reset[1] = {kTriggerResetSystem};
  ASSERT_TRUE(bus.WriteWithoutReply(kSysTrigger, reset).ok());
  line.Pause(milliseconds(100));
  EXPECT_TRUE(line.pending.empty());
  EXPECT_FALSE(line.model().Responsive(line.now()));
  line.Pause(kBootTime);
  std::array<std::uint8_t, 1> id{};
  EXPECT_TRUE(bus.Read(kChipId, id).ok());
}

}  // namespace
}  // namespace plexus::hand::bno055
