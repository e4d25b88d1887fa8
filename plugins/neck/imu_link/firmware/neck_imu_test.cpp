// neck_imu.ino built for the host against the fake Arduino API (common/arduino), with fake
// MPU-9250 and AK8963 register maps on its I2C bus: the sketch's configuration, its calibration
// and banner, its legacy replies against an independent tilt computation, and its binary frames
// as imu_protocol's host receiver reads them, on a fake clock.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "common/arduino/fake_arduino.h"
#include "neck/imu_link/imu_protocol.h"

namespace sketch {
#include "neck/imu_link/firmware/neck_imu/neck_imu.ino"
}  // namespace sketch

namespace plexus::neck::imu {
namespace {

using ::testing::HasSubstr;

std::uint8_t High(std::int16_t value) { return static_cast<std::uint8_t>(value >> 8); }
std::uint8_t Low(std::int16_t value) { return static_cast<std::uint8_t>(value & 0xFF); }

// The MPU-9250's registers as the sketch uses them: data ready at 1 kHz / (1 + SMPLRT_DIV),
// big-endian samples.
class FakeMpu9250 : public fake_arduino::RegisterDevice {
 public:
  FakeMpu9250() { set_reg(0x75, 0x71); }
  std::array<std::int16_t, 3> accel{0, 0, 16384};
  std::array<std::int16_t, 3> gyro{};
  int samples = 0;

 protected:
  std::uint8_t OnRead(std::uint8_t address) override {
    if (address == 0x3A) {  // INT_STATUS: raw data ready, cleared by reading
      const unsigned long period_us = 1000ul * (1 + reg(0x19));
      if (fake_arduino::now_us < next_us_) return 0;
      next_us_ = std::max(next_us_ + period_us, fake_arduino::now_us);
      ++samples;
      return 0x01;
    }
    if (address >= 0x3B && address < 0x3B + 6) {
      const std::int16_t value = accel[(address - 0x3B) / 2];
      return (address - 0x3B) % 2 == 0 ? High(value) : Low(value);
    }
    if (address >= 0x43 && address < 0x43 + 6) {
      const std::int16_t value = gyro[(address - 0x43) / 2];
      return (address - 0x43) % 2 == 0 ? High(value) : Low(value);
    }
    return reg(address);
  }

 private:
  unsigned long next_us_ = 0;
};

// The AK8963: WIA 0x48, its fuse ROM's adjustment, data ready every 10 ms in mode 0x16,
// little-endian samples, ST2 ending each.
class FakeAk8963 : public fake_arduino::RegisterDevice {
 public:
  FakeAk8963() {
    set_reg(0x00, 0x48);
    set_reg(0x10, 176);
    set_reg(0x11, 177);
    set_reg(0x12, 165);
  }
  std::array<std::int16_t, 3> field{};

 protected:
  std::uint8_t OnRead(std::uint8_t address) override {
    if (address == 0x02) {  // ST1
      if (reg(0x0A) == 0x16 && fake_arduino::now_us >= next_us_) {
        ready_ = true;
        next_us_ = std::max(next_us_ + 10000, fake_arduino::now_us);
      }
      return ready_ ? 0x01 : 0x00;
    }
    if (address >= 0x03 && address < 0x09) {
      const std::int16_t value = field[(address - 0x03) / 2];
      return (address - 0x03) % 2 == 0 ? Low(value) : High(value);
    }
    if (address == 0x09) ready_ = false;  // ST2
    return reg(address);
  }

