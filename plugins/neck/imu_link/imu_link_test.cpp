#include "neck/imu_link/imu_link.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <memory>

#include "common/serial/driver_test_fixture.h"
#include "neck/imu_link/simulated_imu.h"
#include "plexus/testing/captured_log.h"
#include "plexus/testing/component_harness.h"
#include "std/common/test_util.h"
#include "support/files.h"

namespace plexus::neck {
namespace {

using namespace std::chrono_literals;
using plexus::msg::ImuSample;
using plexus::msg::LinkHealth;
using plexus::msg::Scalar;
using plexus::testing::CapturedLog;
using plexus::testing::ComponentHarness;
using ::testing::Contains;
using ::testing::HasSubstr;

// Generous: the board and the driver share two busy cores with other builds and tests.
constexpr auto kTimeout = 10s;

class ImuLinkTest : public serial::DriverTestFixture {
 protected:
  ImuLinkTest() : DriverTestFixture(std::make_unique<ImuLink>(), {.timeout = kTimeout}) {}
  std::uint64_t Samples() { return harness_.Written("imu"); }
};

TEST(ImuLinkTopology, DeclaresItsPortsAndParameters) {
  ImuLink driver;
  std_blocks::test::ExpectPeriodic(driver, 200.0);
  std_blocks::test::ExpectPorts(
      driver,
      {{.name = "imu", .direction = PortDirection::kOutput, .type = "plexus::msg::ImuSample"},
       {.name = "inclination", .direction = PortDirection::kOutput},
       {.name = "orientation", .direction = PortDirection::kOutput},
       {.name = "health", .direction = PortDirection::kOutput, .type = "plexus::msg::LinkHealth"}});
  std::vector<std::string> bauds;
  for (const auto& choice : serial::kBaudRates) bauds.emplace_back(choice.name);
  std_blocks::test::ExpectParameters(
      driver,
      {{.name = "device", .type = ParameterType::kString, .default_value = "/dev/ttyACM0"},
       {.name = "baud", .type = ParameterType::kEnum, .default_value = "115200", .choices = bauds},
       {.name = "mode",
        .type = ParameterType::kEnum,
        .default_value = "binary",
        .choices = {"legacy", "binary"}},
       {.name = "poll_rate", .default_value = 40.0, .min = 0.1, .max = 500.0, .unit = "Hz"},
       {.name = "usb_latency", .default_value = 0.01, .min = 0.0, .max = 1.0, .unit = "s"},
       {.name = "stream_rate", .default_value = 200.0, .min = 1.0, .max = 200.0, .unit = "Hz"},
       {.name = "mag_axes",
        .type = ParameterType::kEnum,
        .default_value = "body_frame",
        .choices = {"body_frame", "sparkfun_legacy"}},
       {.name = "banner_timeout", .default_value = 10.0, .min = 0.0, .max = 120.0, .unit = "s"},
       {.name = "stale_deadline", .default_value = 0.1, .min = 0.005, .max = 10.0, .unit = "s"},
       {.name = "reconnect_interval",
        .default_value = 0.5,
        .min = 0.01,
        .max = 60.0,
        .unit = "s"}});
}

TEST_F(ImuLinkTest, RefusesLockstepRunsAndAnEmptyDevice) {
  ExpectRefusesLockstepRunsAndAnEmptyAddress(
      std::make_unique<ImuLink>(),
      "talks to the neck's Arduino, which a lockstep (--sim) run cannot wait for; run "
      "neck_imu_sim",
      "parameter device is empty: name the board's serial device");
}

TEST_F(ImuLinkTest, LegacyWaitsForTheBannerThenPollsAndPublishesTheAngles) {
  SimulatedImu board;
  board.set_angles_source([](double) { return imu::LegacyReading{12.34, 123.45}; });
  Start(board.slave_path(), {{"mode", "legacy"}, {"poll_rate", "100"}, {"stale_deadline", "2"}});
  ASSERT_TRUE(StepUntil([&] { return Health().connected(); }));
  board.Boot(300ms);  // the reset on opening, and the offsets' capture
  ASSERT_TRUE(StepUntil([&] { return harness_.Written("inclination") >= 30; }));
  EXPECT_FALSE(board.host_spoke_while_calibrating());
  EXPECT_EQ(harness_.Latest<Scalar>("inclination").value(), 12.34);
  EXPECT_EQ(harness_.Latest<Scalar>("orientation").value(), 123.45);
  EXPECT_EQ(Samples(), 0u);  // no raw data in legacy mode
  const LinkHealth health = Health();
  EXPECT_FALSE(health.stale());
  EXPECT_EQ(health.connects(), 1u);
  ExpectNoFaults(health);
  EXPECT_GE(board.requests_received(), 30u);

  // The board resets: its banner again is counted, and the polling goes on after it.
  board.Boot(100ms);
  const std::uint64_t before = harness_.Written("inclination");
  ASSERT_TRUE(StepUntil([&] {
    return Health().device_resets() == 1 && harness_.Written("inclination") >= before + 10;
  }));
}

TEST_F(ImuLinkTest, LegacyRepliesThatNeverComeAreMissedFramesAndGoStale) {
  SimulatedImu board;
  CapturedLog log;
  Start(board.slave_path(), {{"mode", "legacy"}, {"baud", "9600"}, {"usb_latency", "0"}});
  board.Boot();
  ASSERT_TRUE(StepUntil([&] { return harness_.Written("inclination") >= 5; }));
  board.Silence();
  ASSERT_TRUE(StepUntil([&] { return Health().stale() && Health().frames_missed() >= 3; }));
  // The lab's formula at 9600 baud: 1.2 * 8 * 20 / 9600 s.
  EXPECT_THAT(log.Lines(), Contains(HasSubstr("no reply to 'i' within 20.0 ms")));
  const std::uint64_t written = harness_.Written("inclination");
  for (int k = 0; k < 20; ++k) Step();
  EXPECT_EQ(harness_.Written("inclination"), written);  // stale: nothing is written
  board.Speak();
  ASSERT_TRUE(StepUntil([&] { return !Health().stale(); }));
  EXPECT_EQ(Health().stale_events(), 1u);
}

TEST_F(ImuLinkTest, BinaryStreamsRawSamplesInSiUnits) {
  SimulatedImu board;
  CapturedLog log;
  Start(board.slave_path(), {{"stale_deadline", "2"}});
  board.Boot();
  ASSERT_TRUE(StepUntil([&] { return Samples() >= 100; }));
  EXPECT_TRUE(board.binary_mode());
  EXPECT_THAT(log.Lines(), Contains(HasSubstr("firmware 1, MPU-9250 WHO_AM_I 0x71, AK8963 WIA "
                                              "0x48, streaming at 200 Hz")));
  const ImuSample sample = harness_.Latest<ImuSample>("imu");
  EXPECT_DOUBLE_EQ(sample.specific_force().z(), 9.80665);  // 16384 LSB at +-2 g
  EXPECT_EQ(sample.specific_force().x(), 0.0);
  // The board's AK8963 reads (0, 167, 247) LSB with ASA (176, 177, 165): body frame
  // (my, mx, -mz) at 0.15 uT per LSB times (ASA - 128) / 256 + 1.
  EXPECT_NEAR(sample.magnetic_field().x(), 167 * 0.15 * (1 + 49 / 256.0), 1e-12);
  EXPECT_EQ(sample.magnetic_field().y(), 0.0);
  EXPECT_NEAR(sample.magnetic_field().z(), -247 * 0.15 * (1 + 37 / 256.0), 1e-12);
  EXPECT_TRUE(sample.magnetic_field_new());
  EXPECT_EQ(sample.calibration().system(), 255);  // the MPU-9250 has no such status
  const LinkHealth health = Health();
  EXPECT_EQ(health.bad_checksum() + health.malformed() + health.truncated() +
                health.sequence_gaps() + health.device_resets(),
            0u);
  EXPECT_EQ(health.bytes_discarded(), 0u);
  EXPECT_EQ(board.faults_received(), 0u);  // what the host sent parses on the board
  EXPECT_EQ(harness_.Written("inclination"), 0u);
}

TEST_F(ImuLinkTest, TheLabsMagnetometerMappingKeepsZ) {
  SimulatedImu board;
  Start(board.slave_path(), {{"mag_axes", "sparkfun_legacy"}});
  board.Boot();
  ASSERT_TRUE(StepUntil([&] { return Samples() >= 1; }));
  EXPECT_NEAR(harness_.Latest<ImuSample>("imu").magnetic_field().z(), 247 * 0.15 * (1 + 37 / 256.0),
              1e-12);
}

TEST_F(ImuLinkTest, SamplesAreStampedWhenTheBoardTookThemFiveMillisecondsApart) {
  SimulatedImu board;
  Start(board.slave_path(), {{"stale_deadline", "2"}});
  board.Boot();
  // After the first samples, whose arrivals teach the driver the link's quickest delay.
  ASSERT_TRUE(StepUntil([&] { return Samples() >= 40; }));
  std::vector<std::uint64_t> stamps;
  std::uint64_t seen = Samples();
  ASSERT_TRUE(StepUntil([&] {
    if (Samples() != seen) {
      seen = Samples();
      stamps.push_back(harness_.Latest<ImuSample>("imu").header().stamp_ns());
    }
    return stamps.size() >= 50;
  }));
  // The harness keeps only the latest sample: each step's last one, steps about 2 ms apart, so
  // neighbours are whole numbers of 5 ms periods apart, give or take the arrival jitter the
  // smallest-delay estimate leaves.
  for (std::size_t k = 1; k < stamps.size(); ++k) {
    ASSERT_GT(stamps[k], stamps[k - 1]);
    const double periods = (stamps[k] - stamps[k - 1]) / 5e6;
    EXPECT_NEAR(periods, std::round(periods), 0.3) << k;
  }
}

TEST_F(ImuLinkTest, CountsEveryFaultOnTheHealthTopicAndKeepsTheGoodSamples) {
  SimulatedImu board;
  CapturedLog log;
  Start(board.slave_path(), {{"stale_deadline", "5"}});
  board.Boot();
  ASSERT_TRUE(StepUntil([&] { return Samples() >= 20; }));
  const auto samples_after = [&](std::uint64_t count) {
    const std::uint64_t target = Samples() + count;
    return StepUntil([&] { return Samples() >= target; });
  };

  const std::string garbage = "\xff\xfenoise\n";
  board.SendRaw(garbage);
  ASSERT_TRUE(StepUntil([&] { return Health().bytes_discarded() == garbage.size(); }));
  board.DamageNextSample();
  ASSERT_TRUE(StepUntil([&] { return Health().bad_checksum() == 1; }));
  ASSERT_TRUE(samples_after(5));
  // A cut frame is only known to be cut once the link has been quiet long enough: the board
  // falls silent after it.
  board.CutNextSample(10);
  ASSERT_TRUE(StepUntil([&] { return Health().truncated() == 1; }));
  board.Speak();
  ASSERT_TRUE(samples_after(5));
  board.SkipNextSamples(3);
  ASSERT_TRUE(samples_after(5));

  const LinkHealth health = Health();
  EXPECT_EQ(health.bad_checksum(), 1u);
  EXPECT_EQ(health.truncated(), 1u);
  EXPECT_EQ(health.malformed(), 0u);
  EXPECT_EQ(health.bytes_discarded(), garbage.size() + 33 + 10);  // a SAMPLE is 33 bytes
  // The damaged, the cut and the three skipped samples are missing from the sequence.
  EXPECT_EQ(health.sequence_gaps(), 3u);
  EXPECT_EQ(health.frames_missed(), 5u);
  EXPECT_EQ(health.device_resets(), 0u);
  EXPECT_EQ(health.disconnects(), 0u);
  // Nothing lost but those: every sample the board sent whole was published.
  board.Silence();
  ASSERT_TRUE(StepUntil([&] { return Samples() == board.samples_sent() - 2; }));
  const std::vector<std::string> lines = log.Lines();
  EXPECT_THAT(lines,
              Contains(HasSubstr("bytes outside any frame or line: \"\\xFF\\xFEnoise\\n\"")));
  EXPECT_THAT(lines, Contains(HasSubstr(": bad checksum in frame 10 03 00")));
  EXPECT_THAT(lines, Contains(HasSubstr("cut short (the link went quiet)")));
  EXPECT_THAT(lines, Contains(HasSubstr("(3 missing)")));
}

TEST_F(ImuLinkTest, AResetMidStreamIsCountedAndTheStreamResumes) {
  SimulatedImu board;
  CapturedLog log;
  Start(board.slave_path());
  board.Boot();
  ASSERT_TRUE(StepUntil([&] { return Samples() >= 20; }));
  // The board resets in the middle of a frame and calibrates again (the USB port was opened by
  // another program, a brown-out): the cut frame, a silence, the banner.
  board.CutNextSample(12);
  ASSERT_TRUE(StepUntil([&] { return Health().truncated() == 1; }));
  board.Boot(200ms);
  board.Speak();
  ASSERT_TRUE(StepUntil([&] { return Health().device_resets() == 1; }));
  const std::uint64_t before = Samples();
  ASSERT_TRUE(StepUntil([&] { return Samples() >= before + 50 && !Health().stale(); }));
  EXPECT_GE(board.hellos_received(), 2u);   // the driver switched the new boot to binary again
  EXPECT_GE(Health().stale_events(), 1u);   // 200 ms of calibration is past the 0.1 s deadline
  EXPECT_EQ(Health().sequence_gaps(), 0u);  // the new boot's counter restarts with its INFO
  EXPECT_THAT(log.Lines(), Contains(HasSubstr("the board reset (its banner again)")));
}

TEST_F(ImuLinkTest, ASilentBoardGoesStaleNothingIsWrittenThenItRecovers) {
  SimulatedImu board;
  CapturedLog log;
  Start(board.slave_path());
  board.Boot();
  ASSERT_TRUE(StepUntil([&] { return Samples() >= 20 && !Health().stale(); }));
  board.Silence();
  ASSERT_TRUE(StepUntil([&] { return Health().stale(); }));
  const std::uint64_t written = Samples();
  for (int k = 0; k < 20; ++k) Step();
  EXPECT_EQ(Samples(), written);
  EXPECT_THAT(log.Lines(), Contains(HasSubstr("no valid data from " + board.slave_path() +
                                              " for 0.1 s: outputs stale (nothing written)")));
  board.Speak();
  ASSERT_TRUE(StepUntil([&] { return !Health().stale() && Samples() > written; }));
  EXPECT_EQ(Health().stale_events(), 1u);
}

TEST_F(ImuLinkTest, StartsWithoutTheBoardAndReconnectsWhenItComesBack) {
  // The device is a link, as /dev/serial/by-id/... is: it appears and disappears with the board.
  testing::TemporaryDirectory directory;
  const std::string device = directory / "imu";
  const auto plug_in = [&](const SimulatedImu& board) {
    std::filesystem::create_symlink(board.slave_path(), directory / "imu.new");
    std::filesystem::rename(directory / "imu.new", device);  // atomic, as udev's
  };
  CapturedLog log;
  Start(device);
  ASSERT_TRUE(StepUntil([&] {
    const std::vector<std::string> lines = log.Lines();
    return std::any_of(lines.begin(), lines.end(), [&](const std::string& line) {
      return line.find("cannot open " + device + ": No such file or directory") !=
             std::string::npos;
    });
  }));
  EXPECT_FALSE(Health().connected());
  EXPECT_TRUE(Health().stale());

  auto first = std::make_unique<SimulatedImu>();
  plug_in(*first);
  first->Boot();
  ASSERT_TRUE(StepUntil([&] { return Samples() >= 10; }));
  first->Hangup();
  std::filesystem::remove(device);
  ASSERT_TRUE(StepUntil([&] { return !Health().connected(); }));
  EXPECT_TRUE(Health().stale());
  EXPECT_EQ(Health().disconnects(), 1u);

  SimulatedImu second;
  plug_in(second);
  second.Boot(100ms);
  const std::uint64_t before = Samples();
  ASSERT_TRUE(StepUntil([&] { return Samples() >= before + 10; }));
  const LinkHealth health = Health();
  EXPECT_TRUE(health.connected());
  EXPECT_FALSE(health.stale());
  EXPECT_EQ(health.connects(), 2u);
  EXPECT_EQ(health.device_resets(), 0u);  // a new connection's banner is a start, not a reset
}

TEST_F(ImuLinkTest, DeactivateSendsTheBoardBackToLegacyMode) {
  SimulatedImu board;
  Start(board.slave_path());
  board.Boot();
  ASSERT_TRUE(StepUntil([&] { return Samples() >= 5; }));
  harness_.Deactivate();
  EXPECT_TRUE(board.WaitFor([&] { return !board.binary_mode(); }, kTimeout));
}

TEST_F(ImuLinkTest, StepsAllocateNothing) {
  SimulatedImu board;
  Start(board.slave_path(), {{"stale_deadline", "2"}});
  board.Boot();
  ASSERT_TRUE(StepUntil([&] { return Samples() > 0; }));
  const std::uint64_t before = Samples();
  EXPECT_EQ(AllocationsInSteps(300), 0u);
  EXPECT_GT(Samples(), before + 100);  // the steps had samples to publish
}

}  // namespace
}  // namespace plexus::neck
