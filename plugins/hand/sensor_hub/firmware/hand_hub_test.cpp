// hand_hub.ino built for the host against the fake Arduino API (common/arduino), with two fake
// BNO055 on the hardware bus (palm and thumb_base; the bit-banged buses see no device and time
// out): its HUB_STATUS, IMU_FRAMEs and answers to commands as hub_protocol's receiver reads
// them, on a fake clock.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstring>
#include <vector>

#include "common/arduino/fake_arduino.h"
#include "hand/sensor_hub/hub_protocol.h"

namespace sketch {
#include "hand/sensor_hub/firmware/hand_hub/hand_hub.ino"
}  // namespace sketch

namespace plexus::hand::hub {
namespace {

// A BNO055's two register pages, as the sketch uses them.
class FakeBno055 : public fake_arduino::RegisterDevice {
 public:
  explicit FakeBno055(std::uint8_t tag) {
    set_reg(0x00, 0xA0);  // CHIP_ID
    set_reg(0x04, 0x11);  // SW_REV 0x0311
    set_reg(0x05, 0x03);
    for (int i = 0; i < 16; ++i) page1_[0x50 + i] = static_cast<std::uint8_t>(tag + i);
    set_reg(0x08, 0x64);  // ACC x = 100
    set_reg(0x14, 0x10);  // GYR x = 16
    set_reg(0x0E, 0x20);  // MAG x = 32
    set_reg(0x20, 0x00);  // QUA w = 16384
    set_reg(0x21, 0x40);
    set_reg(0x35, 0xFF);  // CALIB_STAT
    set_reg(0x39, 0x05);  // SYS_STATUS
    set_reg(0x6A, tag);   // MAG_RADIUS_MSB
  }

 protected:
  void OnWrite(std::uint8_t address, std::uint8_t value) override {
    if (address == 0x07) page_ = value;
  }
  std::uint8_t OnRead(std::uint8_t address) override {
    return page_ == 1 ? page1_[address] : RegisterDevice::OnRead(address);
  }

 private:
  std::uint8_t page_ = 0;
  std::array<std::uint8_t, 256> page1_{};
};

std::vector<Frame> Sent() {
  StreamReceiver receiver(Sender::kHub);
  std::vector<StreamEvent> events;
  receiver.Feed(fake_arduino::sent, events);
  fake_arduino::sent.clear();
  std::vector<Frame> frames;
  for (const StreamEvent& event : events) {
    if (const auto* fault = std::get_if<StreamFault>(&event)) ADD_FAILURE() << fault->message;
    if (const auto* frame = std::get_if<ReceivedFrame>(&event)) frames.push_back(frame->frame);
  }
  return frames;
}

class HandHubFirmware : public ::testing::Test {
 protected:
  void SetUp() override {
    fake_arduino::Reset();
    fake_arduino::i2c_devices[0x28] = &palm_;
    fake_arduino::i2c_devices[0x29] = &thumb_;
    sketch::setup();
  }
  FakeBno055 palm_{0x10};
  FakeBno055 thumb_{0x20};
};

TEST_F(HandHubFirmware, BootsWithAStatusOfItsSensors) {
  EXPECT_EQ(fake_arduino::serial_baud, 2000000u);
  const std::vector<Frame> frames = Sent();
  ASSERT_EQ(frames.size(), 1u);
  const auto& status = std::get<HubStatus>(frames[0].message);
  EXPECT_EQ(status.bus_count, 6);
  ASSERT_EQ(status.sensor_count, 11);
  EXPECT_EQ(status.sensors[0].chip_id, 0xA0);
  EXPECT_EQ(status.sensors[1].sw_rev, 0x0311);
  EXPECT_EQ(status.sensors[1].uid[0], 0x20);
  EXPECT_EQ(status.sensors[2].chip_id, 0);  // a bit-banged bus with nothing on it
  EXPECT_EQ(status.sensors[10].bus, 5);
  EXPECT_EQ(palm_.reg(0x3D), kModeNdof);
}

TEST_F(HandHubFirmware, StreamsTheRegistersOfItsPresentSensors) {
  Sent();
  fake_arduino::now_us += 10'000;
  sketch::loop();
  const std::vector<Frame> frames = Sent();
  ASSERT_GE(frames.size(), 1u);
  const auto& imu = std::get<ImuFrame>(frames[0].message);
  ASSERT_EQ(imu.count, 2);
  const SensorEntry& palm = imu.entries[0];
  EXPECT_EQ(palm.sensor_id, 0);
  EXPECT_EQ(palm.status & (kStatusPresent | kStatusFusion), kStatusPresent | kStatusFusion);
  EXPECT_EQ(palm.calib_stat, 0xFF);
  EXPECT_EQ(palm.sys_status, 5);
  EXPECT_EQ(palm.acc[0], 100);
  EXPECT_EQ(palm.gyr[0], 16);
  EXPECT_EQ(palm.mag[0], 32);
  EXPECT_EQ(palm.quat[0], 16384);
  EXPECT_GE(imu.entries[1].dt_us, 0);
  EXPECT_EQ(frames[0].seq, 1);
}

TEST_F(HandHubFirmware, AnswersCommands) {
  Sent();
  fake_arduino::received =
      EncodeSerial(Frame{.seq = 3, .message = Sync{.host_time_ns = 0x1122334455667788}}) +
      EncodeSerial(Frame{.seq = 4, .message = GetCalib{.sensor_id = 1}}) +
      EncodeSerial(Frame{
          .seq = 5, .message = SetMode{.sensor_mask = 1, .opr_mode = kModeAmg, .rate_hz = 50}});
  sketch::loop();
  const std::vector<Frame> frames = Sent();
  std::vector<Ack> acks;
  std::optional<CalibBlob> blob;
  for (const Frame& frame : frames) {
    if (const auto* ack = std::get_if<Ack>(&frame.message)) acks.push_back(*ack);
    if (const auto* b = std::get_if<CalibBlob>(&frame.message)) blob = *b;
  }
  ASSERT_EQ(acks.size(), 3u);
  EXPECT_EQ(acks[0].command, MessageType::kSync);
  EXPECT_EQ(acks[0].echo, 0x1122334455667788u);
  EXPECT_EQ(acks[1].command_seq, 4);
  EXPECT_EQ(acks[2].status, AckStatus::kOk);
  ASSERT_TRUE(blob.has_value());
  EXPECT_EQ(blob->uid[0], 0x20);
  EXPECT_EQ(blob->data[21], 0x20);  // MAG_RADIUS_MSB
  EXPECT_EQ(palm_.reg(0x3D), kModeAmg);
}

}  // namespace
}  // namespace plexus::hand::hub
