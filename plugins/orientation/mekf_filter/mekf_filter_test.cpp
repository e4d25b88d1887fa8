#include "orientation/mekf_filter/mekf_filter.h"

#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <numbers>

#include "orientation/estimator_component/estimator_test_support.h"
#include "plexus/testing/component_harness.h"
#include "std/common/test_util.h"

namespace plexus::orientation {
namespace {

using std_blocks::test::ExpectedPort;
using std_blocks::test::kInfinity;

constexpr double kPi = std::numbers::pi;

using MekfComponentTest = test::EstimatorComponentTest<MekfComponent, Mekf, MekfOptions>;

TEST_F(MekfComponentTest, DeclaresWhatTheReadmeLists) {
  ExpectPortsWithDiagnostics();
  ExpectParametersAfterTheBases({
      {.name = "gyr_noise_rad_s",
       .type = ParameterType::kRealArray,
       .default_value = std::vector<double>{0.05, 0.05, 0.05},
       .min = 0.0,
       .unit = "rad/s"},
      {.name = "acc_noise_m_s2", .default_value = 0.5, .min = 1e-6, .unit = "m/s^2"},
      {.name = "mag_noise", .default_value = 0.05, .min = 1e-6},
      {.name = "initial_std_rad", .default_value = 10.0 * kPi / 180.0, .min = 1e-6, .unit = "rad"},
      {.name = "rejected_gyr_std_rad_s", .default_value = 5.0, .min = 0.0, .unit = "rad/s"},
      {.name = "max_interval_s", .default_value = 0.5, .min = 1e-6, .unit = "s"},
      {.name = "use_magnetometer", .type = ParameterType::kBool, .default_value = true},
      {.name = "magnetometer_heading_only", .type = ParameterType::kBool, .default_value = false},
      {.name = "initialization",
       .type = ParameterType::kEnum,
       .default_value = std::string("quest"),
       .choices = {"quest", "triad"}},
      {.name = "initialization_samples",
       .type = ParameterType::kInteger,
       .default_value = std::int64_t{1},
       .min = 1,
       .max = 100000},
      {.name = "quest_acc_weight", .default_value = 0.9, .min = 1e-6},
      {.name = "quest_mag_weight", .default_value = 0.1, .min = 1e-6},
      {.name = "measure_dip", .type = ParameterType::kBool, .default_value = true},
      {.name = "magnetic_dip_rad",
       .default_value = 0.0,
       .min = -kPi / 2,
       .max = kPi / 2,
       .unit = "rad"},
      {.name = "min_calibration",
       .type = ParameterType::kInteger,
       .default_value = std::int64_t{2},
       .min = 0,
       .max = 3},
      {.name = "max_field_norm_deviation", .default_value = 0.1, .min = 0.0},
      {.name = "max_field_dip_deviation_rad",
       .default_value = 10.0 * kPi / 180.0,
       .min = 0.0,
       .unit = "rad"},
      {.name = "max_gyr_jump_rad_s", .default_value = 5.0, .min = 0.0, .unit = "rad/s"},
      {.name = "gyr_range_rad_s",
       .default_value = 2000.0 * kPi / 180.0,
       .min = 1e-6,
       .unit = "rad/s"},
      {.name = "saturation_fraction", .default_value = 0.95, .min = 1e-6, .max = 1.0},
      {.name = "max_rate_for_acc_rad_s", .default_value = 1.0, .min = 0.0, .unit = "rad/s"},
      {.name = "max_acc_norm_deviation_m_s2", .default_value = 0.5, .min = 0.0, .unit = "m/s^2"},
      {.name = "gravity_m_s2", .default_value = 9.81, .min = 1e-6, .unit = "m/s^2"},
  });
}

TEST_F(MekfComponentTest, ByDefaultRunsTheFilterWithItsDefaults) { ExpectRunsTheFilter({}, {}); }

TEST_F(MekfComponentTest, PassesTheNoiseAndInitialisationOn) {
  MekfOptions options;
  options.gyr_noise_rad_s = {0.01, 0.02, 0.03};
  options.acc_noise_m_s2 = 2.0;
  options.mag_noise = 0.2;
  options.initial_std_rad = 0.5;
  options.initialization = AttitudeMethod::kTriad;
  options.initialization_samples = 3;
  options.magnetic_dip_rad = 1.0;
  options.magnetometer_heading_only = true;
  ExpectRunsTheFilter({{"gyr_noise_rad_s", "0.01, 0.02, 0.03"},
                       {"magnetometer_heading_only", "true"},
                       {"acc_noise_m_s2", "2"},
                       {"mag_noise", "0.2"},
                       {"initial_std_rad", "0.5"},
                       {"initialization", "triad"},
                       {"initialization_samples", "3"},
                       {"measure_dip", "false"},
                       {"magnetic_dip_rad", "1"}},
                      options);
}

TEST_F(MekfComponentTest, PassesThePlausibilityThresholdsOn) {
  MekfOptions options;
  options.use_magnetometer = false;
  options.plausibility.max_rate_for_acc_rad_s = 0.5;
  options.plausibility.max_acc_norm_deviation_m_s2 = 0.1;
  options.plausibility.gravity_m_s2 = 9.8;
  options.plausibility.max_gyr_jump_rad_s = 1e-3;
  ExpectRunsTheFilter({{"use_magnetometer", "false"},
                       {"max_rate_for_acc_rad_s", "0.5"},
                       {"max_acc_norm_deviation_m_s2", "0.1"},
                       {"gravity_m_s2", "9.8"},
                       {"max_gyr_jump_rad_s", "0.001"}},
                      options);
}

TEST_F(MekfComponentTest, PublishesTheFiltersCovarianceWithEachEstimate) {
  ASSERT_TRUE(harness_.Start().ok());
  Mekf mekf;
  for (std::size_t k = 0; k < 50; ++k) {
    harness_.Feed(component().imu(), samples_[k]);
    ASSERT_EQ(harness_.Step(static_cast<TimeNs>(samples_[k].header().stamp_ns())), StepResult::kOk);
    if (k == 0) {
      mekf.Initialize(FromMessage(samples_[k]));
    } else {
      mekf.Update(FromMessage(samples_[k]), 0.01);
    }
  }
  const Eigen::Matrix3d expected = mekf.OrientationCovariance();
  const auto& covariance = harness_.Latest(component().estimate()).covariance();
  for (int i = 0; i < 9; ++i) EXPECT_NEAR(covariance[i], expected(i / 3, i % 3), 1e-15) << i;
  EXPECT_LT(covariance[0], 1e-3);  // shrunk from (10 deg)^2 = 0.03
}

TEST_F(MekfComponentTest, EachPlausibilityVerdictIsVisibleOnTheDiagnostics) {
  ASSERT_TRUE(harness_.Start().ok());
  std::uint64_t stamp_ns = 1'000'000'000;
  Eigen::Vector3d rate = Eigen::Vector3d::Zero();
  Eigen::Vector3d force(0, 0, 9.81);
  Eigen::Vector3d field(0, 20, -40);
  std::uint8_t acc_calibration = kCalibrationUnknown;
  auto next = [&] {
    msg::ImuSample sample;
    sample.header().stamp_ns(stamp_ns += test::kPeriodNs);
    sample.angular_velocity(ToMessage(rate));
    sample.specific_force(ToMessage(force));
    field.x() += 1e-6;  // a new value each time, never a repeated one
    sample.magnetic_field(ToMessage(field));
    sample.magnetic_field_new(true);
    sample.calibration().gyroscope(kCalibrationUnknown);
    sample.calibration().accelerometer(acc_calibration);
    sample.calibration().magnetometer(3);
    sample.calibration().system(kCalibrationUnknown);
    return sample;
  };
  const msg::OrientationDiagnostics* d = &Diagnose(next());  // the start
  EXPECT_FALSE(d->gyroscope_used());
  d = &Diagnose(next());
  EXPECT_TRUE(d->gyroscope_used() && d->accelerometer_used() && d->magnetometer_used());
  EXPECT_EQ(d->header().stamp_ns(), stamp_ns);

  acc_calibration = 1;
  d = &Diagnose(next());
  EXPECT_TRUE(d->calibration().rejected());
  EXPECT_FALSE(d->accelerometer_used());
  EXPECT_TRUE(d->magnetometer_used());
  EXPECT_EQ(d->calibration().rejections(), 1u);
  acc_calibration = kCalibrationUnknown;

  force = {0, 0, 11.0};
  d = &Diagnose(next());
  EXPECT_TRUE(d->acceleration_norm().rejected());
  EXPECT_FALSE(d->calibration().rejected());
  EXPECT_EQ(d->calibration().rejections(), 1u);
  force = {0, 0, 9.81};

  field = {0, 30, -60};  // the norm 50 % up
  d = &Diagnose(next());
  EXPECT_TRUE(d->magnetic_norm().rejected());
  EXPECT_FALSE(d->magnetometer_used());
  field = {0, 40, -20};  // the norm as before, the dip 37 deg instead of 63
  d = &Diagnose(next());
  EXPECT_TRUE(d->magnetic_dip().rejected());
  EXPECT_FALSE(d->magnetic_norm().rejected());
  field = {0, 20, -40};

  rate = {0, 0, 6.0};  // a jump of 6 rad/s, and too fast for the accelerometer
  d = &Diagnose(next());
  EXPECT_TRUE(d->gyroscope_spike().rejected());
  EXPECT_TRUE(d->rotation_rate().rejected());
  EXPECT_FALSE(d->gyroscope_used());
  rate = {0, 0, 34.0};  // beyond 95 % of 2000 deg/s
  d = &Diagnose(next());
  EXPECT_TRUE(d->gyroscope_saturation().rejected());
  EXPECT_FALSE(d->gyroscope_spike().rejected());
  rate = Eigen::Vector3d::Zero();
  d = &Diagnose(next());  // the jump back is a spike too
  d = &Diagnose(next());
  EXPECT_TRUE(d->gyroscope_used() && d->accelerometer_used() && d->magnetometer_used());

  for (const msg::PlausibilityCheck& check :
       {d->calibration(), d->magnetic_norm(), d->magnetic_dip(), d->gyroscope_saturation(),
        d->acceleration_norm()}) {
    EXPECT_FALSE(check.rejected());
    EXPECT_EQ(check.rejections(), 1u);
  }
  EXPECT_EQ(d->gyroscope_spike().rejections(), 2u);
  EXPECT_EQ(d->rotation_rate().rejections(), 2u);
  EXPECT_FALSE(d->at_rest());
  EXPECT_EQ(d->gyroscope_bias().z(), 0.0);
}

TEST_F(MekfComponentTest, SixDimensionalNeverUsesTheMagnetometer) {
  ExpectSixDimensionalNeverUsesTheMagnetometer();
}

TEST_F(MekfComponentTest, StepAllocatesNothing) {
  ExpectStepsAllocateNothingAndDiagnoseEverySample();
}

}  // namespace
}  // namespace plexus::orientation
