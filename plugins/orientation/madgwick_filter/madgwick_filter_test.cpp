#include "orientation/madgwick_filter/madgwick_filter.h"

#include <gtest/gtest.h>

#include <memory>

#include "orientation/complementary/madgwick.h"
#include "orientation/estimator_component/estimator_test_support.h"
#include "plexus/testing/component_harness.h"
#include "std/common/test_util.h"

namespace plexus::orientation {
namespace {

using MadgwickComponentTest =
    test::EstimatorComponentTest<MadgwickComponent, MadgwickFilter, MadgwickOptions>;

TEST_F(MadgwickComponentTest, DeclaresWhatTheReadmeLists) {
  ExpectParametersAfterTheBases({
      {.name = "beta", .default_value = 0.12, .min = 0.0, .unit = "rad/s"},
      {.name = "use_magnetometer", .type = ParameterType::kBool, .default_value = true},
      {.name = "magnetic_reference_scale", .default_value = 1.0, .min = 0.1, .max = 1.0},
  });
  EXPECT_EQ(component().diagnostics(), nullptr);
  EXPECT_EQ(component().trigger().input, "imu");
}

TEST_F(MadgwickComponentTest, ByDefaultRunsTheFilterWithBroadsBeta) {
  ExpectRunsTheFilter({}, MadgwickOptions{.beta = 0.12});
}

TEST_F(MadgwickComponentTest, PassesBetaOn) {
  ExpectRunsTheFilter({{"beta", "1.2"}}, MadgwickOptions{.beta = 1.2});
}

TEST_F(MadgwickComponentTest, RunsSixDimensionalWithoutTheMagnetometer) {
  ExpectRunsTheFilter({{"use_magnetometer", "false"}}, MadgwickOptions{.use_magnetometer = false});
}

TEST_F(MadgwickComponentTest, PassesTheFieldReferenceScaleOn) {
  ExpectRunsTheFilter({{"magnetic_reference_scale", "0.5"}},
                      MadgwickOptions{.magnetic_reference_scale = 0.5});
}

TEST_F(MadgwickComponentTest, TheSettingsChangeTheEstimate) {
  ExpectEachSettingChangesTheEstimate(
      {{"beta", "1.2"}, {"use_magnetometer", "false"}, {"magnetic_reference_scale", "0.5"}});
}

TEST_F(MadgwickComponentTest, StepAllocatesNothing) {
  EXPECT_EQ(AllocationsInEveryStep(), 0u);
  EXPECT_EQ(harness_.Written(component().estimate()), samples_.size());
}

}  // namespace
}  // namespace plexus::orientation
