#include "hand/sensor_hub/hub_protocol.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "common/framing/cobs.h"
#include "common/framing/crc32c.h"

namespace plexus::hand::hub {
namespace {

using ::testing::HasSubstr;

SensorEntry ExampleEntry(std::uint8_t id) {
  return SensorEntry{.sensor_id = id,
                     .status = kStatusPresent | kStatusFusion | kStatusMagNew,
                     .calib_stat = 0xFF,
                     .sys_status = 5,
                     .acc = {100, -200, 981},
                     .gyr = {-1, 0, 32767},
                     .mag = {-32768, 256, 0},
                     .quat = {16384, 0, 0, -1},
                     .dt_us = static_cast<std::int16_t>(-100 * id)};
}

ImuFrame FullFrame() {
  ImuFrame frame{.sample_counter = 0xA0B0C0D0, .count = kSensorCount};
  for (std::uint8_t id = 0; id < kSensorCount; ++id) frame.entries[id] = ExampleEntry(id);
  return frame;
}

HubStatus ExampleStatus() {
  HubStatus status{.firmware = 3, .cycle_us = 9100, .reset_cause = 1, .bus_count = 3};
  status.buses[2] = {.errors = 7, .nacks = 1};
  status.sensor_count = 2;
  status.sensors[0] = {.sensor_id = 4, .chip_id = 0xA0, .sw_rev = 0x0311, .bus = 2};
  status.sensors[0].uid[15] = 0x5F;
  status.sensors[1] = {.sensor_id = 0, .chip_id = 0, .bus = 0};
  return status;
}

// The frame whose raw bytes `raw` are, with its header's length and CRC made right again after
// a test edited it.
std::string Reseal(std::string raw) {
  const std::size_t payload = raw.size() - kHeaderSize - kCrcSize;
  raw[6] = static_cast<char>(payload & 0xFF);
  raw[7] = static_cast<char>(payload >> 8);
  const std::uint32_t crc = framing::Crc32c(std::string_view(raw).substr(0, raw.size() - 4));
  for (int i = 0; i < 4; ++i) raw[raw.size() - 4 + i] = static_cast<char>(crc >> (8 * i));
  return raw;
}

DecodeError ErrorOf(const std::string& raw, Sender sender = Sender::kHub) {
  const Decoded decoded = DecodeFrame(raw, sender);
  EXPECT_FALSE(decoded.ok);
  return decoded.error;
}

TEST(HubProtocol, LaysOutTheHeaderAsProtocolMdSays) {
  const Frame frame{
      .seq = 0x0102, .hub_time_us = 0x0807060504030201, .message = Sync{.host_time_ns = 9}};
  const std::string raw = EncodeRaw(frame);
  ASSERT_EQ(raw.size(), kHeaderSize + 8 + kCrcSize);
  EXPECT_EQ(static_cast<std::uint8_t>(raw[0]), 0xB5);
  EXPECT_EQ(static_cast<std::uint8_t>(raw[1]), 0x10);
  EXPECT_EQ(static_cast<std::uint8_t>(raw[2]), 0x17);
  EXPECT_EQ(raw[3], 0);
  EXPECT_EQ(raw.substr(4, 2), std::string("\x02\x01", 2));
  EXPECT_EQ(raw.substr(6, 2), std::string("\x08\x00", 2));
  EXPECT_EQ(raw.substr(8, 8), std::string("\x01\x02\x03\x04\x05\x06\x07\x08", 8));
  EXPECT_EQ(raw[16], 9);
  const std::uint32_t crc = framing::Crc32c(std::string_view(raw).substr(0, raw.size() - 4));
  EXPECT_EQ(static_cast<std::uint8_t>(raw[raw.size() - 4]), crc & 0xFF);
  EXPECT_EQ(static_cast<std::uint8_t>(raw.back()), crc >> 24);
}

TEST(HubProtocol, AnImuFrameOfElevenSensorsIs377Bytes) {
  const std::string raw = EncodeRaw(Frame{.message = FullFrame()});
  EXPECT_EQ(raw.size(), 16u + 5u + 11u * kEntrySize + 4u);
  // Entry 1 starts at 16 + 5 + 32: its id, then acc x (100 = 0x0064).
  EXPECT_EQ(raw[16 + 5 + 32], 1);
  EXPECT_EQ(raw.substr(16 + 5 + 32 + 4, 2), std::string("\x64\x00", 2));
  const std::string wire = EncodeSerial(Frame{.message = FullFrame()});
  EXPECT_EQ(wire.find('\0'), wire.size() - 1);
}

TEST(HubProtocol, EveryMessageDecodesToItself) {
  CalibData data{};
  data[0] = 0x12;
  data[21] = 0x03;
  Uid uid{};
  uid[0] = 0xAB;
  const std::vector<std::pair<Message, Sender>> messages = {
      {FullFrame(), Sender::kHub},
      {ImuFrame{.sample_counter = 1, .count = 0}, Sender::kHub},
      {ExampleStatus(), Sender::kHub},
      {CalibBlob{.sensor_id = 10, .uid = uid, .data = data}, Sender::kHub},
      {Ack{.command = MessageType::kSync,
           .command_seq = 77,
           .status = AckStatus::kWrongSensor,
           .echo = 123456789012345ull},
       Sender::kHub},
      {SetMode{.sensor_mask = 0x0401, .opr_mode = kModeAmg, .rate_hz = 200}, Sender::kHost},
      {GetCalib{.sensor_id = 3}, Sender::kHost},
      {SetCalib{.sensor_id = 3, .uid = uid, .data = data}, Sender::kHost},
      {Reset{.sensor_mask = kAllSensors}, Sender::kHost},
      {Sync{.host_time_ns = ~0ull}, Sender::kHost},
  };
  for (const auto& [message, sender] : messages) {
    const Frame frame{.seq = 65535, .hub_time_us = 1ull << 40, .message = message};
    const Decoded decoded = DecodeFrame(EncodeRaw(frame), sender);
    ASSERT_TRUE(decoded.ok) << TypeName(TypeOf(message)) << ": " << decoded.error.message;
    EXPECT_EQ(decoded.frame, frame) << TypeName(TypeOf(message));
    // And over the serial line.
    std::vector<StreamEvent> events;
    StreamReceiver receiver(sender);
    receiver.Feed(EncodeSerial(frame), events);
    ASSERT_EQ(events.size(), 1u);
    EXPECT_EQ(std::get<ReceivedFrame>(events[0]).frame, frame);
  }
}

TEST(HubProtocol, NamesTheOffsetAndFieldOfEachHeaderFault) {
  const std::string good = EncodeRaw(Frame{.message = FullFrame()});
  EXPECT_EQ(ErrorOf(good.substr(0, 19)).field, "header");

  std::string crc = good;
  crc[30] ^= 1;
  DecodeError error = ErrorOf(crc);
  EXPECT_EQ(error.kind, FaultKind::kBadChecksum);
  EXPECT_EQ(error.offset, good.size() - 4);
  EXPECT_THAT(error.message, HasSubstr("(crc32c): bad checksum in frame B5 10 01"));

  std::string magic = good;
  magic[0] = 0x5B;
  error = ErrorOf(Reseal(magic));
  EXPECT_EQ(error.message, "frame byte 0 (magic): 0x5B; an HHP frame starts with 0xB5");

  std::string version = good;
  version[1] = 0x20;
  EXPECT_EQ(ErrorOf(Reseal(version)).message,
            "frame byte 1 (version): protocol 2.0; this end speaks 1.x");

  std::string type = good;
  type[2] = 0x05;
  EXPECT_THAT(ErrorOf(Reseal(type)).message,
              HasSubstr("frame byte 2 (msg_type): unknown type 0x05"));
  EXPECT_EQ(ErrorOf(good, Sender::kHost).message,
            "frame byte 2 (msg_type): IMU_FRAME, which the hub sends; this end takes the host's "
            "frames");

  std::string length = good;
  length[6] = 1;  // 0x0101 where 0x0165 is right
  const std::uint32_t sum = framing::Crc32c(std::string_view(length).substr(0, length.size() - 4));
  for (int i = 0; i < 4; ++i) length[length.size() - 4 + i] = static_cast<char>(sum >> (8 * i));
  error = ErrorOf(length);
  EXPECT_EQ(error.offset, 6u);
  EXPECT_THAT(error.message, HasSubstr("(payload_len): 257 bytes, but the frame holds 357"));
}

TEST(HubProtocol, NamesTheOffsetAndFieldOfEachPayloadFault) {
  const std::string good = EncodeRaw(Frame{.message = FullFrame()});
  // Entry 2's sensor id, at 16 + 5 + 64.
  std::string id = good;
  id[85] = 11;
  DecodeError error = ErrorOf(Reseal(id));
  EXPECT_EQ(error.offset, 85u);
  EXPECT_EQ(error.field, "entries[2].sensor_id");
  EXPECT_EQ(error.message,
            "frame byte 85 (IMU_FRAME entries[2].sensor_id): sensor id 11; ids are 0 (palm) ... "
            "10 (little_upper)");
  id[85] = 1;
  error = ErrorOf(Reseal(id));
  EXPECT_EQ(error.message, "frame byte 85 (IMU_FRAME entries[2].sensor_id): sensor 1 twice");

  std::string count = good;
  count[20] = 12;
  EXPECT_EQ(ErrorOf(Reseal(count)).message,
            "frame byte 20 (IMU_FRAME count): 12 entries; at most 11");

  // Cut inside entry 10's gyroscope z: the payload ends at the cut.
  std::string cut = good.substr(0, 16 + 5 + 320 + 14) + std::string(4, '\0');
  error = ErrorOf(Reseal(cut));
  EXPECT_EQ(error.field, "entries[10].gyr[2]");
  EXPECT_EQ(error.offset, 16u + 5 + 320 + 14);

  std::string longer = good.substr(0, good.size() - 4) + std::string("xy") + std::string(4, '\0');
  EXPECT_THAT(ErrorOf(Reseal(longer)).message, HasSubstr("(IMU_FRAME payload): 2 bytes after"));
  // A newer minor version's longer payload is read, its tail ignored.
  longer[1] = 0x11;
  EXPECT_TRUE(DecodeFrame(Reseal(longer), Sender::kHub).ok);

  const auto command_error = [](const Message& message, std::size_t byte, char value) {
    std::string raw = EncodeRaw(Frame{.message = message});
    raw[kHeaderSize + byte] = value;
    return ErrorOf(Reseal(raw), Sender::kHost).message;
  };
  EXPECT_EQ(command_error(SetMode{}, 1, 0x10),
            "frame byte 16 (SET_MODE sensor_mask): mask 0x10FF names sensors above 10; valid "
            "bits: 0x07FF");
  EXPECT_THAT(command_error(SetMode{}, 2, 13),
              HasSubstr("frame byte 18 (SET_MODE opr_mode): mode 13"));
  EXPECT_EQ(command_error(SetMode{}, 3, 0x00),
            "frame byte 19 (SET_MODE rate_hz): 0 Hz; valid: 1 ... 200");
  EXPECT_EQ(command_error(Reset{.sensor_mask = 1}, 0, 0),
            "frame byte 16 (RESET sensor_mask): mask 0x0000 names no sensor");
  EXPECT_THAT(command_error(SetCalib{}, 0, 20), HasSubstr("frame byte 16 (SET_CALIB sensor_id)"));

  std::string ack = EncodeRaw(Frame{.message = Ack{}});
  ack[kHeaderSize] = 0x01;
  EXPECT_THAT(ErrorOf(Reseal(ack)).message, HasSubstr("(ACK command): 0x01 is not a command"));
  ack[kHeaderSize] = 0x10;
  ack[kHeaderSize + 3] = 9;
  EXPECT_EQ(ErrorOf(Reseal(ack)).message, "frame byte 19 (ACK status): status 9; valid: 0 ... 5");

  std::string status = EncodeRaw(Frame{.message = ExampleStatus()});
  // Sensor 0's bus, after 6 + 3 * 4 + 1 bytes and 6 of its own.
  status[kHeaderSize + 19 + 6] = 3;
  EXPECT_EQ(ErrorOf(Reseal(status)).message,
            "frame byte 41 (HUB_STATUS sensors[0].bus): bus 3 of 3");
}

TEST(HubProtocol, TheStreamReceiverCountsEachByteOnce) {
  const std::string good = EncodeSerial(Frame{.seq = 5, .message = FullFrame()});
  std::string bad_crc = EncodeSerial(Frame{.seq = 6, .message = FullFrame()}, 0x1);
  const std::string not_cobs = std::string("\x09\x01\x02", 3) + std::string(1, '\0');
  const std::string stream = std::string(2, '\0') + bad_crc + not_cobs + good + good.substr(0, 40);
  StreamReceiver receiver(Sender::kHub);
  std::vector<StreamEvent> events;
  // Byte by byte, as a slow line delivers it.
  for (const char c : stream) receiver.Feed(std::string_view(&c, 1), events);
  EXPECT_TRUE(receiver.pending());
  receiver.Gap(events);
  ASSERT_EQ(events.size(), 4u);
  const auto& crc = std::get<StreamFault>(events[0]);
  EXPECT_EQ(crc.kind, FaultKind::kBadChecksum);
  EXPECT_EQ(crc.offset, 2u);
  EXPECT_EQ(crc.bytes, bad_crc.size());
  EXPECT_THAT(crc.message, HasSubstr("byte 2: frame byte 373 (crc32c): bad checksum"));
  const auto& cobs = std::get<StreamFault>(events[1]);
  EXPECT_EQ(cobs.offset, 2 + bad_crc.size());
  EXPECT_EQ(cobs.message, "byte " + std::to_string(cobs.offset) + ": frame 09 01 02 is not COBS");
  const auto& frame = std::get<ReceivedFrame>(events[2]);
  EXPECT_EQ(frame.offset, cobs.offset + 4);
  EXPECT_EQ(frame.frame.seq, 5);
  const auto& cut = std::get<StreamFault>(events[3]);
  EXPECT_EQ(cut.kind, FaultKind::kTruncated);
  EXPECT_EQ(cut.bytes, 40u);
  EXPECT_THAT(cut.message, HasSubstr("cut short (the link went quiet)"));
  EXPECT_FALSE(receiver.pending());

  // Bytes that never meet a 0x00 are garbage once they end.
  events.clear();
  receiver.Restart(events);
  receiver.Feed(std::string(2000, 'x') + std::string(1, '\0'), events);
  ASSERT_EQ(events.size(), 1u);
  EXPECT_EQ(std::get<StreamFault>(events[0]).kind, FaultKind::kGarbage);
  EXPECT_EQ(std::get<StreamFault>(events[0]).offset, 0u);
  EXPECT_EQ(std::get<StreamFault>(events[0]).bytes, 2001u);
}

TEST(HubProtocol, ScalesRawRegistersAsTheBno055Datasheet) {
  const SiReading si = ToSi(ExampleEntry(0));
  EXPECT_DOUBLE_EQ(si.specific_force[0], 1.0);
  EXPECT_DOUBLE_EQ(si.specific_force[2], 9.81);
  EXPECT_DOUBLE_EQ(si.angular_velocity[2], 32767 / 16.0 * M_PI / 180.0);
  EXPECT_DOUBLE_EQ(si.magnetic_field[0], -2048.0);
  EXPECT_DOUBLE_EQ(si.magnetic_field[1], 16.0);
  EXPECT_DOUBLE_EQ(si.orientation[0], 1.0);
  EXPECT_DOUBLE_EQ(si.orientation[3], -1.0 / 16384.0);
  const CalibStat calib = SplitCalibStat(0b11100100);
  EXPECT_EQ(calib.system, 3);
  EXPECT_EQ(calib.gyroscope, 2);
  EXPECT_EQ(calib.accelerometer, 1);
  EXPECT_EQ(calib.magnetometer, 0);
}

}  // namespace
}  // namespace plexus::hand::hub
