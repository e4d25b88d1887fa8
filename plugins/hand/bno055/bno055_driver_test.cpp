// Tests of hand/bno055/bno055_driver against the simulated chip: in simulated time
// (SimulatedUartLine) for the start-up checks, the calibration file and every fault (garbage, a
// truncated reply, an error status, silence, a chip that resets), and on a pseudo-terminal.
#include "hand/bno055/bno055_driver.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "common/serial/serial_port.h"
#include "hand/bno055/bno055_uart_device.h"

namespace plexus::hand::bno055 {
namespace {

using std::chrono::milliseconds;

std::filesystem::path TempDir(const std::string& name) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() /
                                    ("bno055_driver_test_" + name + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

TEST(Bno055Driver, StartsAndReadsFusionSamples) {
  SimulatedUartLine line({.unique_id = {0xAB, 0x01}});
  Bno055Driver driver(line, {});
  ASSERT_TRUE(driver.Start().ok());
  EXPECT_EQ(line.model().mode(), OperatingMode::kNdof);
  EXPECT_EQ(driver.sw_rev(), kSwRevQuirky);
  EXPECT_EQ(driver.unique_id()[0], 0xAB);
  line.Pause(milliseconds(3000));
  const auto start = line.now();
  Result<Reading> sample = driver.ReadSample();
  ASSERT_TRUE(sample.ok()) << sample.message();
  EXPECT_LT(line.now() - start, milliseconds(10));  // one 46-byte burst
  EXPECT_NEAR(sample.value().specific_force_m_s2[2], kStandardGravity, 0.15);
  EXPECT_EQ(sample.value().calibration.gyroscope, 3);  // 3 s at rest
  // Level (the heading waits for the magnetometer's calibration: its hard iron turns it 45 deg).
  EXPECT_NEAR(sample.value().gravity_m_s2[2], kStandardGravity, 0.05);
  EXPECT_TRUE(driver.CheckHealth().ok());
  EXPECT_EQ(driver.counts().device_resets, 0u);
  EXPECT_EQ(driver.uart_counts().retries, 0u);
}

TEST(Bno055Driver, RefusesAnotherChip) {
  SimulatedUartLine line({.chip_id = 0x42});
  Bno055Driver driver(line, {});
  EXPECT_EQ(driver.Start().message(), "CHIP_ID reads 0x42; a BNO055's is 0xA0");
}

TEST(Bno055Driver, RefusesAFailedSelfTest) {
  SimulatedUartLine line({.self_test = 0x0B});
  Bno055Driver driver(line, {});
  EXPECT_EQ(driver.Start().message(), "power-on self-test failed: gyroscope (ST_RESULT 0x0B)");
}

TEST(Bno055Driver, RefusesASystemError) {
  SimulatedUartLine line;
  UartBus bus(line);
  const std::uint8_t not_a_mode[1] = {0x0E};
  ASSERT_FALSE(bus.Write(kOprMode, not_a_mode).ok());
  Bno055Driver driver(line, {});
  EXPECT_EQ(driver.Start().message(),
            "SYS_ERR 0x04 (register map value out of range), SYS_STATUS idle");
}

TEST(Bno055Driver, RefusesAnAxisMapUsingAnAxisTwice) {
  SimulatedUartLine line;
  Bno055Driver driver(line, {.remap = {0x25, 0x00}});
  EXPECT_EQ(driver.Start().code(), StatusCode::kInvalidArgument);
  Bno055Driver p5(line, {.remap = kPlacements[5]});
  ASSERT_TRUE(p5.Start().ok());
  line.Pause(milliseconds(50));
  EXPECT_NEAR(p5.ReadSample().value().specific_force_m_s2[2], -kStandardGravity, 0.2);
}

TEST(Bno055Driver, SavesCalibrationPerUniqueIdAndRestoresIt) {
  const std::filesystem::path dir = TempDir("calibration");
  const ModelOptions chip{.seed = 5};
  SimulatedUartLine line(chip);
  Bno055Driver driver(line, {.calibration_dir = dir.string()});
  ASSERT_TRUE(driver.Start().ok());
  const double g = kStandardGravity;
  const std::array<std::array<double, 3>, 6> faces = {
      {{0, 0, g}, {0, 0, -g}, {g, 0, 0}, {-g, 0, 0}, {0, g, 0}, {0, -g, 0}}};
  const std::array<std::array<double, 3>, 6> fields = {
      {{30, 20, 10}, {-30, 20, 10}, {30, -20, 10}, {-30, -20, -10}, {30, 20, -10}, {-30, 20, -10}}};
  line.Pause(milliseconds(2500));
  for (std::size_t i = 0; i < faces.size(); ++i) {
    line.truth.specific_force_m_s2 = faces[i];
    line.truth.magnetic_field_ut = fields[i];
    line.Pause(milliseconds(700));
  }
  ASSERT_EQ(driver.ReadSample().value().calibration, (CalibrationStat{3, 3, 3, 3}));
  Result<CalibrationOffsets> saved = driver.SaveCalibration();
  ASSERT_TRUE(saved.ok()) << saved.message();
  EXPECT_EQ(saved.value(), line.model().active_offsets());
  EXPECT_EQ(saved.value().mag[0], 12 * 16);
  EXPECT_EQ(std::filesystem::file_size(driver.CalibrationPath()), kOffsetBlockSize);
  EXPECT_NE(driver.CalibrationPath().find("bno055-caldata-"), std::string::npos);
  EXPECT_EQ(line.model().mode(), OperatingMode::kNdof);

  SimulatedUartLine again(chip);  // the same chip after a power cycle: offsets forgotten
  Bno055Driver restarted(again, {.calibration_dir = dir.string()});
  ASSERT_TRUE(restarted.Start().ok());
  EXPECT_EQ(restarted.counts().calibrations_restored, 1u);
  EXPECT_EQ(again.model().active_offsets(), saved.value());
  // Another chip finds no file of its own.
  SimulatedUartLine other({.seed = 6});
  Bno055Driver stranger(other, {.calibration_dir = dir.string()});
  ASSERT_TRUE(stranger.Start().ok());
  EXPECT_EQ(stranger.counts().calibrations_restored, 0u);
  // A damaged file is an error naming it.
  std::ofstream(restarted.CalibrationPath(), std::ios::trunc) << "short";
  SimulatedUartLine third(chip);
  Bno055Driver damaged(third, {.calibration_dir = dir.string()});
  EXPECT_EQ(damaged.Start().message(),
            restarted.CalibrationPath() + ": 5 bytes; a calibration block has 22");
  std::filesystem::remove_all(dir);
}

TEST(Bno055Driver, GarbageTruncationAndErrorStatusAreRetriedAndCounted) {
  SimulatedUartLine line;
  Bno055Driver driver(line, {});
  ASSERT_TRUE(driver.Start().ok());
  line.Pause(milliseconds(100));
  line.device().InjectFault(UartFault::kGarbage);
  EXPECT_TRUE(driver.ReadSample().ok());
  line.device().InjectFault(UartFault::kTruncate);
  EXPECT_TRUE(driver.ReadSample().ok());
  line.device().InjectFault(UartFault::kStatus, 0x07);
  EXPECT_TRUE(driver.ReadSample().ok());
  EXPECT_EQ(driver.uart_counts().garbage, 1u);
  EXPECT_EQ(driver.uart_counts().truncated, 1u);
  EXPECT_EQ(driver.uart_counts().status[0x07], 1u);
  EXPECT_EQ(driver.counts().samples, 3u);
  // A status a retry cannot cure fails at once, named.
  line.device().InjectFault(UartFault::kStatus, 0x04);
  EXPECT_EQ(driver.ReadSample().message(),
            "sample: read of 46 bytes at 0x08: byte 1: status 0x04 REGMAP_INVALID_ADDRESS (after "
            "1 attempt)");
}

TEST(Bno055Driver, SilenceFailsAndRecovers) {
  SimulatedUartLine line;
  Bno055Driver driver(line, {});
  line.device().set_silent(true);
  const Status start = driver.Start();
  EXPECT_EQ(start.code(), StatusCode::kUnavailable);
  EXPECT_EQ(start.message(),
            "PAGE_ID 0: write of 1 bytes at 0x07: byte 0: no reply within 100 ms (after 5 "
            "attempts)");
  line.device().set_silent(false);
  EXPECT_TRUE(driver.Start().ok());
}

TEST(Bno055Driver, AChipThatResetsIsStartedAgain) {
  SimulatedUartLine line;
  Bno055Driver driver(line, {});
  ASSERT_TRUE(driver.Start().ok());
  line.model().PowerOn(line.now());
  EXPECT_EQ(driver.ReadSample().code(), StatusCode::kUnavailable);  // deaf while it boots
  line.Pause(kBootTime);
  ASSERT_TRUE(driver.CheckHealth().ok());  // found in CONFIG: started again
  EXPECT_EQ(driver.counts().device_resets, 1u);
  EXPECT_EQ(driver.counts().starts, 2u);
  EXPECT_EQ(line.model().mode(), OperatingMode::kNdof);
  line.Pause(milliseconds(50));
  EXPECT_NEAR(driver.ReadSample().value().specific_force_m_s2[2], kStandardGravity, 0.15);
}

TEST(Bno055Driver, RunsAChipOnAPseudoTerminal) {
  PtyBno055 chip;
  serial::SerialPort port;
  ASSERT_TRUE(port.Open(chip.slave_path(), B115200).ok());
  FdTransport transport(port.fd());
  Bno055Driver driver(transport, {.mode = OperatingMode::kAmg});
  const Status started = driver.Start();
  ASSERT_TRUE(started.ok()) << started.message();
  EXPECT_EQ(chip.mode(), OperatingMode::kAmg);
  chip.InjectFault(UartFault::kGarbage);
  for (int i = 0; i < 10; ++i) {
    Result<Reading> sample = driver.ReadSample();
    ASSERT_TRUE(sample.ok()) << sample.message();
    EXPECT_NEAR(sample.value().specific_force_m_s2[2], kStandardGravity, 0.3);
  }
  EXPECT_EQ(driver.uart_counts().garbage, 1u);
}

}  // namespace
}  // namespace plexus::hand::bno055
