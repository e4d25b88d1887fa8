// File: orientation/estimator_component/estimator_test_support.h
//
// What the estimator components' tests share: a sensor turning about every axis as messages, and
// the check that a component publishes exactly what its estimator gives when run by hand on the
// same samples, which shows that every parameter reaches the estimator as declared.
#pragma once

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <initializer_list>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "orientation/estimation/estimator.h"
#include "orientation/estimation/rotation.h"
#include "orientation/estimator_component/estimator_component.h"
#include "orientation/estimator_component/message_conversion.h"
#include "plexus/testing/component_harness.h"
#include "std/common/test_util.h"

namespace plexus::orientation::test {

inline constexpr std::uint64_t kPeriodNs = 10'000'000;  // 100 Hz

// `count` samples of a noise-free sensor turning about every axis at 100 Hz, stamped from 1 s
// (never 0, which a port would replace): its field (20 uT north, 40 uT down) new every other
// sample, and from sample 150 to 199 a disturbed field and a linear acceleration, so that the
// filters' corrections and checks have something to do. Calibration status unknown (255).
inline std::vector<msg::ImuSample> TurningSamples(int count) {
  std::vector<msg::ImuSample> samples;
  Eigen::Quaterniond truth(Eigen::AngleAxisd(0.4, Eigen::Vector3d(1, 2, 0).normalized()));
  for (int k = 0; k < count; ++k) {
    const double t = 0.01 * k;
    const Eigen::Vector3d rate(0.6 * std::sin(1.1 * t), 0.4 * std::cos(0.7 * t), 0.3);
    if (k > 0) truth = truth * QuaternionFromRotationVector(0.01 * rate);
    const bool disturbed = k >= 150 && k < 200;
    const Eigen::Vector3d field_enu(disturbed ? 15.0 : 0.0, 20.0, -40.0);
    const Eigen::Vector3d force_enu(disturbed ? 1.5 : 0.0, 0.0, 9.81);
    msg::ImuSample sample;
    sample.header().stamp_ns(1'000'000'000 + static_cast<std::uint64_t>(k) * kPeriodNs);
    sample.angular_velocity(ToMessage(rate));
    sample.specific_force(ToMessage(truth.conjugate() * force_enu));
    sample.magnetic_field(ToMessage(truth.conjugate() * field_enu));
    sample.magnetic_field_new(k % 2 == 0);
    sample.calibration().gyroscope(kCalibrationUnknown);
    sample.calibration().accelerometer(kCalibrationUnknown);
    sample.calibration().magnetometer(kCalibrationUnknown);
    sample.calibration().system(kCalibrationUnknown);
    samples.push_back(sample);
  }
  return samples;
}

// Starts the harness' component, feeds it `samples` one per step, and expects each estimate to
// be the orientation of `estimator` run by hand (Initialize on the first, Update over the stamps'
// interval on the others) to 1e-12 rad.
inline void ExpectPublishesTheEstimatorsOrientation(
    testing::ComponentHarness& harness, const Input<msg::ImuSample>& imu,
    const Output<msg::OrientationEstimate>& estimate, OrientationEstimator& estimator,
    const std::vector<msg::ImuSample>& samples) {
  ASSERT_TRUE(harness.Start().ok());
  for (std::size_t k = 0; k < samples.size(); ++k) {
    harness.Feed(imu, samples[k]);
    ASSERT_EQ(harness.Step(static_cast<TimeNs>(samples[k].header().stamp_ns())), StepResult::kOk);
    const ImuSample sample = FromMessage(samples[k]);
    if (k == 0) {
      estimator.Initialize(sample);
    } else {
      estimator.Update(sample,
                       NsToSeconds(static_cast<TimeNs>(samples[k].header().stamp_ns() -
                                                       samples[k - 1].header().stamp_ns())));
    }
    ASSERT_EQ(harness.Written(estimate), k + 1);
    ASSERT_LT(
        AngleBetween(FromMessage(harness.Latest(estimate).orientation()), estimator.Orientation()),
        1e-12)
        << "sample " << k;
  }
}

// The final orientation `harness`'s component reaches on `samples` (after Start()).
inline Eigen::Quaterniond FinalOrientation(testing::ComponentHarness& harness,
                                           const Input<msg::ImuSample>& imu,
                                           const Output<msg::OrientationEstimate>& estimate,
                                           const std::vector<msg::ImuSample>& samples) {
  EXPECT_TRUE(harness.Start().ok());
  for (const msg::ImuSample& sample : samples) {
    harness.Feed(imu, sample);
    EXPECT_EQ(harness.Step(static_cast<TimeNs>(sample.header().stamp_ns())), StepResult::kOk);
  }
  return FromMessage(harness.Latest(estimate).orientation());
}

// The fixture of an estimator component's test: `Component` in a harness, and the check that,
// set as `settings` say, it publishes what `Filter(options)` gives on TurningSamples.
template <typename Component, typename Filter, typename Options>
class EstimatorComponentTest : public ::testing::Test {
 protected:
  Component& component() { return harness_.template component<Component>(); }

  // Expects the parameters EstimatorComponent declares for every estimator (max_gap_s, on_gap),
  // then the component's `own`, in declaration order.
  void ExpectParametersAfterTheBases(const std::vector<std_blocks::test::ExpectedParameter>& own) {
    std::vector<std_blocks::test::ExpectedParameter> all = {
        {.name = "max_gap_s", .default_value = 0.1, .min = 1e-6, .unit = "s"},
        {.name = "on_gap",
         .type = ParameterType::kEnum,
         .default_value = std::string("hold"),
         .choices = {"hold", "restart"}}};
    all.insert(all.end(), own.begin(), own.end());
    std_blocks::test::ExpectParameters(component(), all);
  }

  // Expects the ports of a component with diagnostics: imu in; estimate and diagnostics out.
  void ExpectPortsWithDiagnostics() {
    std_blocks::test::ExpectPorts(component(), {{.name = "imu", .type = "plexus::msg::ImuSample"},
                                                {.name = "estimate",
                                                 .direction = PortDirection::kOutput,
                                                 .type = "plexus::msg::OrientationEstimate"},
                                                {.name = "diagnostics",
                                                 .direction = PortDirection::kOutput,
                                                 .type = "plexus::msg::OrientationDiagnostics"}});
  }

  void ExpectRunsTheFilter(std::initializer_list<std::pair<const char*, const char*>> settings,
                           const Options& options) {
    for (const auto& [name, value] : settings) ASSERT_TRUE(harness_.Set(name, value).ok()) << name;
    Filter filter(options);
    ExpectPublishesTheEstimatorsOrientation(harness_, component().imu(), component().estimate(),
                                            filter, samples_);
  }

  // Each setting alone changes the final estimate: else the tests of what the component passes on
  // could pass with parameters that reach nothing.
  void ExpectEachSettingChangesTheEstimate(
      std::initializer_list<std::pair<const char*, const char*>> settings) {
    const Eigen::Quaterniond by_default =
        FinalOrientation(harness_, component().imu(), component().estimate(), samples_);
    for (const auto& [name, value] : settings) {
      testing::ComponentHarness other(std::make_unique<Component>());
      ASSERT_TRUE(other.Set(name, value).ok()) << name;
      auto& changed = other.template component<Component>();
      EXPECT_GT(AngleBetween(FinalOrientation(other, changed.imu(), changed.estimate(), samples_),
                             by_default),
                1e-4)
          << name;
    }
  }

  // Starts the component and steps it over every sample; returns the allocations counted.
  std::uint64_t AllocationsInEveryStep() {
    EXPECT_TRUE(harness_.Start().ok());
    return std_blocks::test::AllocationsInSteps(
        harness_, static_cast<int>(samples_.size()), 0, kPeriodNs,
        [&](int k) { harness_.Feed(component().imu(), samples_[k]); });
  }

  // Every step allocates nothing and publishes diagnostics (components that have them).
  void ExpectStepsAllocateNothingAndDiagnoseEverySample() {
    EXPECT_EQ(AllocationsInEveryStep(), 0u);
    EXPECT_EQ(harness_.Written(*component().diagnostics()), samples_.size());
  }

  // With use_magnetometer false, no diagnostics say the magnetometer was used (components that
  // have diagnostics).
  void ExpectSixDimensionalNeverUsesTheMagnetometer() {
    ASSERT_TRUE(harness_.Set("use_magnetometer", "false").ok());
    ASSERT_TRUE(harness_.Start().ok());
    for (const msg::ImuSample& sample : samples_) {
      EXPECT_FALSE(Diagnose(sample).magnetometer_used());
    }
  }

  // Steps with one sample and returns the diagnostics it published (components that have them).
  const msg::OrientationDiagnostics& Diagnose(const msg::ImuSample& sample) {
    harness_.Feed(component().imu(), sample);
    EXPECT_EQ(harness_.Step(static_cast<TimeNs>(sample.header().stamp_ns())), StepResult::kOk);
    return harness_.Latest(*component().diagnostics());
  }

  testing::ComponentHarness harness_{std::make_unique<Component>()};
  const std::vector<msg::ImuSample> samples_ = TurningSamples(300);
};

}  // namespace plexus::orientation::test
