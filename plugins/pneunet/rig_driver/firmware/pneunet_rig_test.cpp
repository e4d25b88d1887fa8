// pneunet_rig.ino built for the host against the fake Arduino API (common/arduino), so that the
// sketch's framing is checked against rig_protocol's on the same bytes: the board must accept
// exactly the commands the host's own framer accepts, and the host must read everything the board
// sends. Its watchdog and its 30 Hz PWM run on a fake clock.
#include <gtest/gtest.h>

#include <cstdint>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include "common/arduino/fake_arduino.h"
#include "pneunet/rig_driver/rig_protocol.h"

namespace sketch {
#include "pneunet/rig_driver/firmware/pneunet_rig/pneunet_rig.ino"
}  // namespace sketch

namespace plexus::pneunet::rig {
namespace {

class PneunetRigFirmware : public ::testing::Test {
 protected:
  void SetUp() override {
    fake_arduino::Reset();
    fake_arduino::digital[sketch::VALVE_PIN] = -1;
    sketch::lineLength = 0;
    sketch::inLine = false;
    sketch::commandSeen = false;
    sketch::commandedPermille = 0;
    sketch::readingSeq = 0;
    MCUSR = 0x02;
    sketch::setup();
  }
  // Runs loop() every 100 us for `ms` milliseconds.
  void RunFor(unsigned long ms) {
    for (unsigned long t = 0; t < ms * 10; ++t) {
      fake_arduino::now_us += 100;
      sketch::loop();
    }
  }
  // What the board sent since the last call, as the host reads it.
  std::vector<StreamEvent> HostReads() {
    LineFramer framer(Receiver::kHost);
    std::vector<StreamEvent> events;
    framer.Feed(fake_arduino::sent, events);
    fake_arduino::sent.clear();
    return events;
  }
  // The duty the board applies after reading `bytes`.
  unsigned long AfterReceiving(const std::string& bytes) {
    fake_arduino::received += bytes;
    sketch::receive();
    return sketch::appliedPermille();
  }
};

TEST_F(PneunetRigFirmware, SaysHelloThenStreamsAReadingEveryTenMilliseconds) {
  fake_arduino::analog[A0] = 700;
  RunFor(100);
  const std::vector<StreamEvent> events = HostReads();
  ASSERT_EQ(events.size(), 11u);
  EXPECT_EQ(std::get<ReceivedFrame>(events[0]).frame,
            Frame(Hello{.firmware = kProtocolVersion, .reset_cause = 0x02}));
  for (std::uint32_t k = 0; k < 10; ++k) {
    const auto* received = std::get_if<ReceivedFrame>(&events[k + 1]);
    ASSERT_NE(received, nullptr) << k;
    const Reading& reading = std::get<Reading>(received->frame);
    EXPECT_EQ(reading.seq, k);
    EXPECT_EQ(reading.board_ms, 11 + 10 * k);  // setup() at 1 ms, the first reading 10 ms later
    EXPECT_EQ(reading.adc, 700u);
    EXPECT_EQ(reading.duty_permille, 0u);  // no command yet
  }
}

TEST_F(PneunetRigFirmware, AcceptsExactlyTheCommandsTheHostsFramerAccepts) {
  // Each case after a valid command of 123 permille: accepted ones set their duty, others leave
  // 123. The same bytes through rig_protocol's board-side framer must agree.
  const std::string valid = Encode(DutyCommand{.seq = 1, .duty_permille = 123});
  std::string bad_checksum = Encode(DutyCommand{.seq = 2, .duty_permille = 500});
  bad_checksum[3] = '7';  // "$D,7,500": well formed, the checksum of seq 2
  const std::string overlong = "$D,1," + std::string(60, '0') + "5*00\n";
  const std::vector<std::string> cases = {
      Encode(DutyCommand{.seq = 2, .duty_permille = 500}),
      Encode(DutyCommand{.seq = 4294967295u, .duty_permille = 1000}),
      "$D,3,250*40\r\n",  // CRLF
      "$D,8,250*4b\n",    // lower-case hex
      "$d,3,250*60\n",    // the wrong type letter
      bad_checksum,
      "$D,3,1001*77\n",           // duty above full scale
      "$D,3*5B\n",                // a field missing
      "$D,3,250,1*5D\n",          // a field too many
      "$D,,250*73\n",             // an empty field
      "$D,42949672960,5*4F\n",    // seq beyond 32 bits
      "$D,3,250*40",              // no end yet: not a command
      "$D,3,2$D,4,260*44\n",      // cut short by a new line: only the second counts
      "$D,3,250*4\n",             // one checksum digit
      "$D,3,250\n",               // no checksum
      Encode(Reading{.seq = 1}),  // the board's own kind of line
      overlong,
  };
  int accepted = 0;
  for (const std::string& bytes : cases) {
    SCOPED_TRACE(bytes);
    ASSERT_EQ(AfterReceiving(valid), 123u);
    std::vector<StreamEvent> events;
    LineFramer host_rules(Receiver::kBoard);
    host_rules.Feed(valid + bytes, events);
    unsigned long expected = 123;
    for (const StreamEvent& event : events) {
      if (const auto* received = std::get_if<ReceivedFrame>(&event)) {
        expected = std::get<DutyCommand>(received->frame).duty_permille;
      }
    }
    EXPECT_EQ(AfterReceiving(bytes), expected);
    accepted += expected != 123;
    fake_arduino::received.clear();
    sketch::inLine = false;  // a case left unfinished must not run into the next
  }
  EXPECT_EQ(accepted, 5);  // the two encoded ones, CRLF, lower-case hex, the one after a cut
}

// Each checksum in the cases above is right (as Python's reduce(xor, map(ord, payload)) gives
// it) but where the case says it is not, so that each case tests what it says.
TEST(PneunetRigFirmwareCases, ChecksumsAreRightWhereTheyShouldBe) {
  EXPECT_EQ(Checksum("D,3,250"), 0x40);
  EXPECT_EQ(Checksum("D,8,250"), 0x4B);
  EXPECT_EQ(Checksum("d,3,250"), 0x60);
  EXPECT_EQ(Checksum("D,3,1001"), 0x77);
  EXPECT_EQ(Checksum("D,3"), 0x5B);
  EXPECT_EQ(Checksum("D,3,250,1"), 0x5D);
  EXPECT_EQ(Checksum("D,,250"), 0x73);
  EXPECT_EQ(Checksum("D,42949672960,5"), 0x4F);
  EXPECT_EQ(Checksum("D,4,260"), 0x44);
}

TEST_F(PneunetRigFirmware, TheWatchdogClosesTheValveWhenCommandsStop) {
  AfterReceiving(Encode(DutyCommand{.seq = 1, .duty_permille = 1000}));
  RunFor(400);
  EXPECT_EQ(fake_arduino::digital[sketch::VALVE_PIN], HIGH);
  RunFor(100);  // 500 ms without a command; the watchdog fires just after
  RunFor(1);
  EXPECT_EQ(fake_arduino::digital[sketch::VALVE_PIN], LOW);
  EXPECT_EQ(sketch::appliedPermille(), 0u);
  HostReads();
  RunFor(20);
  const std::vector<StreamEvent> events = HostReads();
  ASSERT_FALSE(events.empty());
  EXPECT_EQ(std::get<Reading>(std::get<ReceivedFrame>(events.back()).frame).duty_permille, 0u);
  // Commands again: the valve follows them again.
  AfterReceiving(Encode(DutyCommand{.seq = 2, .duty_permille = 1000}));
  RunFor(40);
  EXPECT_EQ(fake_arduino::digital[sketch::VALVE_PIN], HIGH);
}

TEST_F(PneunetRigFirmware, OpensTheValveForTheDutyFractionOfEachThirtiethOfASecond) {
  int open_samples = 0, samples = 0;
  // Commands every 100 ms keep the watchdog quiet over 30 periods (1 s).
  for (int block = 0; block < 10; ++block) {
    AfterReceiving(
        Encode(DutyCommand{.seq = static_cast<std::uint32_t>(block), .duty_permille = 250}));
    for (int t = 0; t < 1000; ++t) {
      fake_arduino::now_us += 100;
      sketch::loop();
      if (block > 0) {  // the first period started before the command
        open_samples += fake_arduino::digital[sketch::VALVE_PIN] == HIGH;
        ++samples;
      }
    }
  }
  EXPECT_NEAR(static_cast<double>(open_samples) / samples, 0.25, 0.01);
}

}  // namespace
}  // namespace plexus::pneunet::rig
