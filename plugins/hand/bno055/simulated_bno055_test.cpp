// File: hand/bno055/simulated_bno055_test.cpp
#include "hand/bno055/simulated_bno055.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <memory>
#include <numbers>
#include <string>
#include <vector>

#include "orientation/estimator_component/message_conversion.h"
#include "plexus/testing/component_harness.h"
#include "std/common/test_util.h"

namespace plexus::hand {
namespace {

using plexus::testing::ComponentHarness;
using ::testing::HasSubstr;

constexpr double kDeg = std::numbers::pi / 180.0;
constexpr TimeNs kPeriod = 10'000'000;  // the chip's 100 Hz
// The simulated hand's field (48 uT, dip 64 deg) in East-North-Up.
const Eigen::Vector3d kField =
    48.0 * Eigen::Vector3d(0.0, std::cos(64 * kDeg), -std::sin(64 * kDeg));

// The true motion of a sensor turning about up at `rate` from heading 0, at time t.
msg::ImuSample Motion(TimeNs t, double rate) {
  const Eigen::Matrix3d r =
      Eigen::AngleAxisd(rate * NsToSeconds(t), Eigen::Vector3d::UnitZ()).toRotationMatrix();
  msg::ImuSample sample;
  sample.header().stamp_ns(static_cast<std::uint64_t>(t));
  sample.angular_velocity(orientation::ToMessage(Eigen::Vector3d(0.0, 0.0, rate)));
  sample.specific_force(orientation::ToMessage(Eigen::Vector3d(0.0, 0.0, 9.80665)));
  sample.magnetic_field(orientation::ToMessage(r.transpose() * kField));
  return sample;
}

Eigen::Quaterniond Truth(TimeNs t, double rate) {
  return Eigen::Quaterniond(Eigen::AngleAxisd(rate * NsToSeconds(t), Eigen::Vector3d::UnitZ()));
}

class SimulatedBno055Test : public ::testing::Test {
 protected:
  // A fresh chip (samples stamped 0 take the graph's time: a new harness starts at 0 again).
  void Start(const std::vector<std::pair<std::string, std::string>>& parameters = {},
             std::uint64_t seed = 1) {
    harness_ = std::make_unique<ComponentHarness>(std::make_unique<SimulatedBno055>());
    for (const auto& [name, value] : parameters)
      ASSERT_TRUE(harness_->Set(name, value).ok()) << name;
    ASSERT_TRUE(harness_->Start({.simulated = true, .seed = seed}).ok());
  }
  SimulatedBno055& chip() { return harness_->component<SimulatedBno055>(); }
  // Steps sample k of a turn at `rate`; false when nothing came out.
  bool StepAt(int k, double rate = 0.0) {
    const TimeNs t = k * kPeriod;
    const std::uint64_t before = harness_->Written(chip().fusion());
    harness_->Feed(chip().motion(), Motion(t, rate));
    EXPECT_EQ(harness_->Step(t), StepResult::kOk) << "sample " << k;
    return harness_->Written(chip().fusion()) > before;
  }
  double ErrorDeg(int k, double rate) {
    const Eigen::Quaterniond q =
        orientation::FromMessage(harness_->Latest(chip().fusion()).orientation());
    return q.normalized().angularDistance(Truth(k * kPeriod, rate)) / kDeg;
  }
  const msg::ImuSample& Imu() { return harness_->Latest(chip().imu()); }

