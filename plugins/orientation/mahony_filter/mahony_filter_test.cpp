#include "orientation/mahony_filter/mahony_filter.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <memory>
#include <string>

#include "orientation/complementary/mahony.h"
#include "orientation/estimator_component/estimator_test_support.h"
#include "plexus/testing/component_harness.h"
#include "std/common/test_util.h"

namespace plexus::orientation {
namespace {

using MahonyComponentTest =
    test::EstimatorComponentTest<MahonyComponent, MahonyFilter, MahonyOptions>;

TEST_F(MahonyComponentTest, DeclaresWhatTheReadmeLists) {
  ExpectParametersAfterTheBases({
      {.name = "kp", .default_value = 0.74, .min = 0.0, .unit = "rad/s"},
      {.name = "ki", .default_value = 0.0012, .min = 0.0, .unit = "rad/s^2"},
      {.name = "use_magnetometer", .type = ParameterType::kBool, .default_value = true},
      {.name = "variant",
       .type = ParameterType::kEnum,
       .default_value = std::string("standard"),
       .choices = {"standard", "sparkfun", "sparkfun_zero_gyro"}},
  });
  EXPECT_EQ(component().diagnostics(), nullptr);
  EXPECT_EQ(component().trigger().input, "imu");
}

TEST_F(MahonyComponentTest, ByDefaultRunsTheFilterWithBroadsGains) {
  ExpectRunsTheFilter({}, MahonyOptions{.kp = 0.74, .ki = 0.0012});
}

TEST_F(MahonyComponentTest, PassesTheGainsOn) {
  ExpectRunsTheFilter({{"kp", "2"}, {"ki", "0.5"}}, MahonyOptions{.kp = 2.0, .ki = 0.5});
}

TEST_F(MahonyComponentTest, RunsSixDimensionalWithoutTheMagnetometer) {
  ExpectRunsTheFilter({{"use_magnetometer", "false"}}, MahonyOptions{.use_magnetometer = false});
}

TEST_F(MahonyComponentTest, RunsTheSparkFunVariantsWithTheLibrarysGains) {
  ExpectRunsTheFilter({{"variant", "sparkfun"}},
                      MahonyOptions{.kp = 10.0, .ki = 0.0, .variant = MahonyVariant::kSparkFun});
}

TEST_F(MahonyComponentTest, RunsTheLabsSketchWithZeroGyroscope) {
  ExpectRunsTheFilter({{"variant", "sparkfun_zero_gyro"}, {"use_magnetometer", "false"}},
                      MahonyOptions{.kp = 10.0,
                                    .ki = 0.0,
                                    .use_magnetometer = false,
                                    .variant = MahonyVariant::kSparkFunZeroGyro});
}

TEST_F(MahonyComponentTest, ASparkFunVariantRefusesGainsItWouldNotUse) {
  for (const char* gain : {"kp", "ki"}) {
    testing::ComponentHarness harness(std::make_unique<MahonyComponent>());
    ASSERT_TRUE(harness.Set("variant", "sparkfun").ok());
    ASSERT_TRUE(harness.Set(gain, "2").ok());
    EXPECT_THAT(harness.Configure().message(),
                ::testing::HasSubstr(std::string(gain) +
                                     ": variant sparkfun runs the SparkFun library's fixed gains "
                                     "(Kp 10, Ki 0); kp and ki apply to variant standard only"));
  }
}

TEST_F(MahonyComponentTest, TheSettingsChangeTheEstimate) {
  ExpectEachSettingChangesTheEstimate({{"kp", "2"},
                                       {"ki", "0.5"},
                                       {"use_magnetometer", "false"},
                                       {"variant", "sparkfun"},
                                       {"variant", "sparkfun_zero_gyro"}});
}

TEST_F(MahonyComponentTest, StepAllocatesNothing) {
  EXPECT_EQ(AllocationsInEveryStep(), 0u);
  EXPECT_EQ(harness_.Written(component().estimate()), samples_.size());
}

}  // namespace
}  // namespace plexus::orientation
