#include "orientation/bias_aware_filter/bias_aware_filter.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <memory>
#include <numbers>
#include <string>
#include <utility>
#include <vector>

#include "orientation/estimator_component/estimator_test_support.h"
#include "plexus/testing/component_harness.h"
#include "std/common/test_util.h"

namespace plexus::orientation {
namespace {

constexpr double kPi = std::numbers::pi;

using BiasAwareComponentTest =
    test::EstimatorComponentTest<BiasAwareComponent, BiasAwareFilter, BiasAwareOptions>;

TEST_F(BiasAwareComponentTest, DeclaresWhatTheReadmeLists) {
  ExpectPortsWithDiagnostics();
  const double deg = kPi / 180.0;
  ExpectParametersAfterTheBases({
      {.name = "use_magnetometer", .type = ParameterType::kBool, .default_value = true},
      {.name = "acc_tau_s", .default_value = 3.0, .min = 1e-3, .unit = "s"},
      {.name = "mag_tau_s", .default_value = 9.0, .min = 1e-3, .unit = "s"},
      {.name = "mag_heading_error_rad", .default_value = 2 * deg, .min = 0.0, .unit = "rad"},
      {.name = "bias_initial_std_rad_s", .default_value = 0.5 * deg, .min = 1e-9, .unit = "rad/s"},
      {.name = "bias_random_walk_rad_s_sqrt_s",
       .default_value = 0.01 * deg,
       .min = 0.0,
       .unit = "rad/s/sqrt(s)"},
      {.name = "bias_limit_rad_s", .default_value = 2 * deg, .min = 0.0, .unit = "rad/s"},
      {.name = "rest_gyr_noise_density",
       .default_value = 0.03 * deg,
       .min = 1e-9,
       .unit = "rad/s/sqrt(Hz)"},
      {.name = "motion_bias_estimation", .type = ParameterType::kBool, .default_value = true},
      {.name = "motion_bias_std_rad_s", .default_value = 0.1 * deg, .min = 1e-9, .unit = "rad/s"},
      {.name = "rest_min_s", .default_value = 1.5, .min = 0.0, .unit = "s"},
      {.name = "rest_reference_tau_s", .default_value = 0.5, .min = 1e-3, .unit = "s"},
      {.name = "rest_max_gyr_deviation_rad_s",
       .default_value = 2 * deg,
       .min = 0.0,
       .unit = "rad/s"},
      {.name = "rest_max_acc_deviation_m_s2", .default_value = 0.5, .min = 0.0, .unit = "m/s^2"},
      {.name = "rest_max_rate_rad_s", .default_value = 2 * deg, .min = 0.0, .unit = "rad/s"},
      {.name = "gyr_saturation_rad_s",
       .default_value = 0.95 * 2000 * deg,
       .min = 1e-6,
       .unit = "rad/s"},
      {.name = "max_interval_s", .default_value = 0.5, .min = 1e-6, .unit = "s"},
      {.name = "mag_max_norm_deviation", .default_value = 0.1, .min = 0.0},
      {.name = "mag_max_dip_deviation_rad", .default_value = 10 * deg, .min = 0.0, .unit = "rad"},
      {.name = "mag_reference_tau_s", .default_value = 20.0, .min = 1e-3, .unit = "s"},
      {.name = "mag_new_field_s", .default_value = 20.0, .min = 0.0, .unit = "s"},
  });
}

TEST_F(BiasAwareComponentTest, ByDefaultRunsTheFilterWithItsDefaults) {
  ExpectRunsTheFilter({}, {});
}

TEST_F(BiasAwareComponentTest, PassesTheFilterOptionsOn) {
  BiasAwareOptions options;
  options.acc_tau_s = 0.5;
  options.mag_tau_s = 1.0;
  options.mag_heading_error_rad = 0.1;
  options.bias_initial_std_rad_s = 0.02;
  options.bias_random_walk_rad_s_sqrt_s = 0.001;
  options.bias_limit_rad_s = 0.05;
  options.rest_gyr_noise_density = 0.002;
  options.motion_bias_std_rad_s = 0.01;
  options.gyr_saturation_rad_s = 0.5;
  options.max_interval_s = 0.2;
  ExpectRunsTheFilter({{"acc_tau_s", "0.5"},
                       {"mag_tau_s", "1"},
                       {"mag_heading_error_rad", "0.1"},
                       {"bias_initial_std_rad_s", "0.02"},
                       {"bias_random_walk_rad_s_sqrt_s", "0.001"},
                       {"bias_limit_rad_s", "0.05"},
                       {"rest_gyr_noise_density", "0.002"},
                       {"motion_bias_std_rad_s", "0.01"},
                       {"gyr_saturation_rad_s", "0.5"},
                       {"max_interval_s", "0.2"}},
                      options);
}

TEST_F(BiasAwareComponentTest, PassesTheRestAndDisturbanceThresholdsOn) {
  BiasAwareOptions options;
  options.motion_bias_estimation = false;
  options.rest = {.min_rest_s = 0.2,
                  .reference_tau_s = 0.1,
                  .max_gyr_deviation_rad_s = 0.5,
                  .max_acc_deviation_m_s2 = 2.0,
                  .max_rate_rad_s = 0.5};
  // Tight enough that samples 150 to 199's disturbed field is refused.
  options.mag_max_norm_deviation = 0.01;
  options.mag_max_dip_deviation_rad = 0.05;
  options.mag_reference_tau_s = 1.0;
  options.mag_new_field_s = 0.1;
  ExpectRunsTheFilter({{"motion_bias_estimation", "false"},
                       {"rest_min_s", "0.2"},
                       {"rest_reference_tau_s", "0.1"},
                       {"rest_max_gyr_deviation_rad_s", "0.5"},
                       {"rest_max_acc_deviation_m_s2", "2"},
                       {"rest_max_rate_rad_s", "0.5"},
                       {"mag_max_norm_deviation", "0.01"},
                       {"mag_max_dip_deviation_rad", "0.05"},
                       {"mag_reference_tau_s", "1"},
                       {"mag_new_field_s", "0.1"}},
                      options);
}

TEST_F(BiasAwareComponentTest, TheSettingsChangeTheEstimate) {
  ExpectEachSettingChangesTheEstimate({{"use_magnetometer", "false"},
                                       {"acc_tau_s", "0.3"},
                                       {"bias_initial_std_rad_s", "0.02"},
                                       {"gyr_saturation_rad_s", "0.5"},
                                       {"mag_max_norm_deviation", "0.01"},
                                       {"mag_max_dip_deviation_rad", "0.05"}});
}

TEST_F(BiasAwareComponentTest, DiagnosticsShowRestTheBiasAndADisturbedField) {
  ASSERT_TRUE(harness_.Start().ok());
  BiasAwareFilter filter;
  std::uint64_t stamp_ns = 1'000'000'000;
  const Eigen::Vector3d bias(0.005, -0.004, 0.003);  // rad/s, within the 2 deg/s limit
  Eigen::Vector3d field(0, 20, -40);
  auto next = [&] {
    msg::ImuSample sample;
    sample.header().stamp_ns(stamp_ns += test::kPeriodNs);
    sample.angular_velocity(ToMessage(bias));
    sample.specific_force(ToMessage(Eigen::Vector3d(0, 0, 9.81)));
    field.x() += 1e-6;  // a new value each time, never a repeated one
    sample.magnetic_field(ToMessage(field));
    sample.magnetic_field_new(true);
    sample.calibration().gyroscope(kCalibrationUnknown);
    sample.calibration().accelerometer(kCalibrationUnknown);
    sample.calibration().magnetometer(kCalibrationUnknown);
    sample.calibration().system(kCalibrationUnknown);
    return sample;
  };
  // A sensor lying still: at rest once 1.5 s were still, and the bias learnt from then on
  // (within the filter's settling time of about 3 s).
  const msg::ImuSample first = next();
  filter.Initialize(FromMessage(first));
  const msg::OrientationDiagnostics* d = &Diagnose(first);
  for (int k = 1; k < 600; ++k) {
    const msg::ImuSample sample = next();
    filter.Update(FromMessage(sample), 0.01);
    d = &Diagnose(sample);
    ASSERT_EQ(d->at_rest(), filter.AtRest()) << k;
    if (k == 100 || k == 200) {
      EXPECT_EQ(d->at_rest(), k == 200) << k;  // rest from 1.5 s on
    }
    EXPECT_EQ(FromMessage(d->gyroscope_bias()), filter.GyroscopeBias()) << k;
    EXPECT_TRUE(d->magnetometer_used()) << k;
  }
  EXPECT_LT((FromMessage(d->gyroscope_bias()) - bias).norm(), 1e-4);
  EXPECT_EQ(d->header().stamp_ns(), stamp_ns);

  field = {0, 30, -60};  // the norm 50 % up
  EXPECT_FALSE(Diagnose(next()).magnetometer_used());
  field = {0, 40, -20};  // the norm as before, the dip 27 deg instead of 63
  EXPECT_FALSE(Diagnose(next()).magnetometer_used());
  field = {0, 20, -40};
  EXPECT_TRUE(Diagnose(next()).magnetometer_used());

  // The checks the filter does not make stay at their defaults.
  for (const msg::PlausibilityCheck& check :
       {d->calibration(), d->magnetic_norm(), d->magnetic_dip(), d->gyroscope_spike(),
        d->gyroscope_saturation(), d->acceleration_norm(), d->rotation_rate()}) {
    EXPECT_FALSE(check.rejected());
    EXPECT_EQ(check.rejections(), 0u);
  }
}

// A level sensor shaken sideways (2 m/s^2 at 2 Hz) whose gyroscope reads 0.3 deg/s too much about
// x (never at rest, so the bias is not learnt): the accelerometer's low-pass both keeps the
// shaking out of the inclination and corrects the gyroscope's drift. Stamps that jitter by up to
// 15 % of the period, as a USB or serial link delivers them, change the interval every sample;
// the low-pass must keep filtering through them (not restart, which froze it), and the estimate
// stays as level as with regular stamps.
TEST_F(BiasAwareComponentTest, JitteringStampsKeepTheAccelerometerFiltered) {
  double inclination_deg[2] = {};
  for (const bool jitter : {false, true}) {
    testing::ComponentHarness harness(std::make_unique<BiasAwareComponent>());
    auto& filter = harness.component<BiasAwareComponent>();
    ASSERT_TRUE(harness.Set("use_magnetometer", "false").ok());
    ASSERT_TRUE(harness.Start().ok());
    std::uint64_t stamp_ns = 1'000'000'000;
    double worst_rad = 0.0;
    for (int k = 0; k < 2000; ++k) {
      const double t = NsToSeconds(static_cast<TimeNs>(stamp_ns - 1'000'000'000));
      msg::ImuSample sample;
      sample.header().stamp_ns(stamp_ns);
      sample.angular_velocity(ToMessage(Eigen::Vector3d(0.3 * kPi / 180.0, 0.0, 0.0)));
      sample.specific_force(
          ToMessage(Eigen::Vector3d(2.0 * std::sin(2 * kPi * 2.0 * t), 0.0, 9.81)));
      sample.calibration().gyroscope(kCalibrationUnknown);
      sample.calibration().accelerometer(kCalibrationUnknown);
      sample.calibration().magnetometer(kCalibrationUnknown);
      sample.calibration().system(kCalibrationUnknown);
      harness.Feed(filter.imu(), sample);
      ASSERT_EQ(harness.Step(static_cast<TimeNs>(stamp_ns)), StepResult::kOk);
      if (k >= 1000) {  // after the start's settling
        const Eigen::Quaterniond estimate =
            FromMessage(harness.Latest(filter.estimate()).orientation());
        worst_rad = std::max(worst_rad, AngleBetween(estimate, Eigen::Quaterniond::Identity()));
      }
      const double jitter_fraction = jitter ? 0.15 * std::sin(1.7 * k) : 0.0;
      stamp_ns += static_cast<std::uint64_t>(test::kPeriodNs * (1.0 + jitter_fraction));
    }
    inclination_deg[jitter] = worst_rad * 180.0 / kPi;
  }
  EXPECT_LT(inclination_deg[false], 1.0);
  EXPECT_LT(inclination_deg[true], 1.0);
  EXPECT_NEAR(inclination_deg[true], inclination_deg[false], 0.1);
}

TEST_F(BiasAwareComponentTest, SixDimensionalNeverUsesTheMagnetometer) {
  ExpectSixDimensionalNeverUsesTheMagnetometer();
}

TEST_F(BiasAwareComponentTest, StepAllocatesNothing) {
  ExpectStepsAllocateNothingAndDiagnoseEverySample();
}

}  // namespace
}  // namespace plexus::orientation
