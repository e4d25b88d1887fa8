// hand/SensorHub against the simulated hub on a real PTY and on real loopback UDP sockets, on the
// wall clock (the driver's link thread is real).
#include "hand/sensor_hub/sensor_hub.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <memory>
#include <mutex>
#include <numbers>
#include <thread>
#include <vector>

#include "hand/sensor_hub/bno055_source.h"
#include "hand/sensor_hub/simulated_hub.h"
#include "plexus/testing/allocation_counter.h"
#include "plexus/testing/component_harness.h"
#include "support/udp_ports.h"

namespace plexus::hand {
namespace {

using namespace std::chrono_literals;
using hub::SimulatedHub;
using plexus::msg::HubSensorHealth;
using plexus::msg::ImuSample;
using plexus::msg::LinkHealth;
using plexus::msg::OrientationEstimate;
using plexus::testing::ComponentHarness;
using ::testing::HasSubstr;
using Clock = std::chrono::steady_clock;

// Generous: the hub and the driver share two busy cores with other builds and tests.
constexpr auto kTimeout = 10s;

class SensorHubTest : public ::testing::Test {
 protected:
  void Start(const std::string& link,
             std::initializer_list<std::pair<const char*, std::string>> parameters = {}) {
    ASSERT_TRUE(harness_.Set("link", link).ok());
    ASSERT_TRUE(harness_.Set("reconnect_interval", "0.05").ok());
    for (const auto& [name, value] : parameters) {
      ASSERT_TRUE(harness_.Set(name, value).ok()) << name;
    }
    const Status status = harness_.Start();
    ASSERT_TRUE(status.ok()) << status.message();
  }
  StepResult Step() {
    return harness_.Step(
        std::chrono::duration_cast<std::chrono::nanoseconds>(Clock::now() - started_).count() + 1);
  }
  bool StepUntil(const std::function<bool()>& done, std::chrono::milliseconds timeout = kTimeout) {
    const Clock::time_point deadline = Clock::now() + timeout;
    while (Clock::now() < deadline) {
      EXPECT_EQ(Step(), StepResult::kOk);
      if (done()) return true;
      std::this_thread::sleep_for(2ms);
    }
    return false;
  }
  LinkHealth Health() { return harness_.Latest<LinkHealth>("health"); }
  HubSensorHealth Sensors() { return harness_.Latest<HubSensorHealth>("sensor_health"); }
  std::uint64_t Samples(const char* name = "imu_palm") { return harness_.Written(name); }