 private:
  bool ready_ = false;
  unsigned long next_us_ = 0;
};

class NeckImuFirmware : public ::testing::Test {
 protected:
  void SetUp() override {
    fake_arduino::Reset();
    fake_arduino::i2c_devices[0x68] = &mpu_;
    fake_arduino::i2c_devices[0x0C] = &ak_;
    sketch::binaryMode = false;
    sketch::streamDivider = 0;
    sketch::inFrame = false;
    sketch::sampleUs = sketch::lastSampleUs = 0;
    sketch::pitchOffset = sketch::rollOffset = 0.0f;
    sketch::q[0] = 1.0f;
    sketch::q[1] = sketch::q[2] = sketch::q[3] = 0.0f;
    MCUSR = 0x02;
    Pose(0.0, 0.0);
  }
  // The sensor at rest, tilted by `roll` about its x axis then by `pitch` about its y axis (rad),
  // in the earth's field (20 uT north, 40 uT down), given to the magnetometer in the axes the
  // sketch maps back: filter x = AK y, filter y = AK x, z as it is; the sketch's hard-iron
  // offsets added, as a chip with that bias would read.
  void Pose(double roll, double pitch) {
    const auto body = [&](std::array<double, 3> earth) {
      // v_body = Ry(-pitch) Rx(-roll) v_earth
      const double y = std::cos(roll) * earth[1] + std::sin(roll) * earth[2];
      const double z1 = -std::sin(roll) * earth[1] + std::cos(roll) * earth[2];
      return std::array<double, 3>{std::cos(pitch) * earth[0] - std::sin(pitch) * z1, y,
                                   std::sin(pitch) * earth[0] + std::cos(pitch) * z1};
    };
    const std::array<double, 3> gravity = body({0.0, 0.0, 1.0});
    for (std::size_t axis = 0; axis < 3; ++axis) {
      mpu_.accel[axis] = static_cast<std::int16_t>(std::lround(gravity[axis] * 16384.0));
    }
    const std::array<double, 3> field_mg = body({200.0, 0.0, -400.0});
    const double mg_per_lsb = 10.0 * 4912.0 / 32760.0;
    const std::array<double, 3> ak_mg = {field_mg[1], field_mg[0], field_mg[2]};
    for (std::size_t axis = 0; axis < 3; ++axis) {
      const double adjust = (ak_.reg(0x10 + axis) - 128) * 0.5 / 128.0 + 1.0;
      ak_.field[axis] = static_cast<std::int16_t>(
          std::lround((ak_mg[axis] + sketch::MAG_BIAS_MG[axis]) / (mg_per_lsb * adjust)));
    }
  }
  // Runs loop() until `seconds` of fake time have passed.
  void RunFor(double seconds) {
    const unsigned long end = fake_arduino::now_us + static_cast<unsigned long>(seconds * 1e6);
    while (fake_arduino::now_us < end) {
      fake_arduino::now_us += 50;
      sketch::loop();
    }
  }
  // What the board sent since the last call, as the host reads it.
  std::vector<StreamEvent> HostReads() {
    StreamReceiver receiver(Receiver::kHost);
    std::vector<StreamEvent> events;
    receiver.Feed(fake_arduino::sent, events);
    fake_arduino::sent.clear();
    return events;
  }
  LegacyReading Ask() {
    fake_arduino::received += "i";
    sketch::receive();
    const std::vector<StreamEvent> events = HostReads();
    EXPECT_EQ(events.size(), 1u);
    const auto* reply = events.empty() ? nullptr : std::get_if<ReceivedReading>(&events[0]);
    return reply == nullptr ? LegacyReading{NAN, NAN} : reply->reading;
  }

