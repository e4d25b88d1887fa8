#include "neck/imu_link/imu_protocol.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "common/framing/cobs.h"

namespace plexus::neck::imu {
namespace {

using ::testing::HasSubstr;

std::string Bytes(std::initializer_list<int> values) {
  std::string out;
  for (const int value : values) out.push_back(static_cast<char>(value));
  return out;
}

// A frame on the wire from raw header-and-payload bytes, with a right CRC (or `crc` if given).
std::string Wire(const std::string& raw, std::optional<std::uint16_t> crc = std::nullopt) {
  const std::uint16_t sum = crc.value_or(Crc16(raw));
  std::string framed = raw + Bytes({sum & 0xFF, sum >> 8});
  return framing::CobsEncode(framed) + std::string(1, '\0');
}

std::vector<StreamEvent> Receive(Receiver receiver, const std::string& stream,
                                 bool gap_at_end = false) {
  StreamReceiver receiver_end(receiver);
  std::vector<StreamEvent> events;
  receiver_end.Feed(stream, events);
  if (gap_at_end) receiver_end.Gap(events);
  return events;
}

const StreamFault& FaultAt(const std::vector<StreamEvent>& events, std::size_t index) {
  return std::get<StreamFault>(events.at(index));
}

Sample ExampleSample() {
  return Sample{.accel = {100, -200, 16384},
                .gyro = {-1, 0, 32767},
                .mag = {-32768, 256, 0},
                .scales = kScaleMag16Bit,
                .status = kStatusMagNew};
}

TEST(Crc16, IsCcittFalse) {
  EXPECT_EQ(Crc16("123456789"), 0x29B1);  // the catalogue's check value
  EXPECT_EQ(Crc16(""), 0xFFFF);
}

TEST(Encode, LaysOutASampleAsProtocolMdSays) {
  const Frame frame{.seq = 0x0102, .device_us = 0x0A0B0C0D, .message = ExampleSample()};
  const std::string wire = Encode(frame);
  // 9 header + 20 payload + 2 CRC = 31 bytes, one COBS code byte, one delimiter.
  EXPECT_EQ(wire.size(), 33u);
  EXPECT_EQ(wire.back(), '\0');
  EXPECT_EQ(wire.find('\0'), wire.size() - 1);
  const std::string raw = Bytes({0x10, 0x03, 0x00, 0x02, 0x01, 0x0D, 0x0C, 0x0B, 0x0A,  //
                                 0x64, 0x00, 0x38, 0xFF, 0x00, 0x40,                    // accel
                                 0xFF, 0xFF, 0x00, 0x00, 0xFF, 0x7F,                    // gyro
                                 0x00, 0x80, 0x00, 0x01, 0x00, 0x00,                    // mag
                                 0x10, 0x01});
  EXPECT_EQ(wire, Wire(raw));
}

TEST(StreamReceiver, ReadsBackEveryMessageThatEncodes) {
  const std::vector<Frame> to_host = {{.seq = 7, .device_us = 123456, .message = ExampleSample()},
                                      {.seq = 65535,
                                       .device_us = 0xFFFFFFFF,
                                       .message = Info{.firmware = 3,
                                                       .mpu_who_am_i = 0x71,
                                                       .mag_who_am_i = 0x48,
                                                       .mag_asa = {176, 177, 165},
                                                       .output_rate_hz = 200,
                                                       .mag_rate_hz = 100,
                                                       .stream_rate_hz = 200,
                                                       .reset_cause = 2}}};
  std::string stream;
  for (const Frame& frame : to_host) stream += Encode(frame);
  const std::vector<StreamEvent> events = Receive(Receiver::kHost, stream);
  ASSERT_EQ(events.size(), 2u);
  EXPECT_EQ(std::get<ReceivedFrame>(events[0]), (ReceivedFrame{.offset = 0, .frame = to_host[0]}));
  EXPECT_EQ(std::get<ReceivedFrame>(events[1]).frame, to_host[1]);
  EXPECT_EQ(std::get<ReceivedFrame>(events[1]).offset, Encode(to_host[0]).size());

  const std::string to_board =
      EncodeSwitchToBinary(200, 0) + Encode(Frame{.seq = 1, .message = Legacy{}});
  const std::vector<StreamEvent> board = Receive(Receiver::kBoard, to_board);
  ASSERT_EQ(board.size(), 2u);
  EXPECT_EQ(std::get<ReceivedFrame>(board[0]).frame, (Frame{.message = Hello{.rate_hz = 200}}));
  EXPECT_EQ(std::get<ReceivedFrame>(board[0]).offset, 1u);  // after the leading 0x00
  EXPECT_EQ(std::get<ReceivedFrame>(board[1]).frame, (Frame{.seq = 1, .message = Legacy{}}));
}

TEST(StreamReceiver, ReadsTheLegacyBannerAndReplies) {
  const std::vector<StreamEvent> events =
      Receive(Receiver::kHost, "123\ni12.34,o123.45\ni-0.50,o359.99\r\n7.25,90.00\n");
  ASSERT_EQ(events.size(), 4u);
  EXPECT_EQ(std::get<ReceivedBanner>(events[0]).offset, 0u);
  EXPECT_EQ(
      std::get<ReceivedReading>(events[1]),
      (ReceivedReading{.offset = 4, .reading = {.inclination = 12.34, .orientation = 123.45}}));
  EXPECT_EQ(std::get<ReceivedReading>(events[2]).reading,
            (LegacyReading{.inclination = -0.5, .orientation = 359.99}));
  // Without the letters, as the lab's host strips them anyway.
  EXPECT_EQ(std::get<ReceivedReading>(events[3]).reading,
            (LegacyReading{.inclination = 7.25, .orientation = 90.0}));
  EXPECT_EQ(EncodeLegacyReply({.inclination = 12.345, .orientation = -0.001}), "i12.35,o-0.00\n");
}

TEST(StreamReceiver, NamesEachDamagedLineByItsOffset) {
  const std::string stream =
      "i1.00,o2.00\nnoise\ni1.00;o2.00\ninan,o1.00\n" + std::string(40, 'x') + "\ni3.00,o4";
  const std::vector<StreamEvent> events = Receive(Receiver::kHost, stream, true);
  ASSERT_EQ(events.size(), 6u);
  EXPECT_EQ(FaultAt(events, 1), (StreamFault{.kind = FaultKind::kGarbage,
                                             .offset = 12,
                                             .bytes = 6,
                                             .message = "byte 12: 6 bytes outside any frame or "
                                                        "line: \"noise\\n\""}));
  EXPECT_EQ(FaultAt(events, 2).kind, FaultKind::kMalformed);
  EXPECT_EQ(FaultAt(events, 2).message,
            "byte 18: \"i1.00;o2.00\\n\" is not a reply i<inclination>,o<orientation>");
  EXPECT_EQ(FaultAt(events, 3).message,
            "byte 30: \"inan,o1.00\\n\" holds a number that is not finite");
  EXPECT_EQ(FaultAt(events, 4).kind, FaultKind::kGarbage);
  EXPECT_EQ(FaultAt(events, 4).bytes, 41u);
  EXPECT_EQ(FaultAt(events, 5), (StreamFault{.kind = FaultKind::kTruncated,
                                             .offset = 82,
                                             .bytes = 8,
                                             .message = "byte 82: line \"i3.00,o4\" cut short (the "
                                                        "link went quiet)"}));
}

TEST(StreamReceiver, CountsEachDamagedFrameAndKeepsTheNextOne) {
  const Frame good{.seq = 1, .message = ExampleSample()};
  std::string bad_crc = Encode(good);
  bad_crc[10] ^= 0x01;  // a payload byte: the CRC no longer matches
  const std::string unknown = Wire(Bytes({0x10, 0x09, 0, 0, 0, 0, 0, 0, 0}));
  const std::string version_2 = Wire(Bytes({0x20, 0x03, 0, 0, 0, 0, 0, 0, 0}));
  const std::string short_sample = Wire(Bytes({0x10, 0x03, 0, 0, 0, 0, 0, 0, 0, 1, 2}));
  const std::string hello = Encode(Frame{.message = Hello{.rate_hz = 100}});
  const std::string not_cobs = Bytes({0x09, 0x10, 0x00});
  const std::string tiny = Wire(Bytes({0x10}));
  // A newer minor version's longer SAMPLE: the known fields are read, the tail ignored.
  const std::string longer_raw =
      Bytes({0x11, 0x03, 0x00, 0x01, 0x00, 0, 0, 0, 0}) + std::string(20, '\x01') + Bytes({9, 9});
  const std::string stream = bad_crc + unknown + version_2 + short_sample + hello + not_cobs +
                             tiny + Wire(longer_raw) + Encode(good);
  const std::vector<StreamEvent> events = Receive(Receiver::kHost, stream);
  ASSERT_EQ(events.size(), 9u);
  EXPECT_EQ(FaultAt(events, 0).kind, FaultKind::kBadChecksum);
  EXPECT_THAT(FaultAt(events, 0).message, HasSubstr("byte 0: bad checksum in frame 10 03 00 01"));
  EXPECT_EQ(FaultAt(events, 0).bytes, bad_crc.size());
  EXPECT_EQ(FaultAt(events, 1).message,
            "byte " + std::to_string(bad_crc.size()) + ": frame of unknown type 0x09");
  EXPECT_THAT(FaultAt(events, 2).message, HasSubstr("frame of protocol 2.0; this end speaks 1.x"));
  EXPECT_THAT(FaultAt(events, 3).message,
              HasSubstr("SAMPLE frame with a payload of 2 bytes; it takes 20"));
  EXPECT_THAT(FaultAt(events, 4).message,
              HasSubstr("a HELLO frame, which the host sends, not this end"));
  EXPECT_THAT(FaultAt(events, 5).message, HasSubstr("frame 09 10 is not COBS"));
  EXPECT_THAT(FaultAt(events, 6).message, HasSubstr("of 3 bytes; a header and CRC take 11"));
  for (std::size_t i = 1; i < 7; ++i) EXPECT_EQ(FaultAt(events, i).kind, FaultKind::kMalformed);
  const Sample& extended = std::get<Sample>(std::get<ReceivedFrame>(events[7]).frame.message);
  EXPECT_EQ(extended.accel[0], 0x0101);
  EXPECT_EQ(std::get<ReceivedFrame>(events[8]).frame, good);
}

TEST(StreamReceiver, TellsFramesFromLinesWithoutBeingToldTheMode) {
  // A board switching to binary: its last legacy reply, the INFO, a SAMPLE; then it resets in
  // the middle of a frame, goes quiet while it calibrates, and prints its banner.
  const std::string info = Encode(Frame{.message = Info{.mpu_who_am_i = 0x71}});
  const std::string sample = Encode(Frame{.seq = 1, .message = ExampleSample()});
  StreamReceiver receiver(Receiver::kHost);
  std::vector<StreamEvent> events;
  receiver.Feed("i1.00,o2.00\n" + std::string(1, '\0') + info + sample + sample.substr(0, 10),
                events);
  EXPECT_TRUE(receiver.pending());
  receiver.Gap(events);
  EXPECT_FALSE(receiver.pending());
  receiver.Feed("123\n", events);
  ASSERT_EQ(events.size(), 5u);
  EXPECT_TRUE(std::holds_alternative<ReceivedReading>(events[0]));
  EXPECT_EQ(std::get<ReceivedFrame>(events[1]).offset, 13u);
  EXPECT_TRUE(std::holds_alternative<ReceivedFrame>(events[2]));
  EXPECT_EQ(FaultAt(events, 3).kind, FaultKind::kTruncated);
  EXPECT_EQ(FaultAt(events, 3).bytes, 10u);
  EXPECT_THAT(FaultAt(events, 3).message, HasSubstr("cut short (the link went quiet)"));
  EXPECT_EQ(std::get<ReceivedBanner>(events[4]).offset, 13 + info.size() + sample.size() + 10);
}

TEST(StreamReceiver, RestartReportsWhatTheLinkCutAndCountsFromZero) {
  StreamReceiver receiver(Receiver::kHost);
  std::vector<StreamEvent> events;
  receiver.Feed("i1.0", events);
  receiver.Restart(events);
  ASSERT_EQ(events.size(), 1u);
  EXPECT_EQ(FaultAt(events, 0).message, "byte 0: line \"i1.0\" cut short (the link was lost)");
  EXPECT_EQ(receiver.offset(), 0u);
  receiver.Feed("123\n", events);
  EXPECT_EQ(std::get<ReceivedBanner>(events.at(1)).offset, 0u);
}

TEST(StreamReceiver, TheBoardTakesRequestsAndIgnoresOtherBytes) {
  const std::vector<StreamEvent> events = Receive(Receiver::kBoard, "xi\nii");
  ASSERT_EQ(events.size(), 3u);
  EXPECT_EQ(std::get<ReceivedRequest>(events[0]).offset, 1u);
  EXPECT_EQ(std::get<ReceivedRequest>(events[2]).offset, 4u);
}

TEST(ToSi, ScalesEachSensorAndMapsTheMagnetometerIntoTheBodyFrame) {
  Sample sample{.accel = {16384, -8192, 0},  // +-2 g: 1 g, -0.5 g
                .gyro = {131, 0, -262},      // +-250 deg/s: 131.072 LSB per deg/s
                .mag = {100, 200, 300},      // 0.15 uT per LSB
                .scales = kScaleMag16Bit,
                .status = kStatusMagNew};
  SiSample si = ToSi(sample, {128, 128, 128}, MagAxes::kBodyFrame);
  EXPECT_DOUBLE_EQ(si.specific_force[0], 9.80665);
  EXPECT_DOUBLE_EQ(si.specific_force[1], -0.5 * 9.80665);
  EXPECT_NEAR(si.angular_velocity[0], 131.0 / 131.072 * M_PI / 180.0, 1e-15);
  EXPECT_NEAR(si.angular_velocity[2], -262.0 / 131.072 * M_PI / 180.0, 1e-15);
  // (my, mx, -mz)
  EXPECT_NEAR(si.magnetic_field[0], 30.0, 1e-12);
  EXPECT_NEAR(si.magnetic_field[1], 15.0, 1e-12);
  EXPECT_NEAR(si.magnetic_field[2], -45.0, 1e-12);
  EXPECT_TRUE(si.magnetic_field_new);
  // The lab's mapping keeps mz; ASA 176 scales by (176 - 128) / 256 + 1 = 1.1875; 14-bit output
  // is 0.6 uT per LSB; +-16 g, +-2000 deg/s.
  sample.scales = 0x03 | 0x0C;
  sample.status = 0;
  si = ToSi(sample, {176, 128, 128}, MagAxes::kSparkfunLegacy);
  EXPECT_NEAR(si.magnetic_field[1], 100 * 0.6 * 1.1875, 1e-12);
  EXPECT_NEAR(si.magnetic_field[2], 180.0, 1e-12);
  EXPECT_DOUBLE_EQ(si.specific_force[0], 8.0 * 9.80665);
  EXPECT_NEAR(si.angular_velocity[0], 131.0 * 2000.0 / 32768.0 * M_PI / 180.0, 1e-15);
  EXPECT_FALSE(si.magnetic_field_new);
}

TEST(DeviceClock, UnwrapsAndStampsByTheQuickestArrival) {
  DeviceClock clock;
  // Frames made every 5000 us; the second arrives 4 ms later than the first did, the third 2 ms
  // sooner.
  EXPECT_EQ(clock.ToHost(4294962296u, 1'000'000'000), 1'000'000'000);
  // 5000 us later the counter has wrapped to 0.
  EXPECT_EQ(clock.ToHost(0, 1'009'000'000), 1'005'000'000 + 25'000);  // may grow 0.5 % of 5 ms
  EXPECT_EQ(clock.ToHost(5000, 1'008'000'000), 1'008'000'000);        // quicker: offset drops
  EXPECT_LE(clock.ToHost(10000, 1'015'000'000), 1'015'000'000);       // never after arrival
  clock.Restart();
  EXPECT_EQ(clock.ToHost(10, 2'000'000'000), 2'000'000'000);
}

TEST(DeviceClock, FollowsABoardClockThatRunsSlow) {
  DeviceClock clock;
  // The board's clock runs 0.3 % slow: its microsecond takes 1.003 of the host's.
  std::int64_t worst = 0;
  for (std::int64_t k = 0; k < 20000; ++k) {  // 100 s at 200 Hz
    const std::int64_t made_ns = 1'000'000'000 + k * 5'015'000;
    const std::int64_t stamp =
        clock.ToHost(static_cast<std::uint32_t>(k * 5000), made_ns + 2'000'000);
    worst = std::max(worst, std::abs(stamp - made_ns));
  }
  EXPECT_LT(worst, 2'100'000);  // within the arrival delay, not drifting away
}

}  // namespace
}  // namespace plexus::neck::imu