  const Clock::time_point started_ = Clock::now();
  ComponentHarness harness_{std::make_unique<SensorHub>()};
};

TEST(HubLink, ParsesSerialAndUdpAndSaysWhatIsValid) {
  HubLinkAddress address;
  ASSERT_TRUE(ParseHubLink("serial:/dev/ttyACM0?baud=2000000", address).ok());
  EXPECT_FALSE(address.udp);
  EXPECT_EQ(address.device, "/dev/ttyACM0");
  EXPECT_EQ(address.baud, B2000000);
  ASSERT_TRUE(ParseHubLink("udp:0.0.0.0:7781?hub=192.168.1.50:7782", address).ok());
  EXPECT_TRUE(address.udp);
  EXPECT_EQ(address.bind, "0.0.0.0");
  EXPECT_EQ(address.port, 7781);
  EXPECT_EQ(address.hub, "192.168.1.50:7782");
  EXPECT_THAT(ParseHubLink("tcp:1.2.3.4:5", address).message(),
              HasSubstr("parameter link \"tcp:1.2.3.4:5\": it starts with neither serial: nor "
                        "udp:; valid: serial:DEVICE[?baud=N]"));
  EXPECT_THAT(ParseHubLink("serial:/dev/x?baud=12", address).message(),
              HasSubstr("baud 12 is not one of 9600, 19200"));
  EXPECT_THAT(ParseHubLink("udp:localhost:7781", address).message(),
              HasSubstr("\"localhost:7781\" is not ADDRESS:PORT (IPv4)"));
  EXPECT_THAT(ParseHubLink("udp:0.0.0.0:1?peer=x", address).message(),
              HasSubstr("unknown option \"peer\" (udp: hub)"));
}

TEST_F(SensorHubTest, RefusesLockstepRuns) {
  ASSERT_TRUE(harness_.Set("link", "udp:127.0.0.1:0").ok());
  EXPECT_THAT(harness_.Configure({.simulated = true}).message(),
              HasSubstr("run hand_hub_sim for a hub on a pseudo-terminal or UDP"));
}

TEST_F(SensorHubTest, SerialSetsTheModeAndPublishesElevenSensorsInHostTime) {
  SimulatedHub hub(SimulatedHub::Transport::kSerial);
  Start("serial:" + hub.serial_path(), {{"mode", "imu"}, {"rate", "50"}, {"stale_deadline", "2"}});
  ASSERT_TRUE(StepUntil([&] {
    for (const std::string_view name : kSensorNames) {
      if (harness_.Written("imu_" + std::string(name)) < 50) return false;
    }
    return true;
  }));
  EXPECT_EQ(hub.opr_mode(), hub::kModeImu);
  EXPECT_EQ(hub.rate_hz(), 50);
  const ImuSample sample = harness_.Latest<ImuSample>("imu_little_upper");
  EXPECT_NEAR(sample.specific_force().z(), 9.81, 0.05);
  EXPECT_NEAR(sample.magnetic_field().y(), 20.0, 0.5);
  EXPECT_EQ(sample.calibration().system(), 3);
  // Stamped when the hub read it, in host time: before now, and not long before (generous: the
  // hub's thread may wait on a loaded machine).
  const auto now_ns =
      std::chrono::duration_cast<std::chrono::nanoseconds>(Clock::now() - started_).count();
  EXPECT_LT(static_cast<std::int64_t>(sample.header().stamp_ns()), now_ns);
  EXPECT_GT(static_cast<std::int64_t>(sample.header().stamp_ns()), now_ns - 5'000'000'000);
  const OrientationEstimate q = harness_.Latest<OrientationEstimate>("orientation_palm");
  EXPECT_DOUBLE_EQ(q.orientation().w(), 1.0);
  EXPECT_TRUE(std::isnan(q.covariance()[0]));
  const LinkHealth health = Health();
  EXPECT_TRUE(health.connected());
  EXPECT_FALSE(health.stale());
  EXPECT_EQ(health.bad_checksum() + health.malformed() + health.truncated(), 0u);
  const HubSensorHealth sensors = Sensors();
  for (std::size_t id = 0; id < kSensorCount; ++id) {
    EXPECT_TRUE(sensors.present()[id]) << id;
    EXPECT_EQ(sensors.missing()[id] + sensors.stuck()[id] + sensors.bus_errors()[id], 0u) << id;
  }
}

TEST_F(SensorHubTest, UdpOneFramePerDatagram) {
  const auto [host_port, unused] = plexus::testing::FreeUdpPorts();
  SimulatedHub hub(SimulatedHub::Transport::kUdp, host_port);
  Start("udp:127.0.0.1:" + std::to_string(host_port), {{"mode", "amg"}, {"stale_deadline", "2"}});
  ASSERT_TRUE(StepUntil(
      [&] { return Samples("imu_ring_upper") >= 50 && hub.opr_mode() == hub::kModeAmg; }));
  // AMG has no fusion: no orientation.
  ASSERT_TRUE(StepUntil([&] { return Samples("imu_ring_upper") >= 150; }));
  EXPECT_LT(harness_.Written("orientation_ring_upper"), 100u);
  EXPECT_GE(hub.commands_received(), 1u);
  EXPECT_EQ(Health().bad_checksum(), 0u);
}

// hand_hub_sim --stimulus-log's hook: every IMU_FRAME once, in order, stamped on the steady clock
// after it went out (so after the host could read it: the host's sample arrives after the stamp
// only by the time between sendto returning and the observer's clock read, which is the wrong
// way for a stamp to fool a latency figure).
TEST_F(SensorHubTest, TheFrameObserverSeesEachImuFrameOnceAfterItWasSent) {
  const auto [host_port, unused] = plexus::testing::FreeUdpPorts();
  SimulatedHub hub(SimulatedHub::Transport::kUdp, host_port);
  std::mutex mutex;
  std::vector<std::pair<std::uint32_t, Clock::time_point>> seen;
  const Clock::time_point before = Clock::now();
  hub.set_frame_observer([&](const hub::ImuFrame& frame, Clock::time_point sent) {
    const std::lock_guard lock(mutex);
    seen.emplace_back(frame.sample_counter, sent);
  });
  Start("udp:127.0.0.1:" + std::to_string(host_port));
  ASSERT_TRUE(StepUntil([&] { return Samples("imu_palm") >= 20; }));
  hub.set_frame_observer(nullptr);
  const Clock::time_point after = Clock::now();
  const std::lock_guard lock(mutex);
  ASSERT_GE(seen.size(), 20u);
  EXPECT_LE(seen.size(), hub.frames_sent());
  for (std::size_t i = 1; i < seen.size(); ++i) {
    EXPECT_EQ(seen[i].first, seen[i - 1].first + 1) << i;
    EXPECT_GE(seen[i].second, seen[i - 1].second) << i;
  }
  EXPECT_GE(seen.front().second, before);
  EXPECT_LE(seen.back().second, after);
}

TEST_F(SensorHubTest, BehindBno055RegisterModelsGivesTheirLsbsAndFusion) {
  const auto [host_port, unused] = plexus::testing::FreeUdpPorts();
  SimulatedHub hub(SimulatedHub::Transport::kUdp, host_port);
  for (std::size_t id = 0; id < kSensorCount; ++id) {
    hub.set_source(id, std::make_unique<hub::Bno055Source>(id));
  }
  Start("udp:127.0.0.1:" + std::to_string(host_port), {{"stale_deadline", "2"}});
  std::uint64_t fresh = 0, samples = 0;
  std::uint64_t seen = 0;
  ASSERT_TRUE(StepUntil([&] {
    const std::uint64_t written = Samples("imu_index_upper");
    if (written > seen) {
      seen = written;
      ++samples;
      if (harness_.Latest<ImuSample>("imu_index_upper").magnetic_field_new()) ++fresh;
    }
    return written >= 150;
  }));
  const ImuSample sample = harness_.Latest<ImuSample>("imu_index_upper");
  // Register-true: whole LSBs of the chip's 100 LSB per m/s^2 and 16 per uT.
  const double acc_lsb = sample.specific_force().z() * 100.0;
  EXPECT_NEAR(acc_lsb, std::round(acc_lsb), 1e-6);
  EXPECT_NEAR(sample.specific_force().z(), 9.80665, 0.05);
  const double mag_lsb = sample.magnetic_field().z() * 16.0;
  EXPECT_NEAR(mag_lsb, std::round(mag_lsb), 1e-6);
  // The chip's own CALIB_STAT, not RestingSource's 3s: a field that never turns leaves the
  // magnetometer at 0.
  EXPECT_EQ(sample.calibration().magnetometer(), 0);
  // The chip's fusion at rest, flat, x east: the identity within a degree, and not exactly it.
  const OrientationEstimate q = harness_.Latest<OrientationEstimate>("orientation_index_upper");
  const Eigen::Quaterniond fused(q.orientation().w(), q.orientation().x(), q.orientation().y(),
                                 q.orientation().z());
  EXPECT_LT(fused.normalized().angularDistance(Eigen::Quaterniond::Identity()),
            std::numbers::pi / 180.0);
  EXPECT_NE(q.orientation().w(), 1.0);
  // The field at 20 Hz: about one sample in five of those this loop saw is new (the loop may
  // miss samples between its steps, never invent them).
  EXPECT_GT(fresh, 0u);
  EXPECT_LT(fresh, samples);
}

TEST_F(SensorHubTest, CountsEachFaultPerSensorAndKeepsGoing) {
  SimulatedHub hub(SimulatedHub::Transport::kSerial);
  Start("serial:" + hub.serial_path(), {{"stale_deadline", "0.2"}, {"stuck_frames", "5"}});
  ASSERT_TRUE(StepUntil([&] { return Samples() >= 20; }));
  hub.SetMissing(3, true);
  hub.SetStuck(5, true);
  hub.BusErrors(7, 10);
  hub.DamageNextFrames(3);
  ASSERT_TRUE(StepUntil([&] {
    const HubSensorHealth s = Sensors();
    // The damaged frames may hold up to three of the bus errors.
    return s.missing()[3] >= 20 && s.stuck()[5] >= 20 && s.bus_errors()[7] >= 7 &&
           Health().bad_checksum() >= 3;
  }));
  HubSensorHealth s = Sensors();
  EXPECT_LE(s.bus_errors()[7], 10u);
  EXPECT_FALSE(s.present()[3]);
  EXPECT_EQ(s.missing()[4] + s.stuck()[4] + s.bus_errors()[4], 0u);
  const std::uint64_t middle = Samples("imu_middle_upper");
  // Silence: stale, then the hub resets and speaks again; the driver sets the mode again.
  hub.Silence();
  ASSERT_TRUE(StepUntil([&] { return Health().stale(); }));
  const std::uint64_t commands = hub.commands_received();
  hub.Reset();
  hub.Speak();
  ASSERT_TRUE(StepUntil([&] { return !Health().stale() && Health().device_resets() >= 1; }));
  EXPECT_TRUE(hub.WaitFor([&] { return hub.commands_received() > commands; }, kTimeout));
  ASSERT_TRUE(StepUntil([&] { return Samples("imu_middle_upper") > middle + 20; }));
  EXPECT_EQ(Health().stale_events(), 1u);
}

TEST_F(SensorHubTest, SavesAndRestoresCalibrationByUniqueId) {
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("hub_calib_" + std::to_string(getpid()));
  std::filesystem::remove_all(dir);
  {
    SimulatedHub hub(SimulatedHub::Transport::kSerial);
    Start("serial:" + hub.serial_path(), {{"calibration_dir", dir.string()}});
    // The resting source is fully calibrated: every sensor's blob is fetched and saved.
    ASSERT_TRUE(StepUntil([&] {
      std::size_t files = 0;
      if (std::filesystem::exists(dir)) {
        for ([[maybe_unused]] const auto& f : std::filesystem::directory_iterator(dir)) ++files;
      }
      return files == kSensorCount;
    }));
    harness_.Deactivate();
  }
  std::ifstream palm(dir / "bno055-a0000000000000000000000000000000.calib");
  std::string hex;
  palm >> hex;
  EXPECT_EQ(hex, std::string(42, '0') + "40");
  // A new hub (as after a power cycle) gets each blob back.
  SimulatedHub hub(SimulatedHub::Transport::kSerial);
  ComponentHarness second(std::make_unique<SensorHub>());
  ASSERT_TRUE(second.Set("link", "serial:" + hub.serial_path()).ok());
  ASSERT_TRUE(second.Set("calibration_dir", dir.string()).ok());
  ASSERT_TRUE(second.Start().ok());
  EXPECT_TRUE(hub.WaitFor([&] { return hub.calibration(10).has_value(); }, kTimeout));
  EXPECT_EQ(hub.calibration(10).value()[21], 0x4A);
  second.Deactivate();
  std::filesystem::remove_all(dir);
}

TEST_F(SensorHubTest, AChipOnARestoredProfileIsReportedCalibratedTheOthersAsTheyAre) {
  // A BNO055 lying still after a restore keeps its accelerometer's and magnetometer's CALIB_STAT
  // at 0 (no six faces, no turning field): behind the register models, a sensor whose saved
  // profile the hub acknowledged is calibrated (3, 3, 3), the others give the chip's own fields.
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("hub_profile_" + std::to_string(getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  const auto [host_port, unused] = plexus::testing::FreeUdpPorts();
  SimulatedHub hub(SimulatedHub::Transport::kUdp, host_port);
  for (std::size_t id = 0; id < kSensorCount; ++id) {
    hub.set_source(id, std::make_unique<hub::Bno055Source>(id));
  }
  // ring_upper's (id 8) profile, under its UNIQUE_ID.
  std::ofstream(dir / "bno055-a0000000000000000000000000000008.calib")
      << std::string(44, '0') << "\n";
  Start("udp:127.0.0.1:" + std::to_string(host_port),
        {{"stale_deadline", "2"}, {"calibration_dir", dir.string()}});
  ASSERT_TRUE(hub.WaitFor([&] { return hub.calibration(8).has_value(); }, kTimeout));
  ASSERT_TRUE(StepUntil([&] {
    return Samples("imu_ring_upper") > 0 && Samples("imu_ring_lower") > 0 &&
           harness_.Latest<ImuSample>("imu_ring_upper").calibration().accelerometer() == 3;
  }));
  const ImuSample restored = harness_.Latest<ImuSample>("imu_ring_upper");
  EXPECT_EQ(restored.calibration().gyroscope(), 3);
  EXPECT_EQ(restored.calibration().magnetometer(), 3);
  const ImuSample other = harness_.Latest<ImuSample>("imu_ring_lower");
  EXPECT_EQ(other.calibration().accelerometer(), 0);
  EXPECT_EQ(other.calibration().magnetometer(), 0);
  harness_.Deactivate();
  std::filesystem::remove_all(dir);
}

TEST_F(SensorHubTest, StepsAllocateNothing) {
  SimulatedHub hub(SimulatedHub::Transport::kSerial);
  Start("serial:" + hub.serial_path(), {{"stale_deadline", "2"}});
  ASSERT_TRUE(StepUntil([&] { return Samples() > 0; }));
  std::uint64_t allocations = 0;
  const std::uint64_t before = Samples();
  for (int k = 0; k < 300; ++k) {
    plexus::testing::AllocationScope scope;
    const StepResult result = Step();
    allocations += scope.allocations();
    ASSERT_EQ(result, StepResult::kOk);
    std::this_thread::sleep_for(2ms);
  }
  EXPECT_EQ(allocations, 0u);
  EXPECT_GT(Samples(), before + 30);
}

}  // namespace
}  // namespace plexus::hand