  FakeMpu9250 mpu_;
  FakeAk8963 ak_;
};

TEST_F(NeckImuFirmware, SetsTheSensorUpCalibratesAndThenPrintsTheBanner) {
  sketch::setup();
  EXPECT_EQ(fake_arduino::serial_baud, 115200u);
  EXPECT_EQ(mpu_.reg(0x19), 4);     // SMPLRT_DIV: 200 Hz
  EXPECT_EQ(mpu_.reg(0x1A), 3);     // CONFIG: DLPF 41 Hz
  EXPECT_EQ(mpu_.reg(0x1B), 0);     // +-250 deg/s
  EXPECT_EQ(mpu_.reg(0x1C), 0);     // +-2 g
  EXPECT_EQ(mpu_.reg(0x1D), 3);     // accelerometer DLPF 41 Hz
  EXPECT_EQ(mpu_.reg(0x37), 0x22);  // bypass to the AK8963
  EXPECT_EQ(ak_.reg(0x0A), 0x16);   // 16-bit, 100 Hz
  EXPECT_EQ(sketch::magAsa[0], 176);
  EXPECT_EQ(fake_arduino::sent, "123\n");
  // 500 samples discarded and 500 averaged, at 200 Hz: 5 s.
  EXPECT_EQ(mpu_.samples, 1000);
  EXPECT_GE(fake_arduino::now_us, 5'000'000u);
  EXPECT_LT(fake_arduino::now_us, 5'400'000u);
  EXPECT_EQ(sketch::resetCause, 0x02);
}

TEST_F(NeckImuFirmware, RepliesWithTheTiltAnIndependentComputationGives) {
  sketch::setup();
  fake_arduino::sent.clear();
  const LegacyReading flat = Ask();
  EXPECT_NEAR(flat.inclination, 0.0, 0.02);
  // The inclination is the angle between the sensor's z axis and the vertical it started on:
  // acos(gravity_z), whatever the direction of the tilt.
  const double a = 15.0 * M_PI / 180.0;
  const double b = 10.0 * M_PI / 180.0;
  struct Case {
    double roll, pitch;
  };
  std::vector<double> orientations;
  for (const Case tilt : {Case{a, 0.0}, Case{-a, 0.0}, Case{0.0, a}, Case{b, b}}) {
    Pose(tilt.roll, tilt.pitch);
    RunFor(3.0);
    const LegacyReading reading = Ask();
    const double expected = std::acos(std::cos(tilt.roll) * std::cos(tilt.pitch)) * 180.0 / M_PI;
    EXPECT_NEAR(reading.inclination, expected, 0.1) << tilt.roll << " " << tilt.pitch;
    EXPECT_GE(reading.orientation, 0.0);
    EXPECT_LT(reading.orientation, 360.0);
    orientations.push_back(reading.orientation);
  }
  // Tilting the other way about the same axis mirrors the orientation; a pure pitch lies on the
  // x axis of eq. 15 (0 or 180 deg). (Measured: roll 15 deg gives 270.00, -15 deg 90.00, pitch
  // 15 deg 0.20: the magnetometer's LSB rounding pulls the filter by a fraction of a degree.)
  EXPECT_NEAR(orientations[0] + orientations[1], 360.0, 0.5);
  EXPECT_NEAR(std::fmod(orientations[2] + 1.0, 180.0), 1.0, 0.5);
}

TEST_F(NeckImuFirmware, SwitchesToBinaryAndStreamsRawSamplesAt200Hz) {
  sketch::setup();
  fake_arduino::sent.clear();
  Pose(0.2, -0.1);
  RunFor(0.1);
  fake_arduino::received += EncodeSwitchToBinary(200, 0);
  RunFor(1.0);
  const std::vector<StreamEvent> events = HostReads();
  ASSERT_GE(events.size(), 200u);
  const auto& info = std::get<ReceivedFrame>(events[0]).frame;
  EXPECT_EQ(info.seq, 0);
  EXPECT_EQ(info.message, Message(Info{.firmware = 1,
                                       .mpu_who_am_i = 0x71,
                                       .mag_who_am_i = 0x48,
                                       .mag_asa = {176, 177, 165},
                                       .output_rate_hz = 200,
                                       .mag_rate_hz = 100,
                                       .stream_rate_hz = 200,
                                       .reset_cause = 2}));
  int with_mag = 0;
  for (std::size_t k = 1; k < events.size(); ++k) {
    const auto* received = std::get_if<ReceivedFrame>(&events[k]);
    ASSERT_NE(received, nullptr) << k;
    const Sample& sample = std::get<Sample>(received->frame.message);
    EXPECT_EQ(received->frame.seq, k);
    EXPECT_EQ(sample.accel, mpu_.accel);
    EXPECT_EQ(sample.mag, ak_.field);
    EXPECT_EQ(sample.scales, kScaleMag16Bit);
    EXPECT_EQ(sample.status & ~kStatusMagNew, 0) << k;
    with_mag += (sample.status & kStatusMagNew) != 0;
    if (k > 1) {
      // Stamped when the loop saw data ready: late by up to one pass of the loop (its I2C reads).
      const auto& previous = std::get<ReceivedFrame>(events[k - 1]).frame;
      EXPECT_NEAR(received->frame.device_us - previous.device_us, 5000.0, 400.0) << k;
    }
  }
  EXPECT_NEAR(static_cast<double>(events.size() - 1), 200.0, 1.0);
  const std::uint32_t first = std::get<ReceivedFrame>(events[1]).frame.device_us;
  const std::uint32_t last = std::get<ReceivedFrame>(events.back()).frame.device_us;
  EXPECT_NEAR((last - first) / (events.size() - 2.0), 5000.0, 5.0);
  EXPECT_NEAR(with_mag, (events.size() - 1) / 2.0, 1.0);  // the magnetometer's 100 Hz

  // 'i' means nothing in binary mode; a slower rate; then back to legacy.
  fake_arduino::received += "i" + Encode(Frame{.seq = 1, .message = Hello{.rate_hz = 50}});
  RunFor(1.0);
  const std::vector<StreamEvent> slower = HostReads();
  EXPECT_NEAR(static_cast<double>(slower.size() - 1), 50.0, 1.0);
  EXPECT_EQ(std::get<Info>(std::get<ReceivedFrame>(slower[0]).frame.message).stream_rate_hz, 50);
  fake_arduino::received += Encode(Frame{.seq = 2, .message = Legacy{}});
  RunFor(0.1);
  HostReads();
  RunFor(0.1);
  EXPECT_TRUE(HostReads().empty());
  EXPECT_NEAR(Ask().inclination, std::acos(std::cos(0.2) * std::cos(-0.1)) * 180 / M_PI, 0.1);
}

TEST_F(NeckImuFirmware, AcceptsOnlyTheFramesTheHostsReceiverAccepts) {
  sketch::setup();
  fake_arduino::sent.clear();
  std::string bad_crc = Encode(Frame{.message = Hello{.rate_hz = 200}});
  bad_crc[3] ^= 0x40;
  const std::string overlong = std::string(1, '\x05') + std::string(60, '\x07') + '\0';
  const std::string host_frame = Encode(Frame{.message = Sample{}});  // the board's own kind
  for (const std::string& bytes : {bad_crc, overlong, host_frame}) {
    std::vector<StreamEvent> events;
    StreamReceiver(Receiver::kBoard).Feed(bytes, events);
    ASSERT_EQ(events.size(), 1u);
    EXPECT_TRUE(std::holds_alternative<StreamFault>(events[0]));
    fake_arduino::received += bytes;
    RunFor(0.05);
    EXPECT_FALSE(sketch::binaryMode);
  }
  EXPECT_EQ(fake_arduino::sent, "");
  fake_arduino::received += EncodeSwitchToBinary(0, 0);  // binary, no stream
  RunFor(0.1);
  EXPECT_TRUE(sketch::binaryMode);
  const std::vector<StreamEvent> events = HostReads();
  ASSERT_EQ(events.size(), 1u);
  EXPECT_EQ(std::get<Info>(std::get<ReceivedFrame>(events[0]).frame.message).stream_rate_hz, 0);
}

TEST_F(NeckImuFirmware, SaysWhichChipDidNotAnswer) {
  fake_arduino::i2c_devices.erase(0x0C);
  EXPECT_FALSE(sketch::initSensors());
  EXPECT_EQ(fake_arduino::sent, "neck_imu: AK8963 WIA is 0, expected 72 (0x48)\n");
  fake_arduino::sent.clear();
  fake_arduino::i2c_devices.erase(0x68);
  EXPECT_FALSE(sketch::initSensors());
  EXPECT_EQ(fake_arduino::sent, "neck_imu: MPU-9250 WHO_AM_I is 0, expected 113 (0x71)\n");
  // The host logs it as a line it could not use, quoting it.
  const std::vector<StreamEvent> events = HostReads();
  ASSERT_EQ(events.size(), 1u);
  EXPECT_THAT(std::get<StreamFault>(events[0]).message, HasSubstr("WHO_AM_I is 0, expected 113"));
}

}  // namespace
}  // namespace plexus::neck::imu
