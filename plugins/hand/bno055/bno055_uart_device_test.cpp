// Tests of hand/bno055/bno055_uart_device: the chip's UART receiver in simulated time (the 30 ms
// RX reset, the overrun of bytes back to back, the start, command and length checks, no answer
// while booting or to a reset), the injected faults, and the chip served on a pseudo-terminal.
#include "hand/bno055/bno055_uart_device.h"

#include <gtest/gtest.h>

#include "common/serial/serial_port.h"

namespace plexus::hand::bno055 {
namespace {

using std::chrono::milliseconds;
using Time = Bno055Model::Time;

std::string Bytes(std::initializer_list<int> bytes) {
  std::string out;
  for (const int b : bytes) out += static_cast<char>(b);
  return out;
}

struct Receiver {
  Receiver() : device(model) { model.PowerOn(now - kBootTime); }
  // `bytes` in chunks of two, 2 ms apart; what the chip answered.
  std::string Chunked(std::string_view bytes) {
    std::string out;
    for (std::size_t at = 0; at < bytes.size(); at += 2) {
      device.Receive(now, bytes.substr(at, 2), out);
      now += milliseconds(2);
    }
    return out;
  }
  Bno055Model model;
  Bno055UartDevice device;
  Time now{0};
};

TEST(Bno055UartDevice, AnswersCommandsSentInChunks) {
  Receiver chip;
  EXPECT_EQ(chip.Chunked(EncodeRead(kChipId, 1)), Bytes({0xBB, 0x01, 0xA0}));
  const std::uint8_t ndof[1] = {0x0C};
  EXPECT_EQ(chip.Chunked(EncodeWrite(kOprMode, ndof)), Bytes({0xEE, 0x01}));
  EXPECT_EQ(chip.Chunked(EncodeWrite(kChipId, ndof)), Bytes({0xEE, 0x03}));  // busy switching
  chip.now += milliseconds(7);
  EXPECT_EQ(chip.Chunked(EncodeWrite(kChipId, ndof)), Bytes({0xEE, 0x05}));
}

TEST(Bno055UartDevice, AnIncompleteCommandIsDroppedAfter30Ms) {
  Receiver chip;
  std::string out;
  chip.device.Receive(chip.now, Bytes({0xAA, 0x01}), out);
  chip.device.Advance(chip.now + milliseconds(30), out);
  EXPECT_TRUE(out.empty());
  chip.device.Advance(chip.now + milliseconds(31), out);
  EXPECT_EQ(out, Bytes({0xEE, 0x0A}));
  // The rest of the old command is now a wrong start.
  out.clear();
  chip.now += milliseconds(40);
  chip.device.Receive(chip.now, Bytes({0x00, 0x01}), out);
  EXPECT_EQ(out, Bytes({0xEE, 0x06}));
}

TEST(Bno055UartDevice, MoreThanFourBytesBackToBackOverrun) {
  Receiver chip;
  std::string out;
  const std::uint8_t ndof[1] = {0x0C};
  chip.device.Receive(chip.now, EncodeWrite(kOprMode, ndof), out);
  EXPECT_EQ(out, Bytes({0xEE, 0x07}));  // once: the rest of the burst is dropped
  EXPECT_EQ(chip.device.overruns(), 1u);
  EXPECT_EQ(chip.model.mode(), OperatingMode::kConfig);
  out.clear();
  chip.now += milliseconds(2);
  chip.device.Receive(chip.now, EncodeRead(kChipId, 1), out);  // 4 bytes: fine
  EXPECT_EQ(out, Bytes({0xBB, 0x01, 0xA0}));
}

TEST(Bno055UartDevice, ChecksStartCommandAndLength) {
  Receiver chip;
  EXPECT_EQ(chip.Chunked(Bytes({0x55})), Bytes({0xEE, 0x06}));
  chip.now += milliseconds(5);
  EXPECT_EQ(chip.Chunked(Bytes({0xAA, 0x02})), Bytes({0xEE, 0x06}));
  chip.now += milliseconds(5);
  EXPECT_EQ(chip.Chunked(Bytes({0xAA, 0x01, 0x00, 0x00})), Bytes({0xEE, 0x09}));
  chip.now += milliseconds(5);
  EXPECT_EQ(chip.Chunked(Bytes({0xAA, 0x01, 0x00, 200})), Bytes({0xEE, 0x08}));
  chip.now += milliseconds(5);
  EXPECT_EQ(chip.Chunked(EncodeRead(0x7F, 2)), Bytes({0xEE, 0x04}));
}

TEST(Bno055UartDevice, SilentWhileBootingAndAfterAReset) {
  Receiver chip;
  const std::uint8_t reset[1] = {kTriggerResetSystem};
  EXPECT_EQ(chip.Chunked(EncodeWrite(kSysTrigger, reset)), "");
  EXPECT_EQ(chip.Chunked(EncodeRead(kChipId, 1)), "");
  chip.now += kBootTime;
  EXPECT_EQ(chip.Chunked(EncodeRead(kChipId, 1)), Bytes({0xBB, 0x01, 0xA0}));
}

TEST(Bno055UartDevice, InjectedFaultsHitTheNextReplyOnly) {
  Receiver chip;
  const std::string read = EncodeRead(kChipId, 2);
  chip.device.InjectFault(UartFault::kGarbage);
  EXPECT_EQ(chip.Chunked(read),
            std::string(Bno055UartDevice::kGarbage) + Bytes({0xBB, 2, 0xA0, 0xFB}));
  chip.device.InjectFault(UartFault::kTruncate);
  EXPECT_EQ(chip.Chunked(read), Bytes({0xBB, 2}));
  chip.device.InjectFault(UartFault::kStatus, 0x03);
  EXPECT_EQ(chip.Chunked(read), Bytes({0xEE, 0x03}));
  chip.device.InjectFault(UartFault::kSilence);
  EXPECT_EQ(chip.Chunked(read), "");
  EXPECT_EQ(chip.Chunked(read), Bytes({0xBB, 2, 0xA0, 0xFB}));
  chip.device.set_silent(true);
  EXPECT_EQ(chip.Chunked(read), "");
}

TEST(Bno055UartDevice, ServedOnAPseudoTerminal) {
  PtyBno055 chip;
  serial::SerialPort port;
  ASSERT_TRUE(port.Open(chip.slave_path(), B115200).ok());
  FdTransport transport(port.fd());
  UartBus bus(transport);
  std::array<std::uint8_t, 1> id{};
  const Status read = bus.Read(kChipId, id);
  ASSERT_TRUE(read.ok()) << read.message();
  EXPECT_EQ(id[0], kChipIdValue);
  chip.InjectFault(UartFault::kTruncate);
  const Status retried = bus.Read(kChipId, id);
  ASSERT_TRUE(retried.ok()) << retried.message();
  EXPECT_EQ(bus.counts().truncated, 1u);
  const std::uint8_t amg[1] = {0x07};
  ASSERT_TRUE(bus.Write(kOprMode, amg).ok());
  transport.Pause(milliseconds(20));
  EXPECT_EQ(chip.mode(), OperatingMode::kAmg);
}

}  // namespace
}  // namespace plexus::hand::bno055