  std::unique_ptr<ComponentHarness> harness_ =
      std::make_unique<ComponentHarness>(std::make_unique<SimulatedBno055>());
};

TEST_F(SimulatedBno055Test, NothingComesOutBeforeTheModeSwitchThenOnePerSample) {
  Start();
  // NDOF is written at the first sample and takes 7 ms: that sample reads CONFIG.
  EXPECT_FALSE(StepAt(0));
  for (int k = 1; k < 50; ++k) EXPECT_TRUE(StepAt(k)) << k;
  EXPECT_EQ(harness_->Written(chip().imu()), 49u);
  EXPECT_EQ(Imu().header().stamp_ns(), static_cast<std::uint64_t>(49 * kPeriod));
}

TEST_F(SimulatedBno055Test, StartDelayHoldsTheChipInConfig) {
  Start({{"start_delay", "0.2"}});
  // NDOF written at 0.2 s (sample 20), running from sample 21.
  for (int k = 0; k <= 20; ++k) EXPECT_FALSE(StepAt(k)) << k;
  EXPECT_TRUE(StepAt(21));
  EXPECT_EQ(chip().chip().mode(), bno055::OperatingMode::kNdof);
}

TEST_F(SimulatedBno055Test, DataAreQuantisedToTheChipsLsbs) {
  Start();
  for (int k = 0; k < 20; ++k) StepAt(k, 0.3);
  const auto on_grid = [](double value, double lsb) {
    return std::abs(value * lsb - std::round(value * lsb)) < 1e-9;
  };
  const double gyr_lsb = 16.0 * 180.0 / std::numbers::pi;
  for (const double v : {Imu().specific_force().x(), Imu().specific_force().z()}) {
    EXPECT_TRUE(on_grid(v, 100.0)) << v;
  }
  EXPECT_TRUE(on_grid(Imu().angular_velocity().z(), gyr_lsb));
  EXPECT_TRUE(on_grid(Imu().magnetic_field().y(), 16.0));
  EXPECT_TRUE(on_grid(harness_->Latest(chip().fusion()).orientation().w(), 16384.0));
  // Not the truth itself: the noise is there.
  EXPECT_NE(Imu().angular_velocity().z(), 0.3);
  EXPECT_NEAR(Imu().angular_velocity().z(), 0.3, 0.01);
}

TEST_F(SimulatedBno055Test, MagnetometerIsNewEveryFifthSample) {
  Start();
  StepAt(0);
  std::vector<int> fresh;
  for (int k = 1; k <= 20; ++k) {
    StepAt(k, 0.5);
    if (Imu().magnetic_field_new()) fresh.push_back(k);
  }
  EXPECT_THAT(fresh, ::testing::ElementsAre(1, 6, 11, 16));
}

TEST_F(SimulatedBno055Test, RestoredOffsetsCompensateTheBiasesAndNoneLeavesThem) {
  const auto mean_z = [&] {
    double sum = 0.0;
    int n = 0;
    for (int k = 0; k < 300; ++k) {
      if (StepAt(k)) {
        sum += Imu().specific_force().z();
        ++n;
      }
    }
    return sum / n;
  };
  Start({{"acc_bias", "0, 0, 0.3"}});
  // 299 samples of noise 0.0116: the mean within 0.003 of the truth (4.5 sigma and half a LSB).
  EXPECT_NEAR(mean_z(), 9.80665, 0.003 + 0.005);
  Start({{"acc_bias", "0, 0, 0.3"}, {"calibration", "none"}});
  EXPECT_NEAR(mean_z(), 9.80665 + 0.3, 0.003 + 0.005);
}

TEST_F(SimulatedBno055Test, CalibStatOfTheGyroscopeRisesAtRest) {
  Start();
  std::vector<int> levels;
  for (int k = 0; k < 300; ++k) {
    StepAt(k);
    if (k % 50 == 49) levels.push_back(Imu().calibration().gyroscope());
  }
  // The model's rule: a level per third of 2 s at rest, counted from NDOF's first sample (k = 1):
  // 0.49, 0.99, 1.49 and 1.99 s at k = 49 ... 199, level 3 at 2 s.
  EXPECT_THAT(levels, ::testing::ElementsAre(0, 1, 2, 2, 3, 3));
  // The field never turns: no octants, the magnetometer and the system stay at 0.
  EXPECT_EQ(Imu().calibration().magnetometer(), 0);
  EXPECT_EQ(Imu().calibration().system(), 0);
}

TEST_F(SimulatedBno055Test, FusionFollowsRestAndATurn) {
  Start();
  for (int k = 0; k < 500; ++k) StepAt(k);
  // At rest, calibrated: the accelerometer's noise over Mahony's kp, within a degree.
  EXPECT_LT(ErrorDeg(499, 0.0), 1.5);
  Start();
  double worst = 0.0;
  for (int k = 0; k < 1000; ++k) {
    StepAt(k, 0.5);
    if (k > 200) worst = std::max(worst, ErrorDeg(k, 0.5));
  }
  EXPECT_LT(worst, 2.0);
  EXPECT_GT(worst, 0.0);
}

TEST_F(SimulatedBno055Test, DeterministicFromTheSeedAndDistinctPerSensor) {
  const auto run = [](const std::string& sensor, std::uint64_t seed) {
    ComponentHarness harness(std::make_unique<SimulatedBno055>());
    EXPECT_TRUE(harness.Set("sensor", sensor).ok());
    EXPECT_TRUE(harness.Start({.simulated = true, .seed = seed}).ok());
    auto& chip = static_cast<SimulatedBno055&>(harness.component());
    std::vector<double> out;
    for (int k = 0; k < 30; ++k) {
      harness.Feed(chip.motion(), Motion(k * kPeriod, 0.2));
      EXPECT_EQ(harness.Step(k * kPeriod), StepResult::kOk);
      if (k > 0) out.push_back(harness.Latest(chip.imu()).specific_force().x());
    }
    return out;
  };
  EXPECT_EQ(run("index_lower", 3), run("index_lower", 3));
  EXPECT_NE(run("index_lower", 3), run("index_upper", 3));
  EXPECT_NE(run("index_lower", 3), run("index_lower", 4));
}

TEST_F(SimulatedBno055Test, AStampGoingBackIsAnError) {
  Start();
  StepAt(0);
  StepAt(1);
  harness_->Feed(chip().motion(), Motion(kPeriod / 2, 0.0));
  EXPECT_EQ(harness_->Step(2 * kPeriod), StepResult::kError);
}

TEST_F(SimulatedBno055Test, AnUnknownSensorListsTheChoices) {
  const Status status = harness_->Set("sensor", "pinky");
  EXPECT_FALSE(status.ok());
  EXPECT_THAT(status.message(), HasSubstr("little_upper"));
}

TEST_F(SimulatedBno055Test, StepsAllocateNothing) {
  Start();
  StepAt(0);  // the process' first log line, if any, before counting
  const std::uint64_t allocations = std_blocks::test::AllocationsInSteps(
      *harness_, 2000, kPeriod, kPeriod,
      [&](int k) { harness_->Feed(chip().motion(), Motion((k + 1) * kPeriod, 0.4)); });
  EXPECT_EQ(allocations, 0u);
}

}  // namespace
}  // namespace plexus::hand
