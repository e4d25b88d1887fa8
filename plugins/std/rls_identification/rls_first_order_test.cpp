#include "std/rls_identification/rls_first_order.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <memory>

#include "plexus/testing/captured_log.h"
#include "std/common/test_util.h"
#include "std/first_order_plant/first_order_plant.h"

namespace plexus::std_blocks {
namespace {

using ::plexus::testing::ComponentHarness;
using test::Sample;
using ::testing::ElementsAre;

constexpr TimeNs kPeriodNs = 25'000'000;  // Ts = 0.025 s, the default rate

TEST(RlsFirstOrder, TopologyMatchesReadme) {
  ComponentHarness harness(std::make_unique<RlsFirstOrder>());
  const Component& rls = harness.component();
  test::ExpectPeriodic(rls, 40.0);
  test::ExpectPorts(rls, {{.name = "u"},
                          {.name = "y"},
                          {.name = "gain", .direction = PortDirection::kOutput},
                          {.name = "time_constant", .direction = PortDirection::kOutput}});
  test::ExpectParameters(
      rls, {{.name = "forgetting_factor", .default_value = 0.99, .min = 0.5, .max = 1.0},
            {.name = "initial_covariance", .default_value = 1000.0, .min = 1e-12},
            {.name = "max_covariance_trace", .default_value = 1.0e4, .min = 1e-12},
            {.name = "initial_gain", .default_value = 1.0},
            {.name = "initial_time_constant", .default_value = 1.0, .min = 1e-9, .unit = "s"}});
}

// A std/FirstOrderPlant at 1 kHz driven by `input(t)` held over each 25 ms, identified by the
// RLS; the plant may be replaced at `switch_s` by one with other parameters, continuing from
// the same output. Returns the estimates at the end.
struct Estimates {
  double gain = 0.0;
  double time_constant = 0.0;
};

class Rig {
 public:
  explicit Rig(std::initializer_list<std::pair<const char*, const char*>> rls_parameters) {
    for (const auto& [name, value] : rls_parameters) EXPECT_TRUE(rls_.Set(name, value).ok());
    EXPECT_TRUE(rls_.Start().ok());
  }
  void UsePlant(double gain, double time_constant, double initial_output) {
    plant_ = std::make_unique<ComponentHarness>(std::make_unique<FirstOrderPlant>());
    EXPECT_TRUE(plant_->Set("gain", std::to_string(gain)).ok());
    EXPECT_TRUE(plant_->Set("time_constant", std::to_string(time_constant)).ok());
    EXPECT_TRUE(plant_->Set("initial_output", std::to_string(initial_output)).ok());
    EXPECT_TRUE(plant_->Start().ok());
    plant_start_ns_ = now_ns_;
  }
  template <typename Input>
  Estimates Run(double seconds, Input input) {
    const TimeNs end = now_ns_ + SecondsToNs(seconds);
    for (; now_ns_ < end; now_ns_ += 1'000'000) {
      EXPECT_EQ(plant_->Step(now_ns_ - plant_start_ns_), StepResult::kOk);
      y_ = plant_->Latest<msg::Scalar>("y").value();
      if (now_ns_ % kPeriodNs == 0) {
        // The input of the interval that starts now: the RLS sees it with this y, and regresses
        // the next y on both.
        const double u = input(NsToSeconds(now_ns_));
        plant_->Feed("u", Sample(u));
        rls_.Feed("u", Sample(u));
        rls_.Feed("y", Sample(y_));
        EXPECT_EQ(rls_.Step(now_ns_), StepResult::kOk);
      }
    }
    return {rls_.Latest<msg::Scalar>("gain").value(),
            rls_.Latest<msg::Scalar>("time_constant").value()};
  }
  double y() const { return y_; }
  ComponentHarness& rls() { return rls_; }

 private:
  ComponentHarness rls_{std::make_unique<RlsFirstOrder>()};
  std::unique_ptr<ComponentHarness> plant_;
  TimeNs now_ns_ = 0;
  TimeNs plant_start_ns_ = 0;
  double y_ = 0.0;
};

TEST(RlsFirstOrder, BehaviourIdentifiesThePlantFromARamp) {
  // Fig. 14's experiment: the input ramps 0 to 10 in 10 s, the plant eq. 17's.
  Rig rig({});
  rig.UsePlant(0.65, 0.156, 0.0);
  const Estimates estimates = rig.Run(10.0, [](double t) { return t; });
  EXPECT_NEAR(estimates.gain, 0.65, 0.65 * 1e-3);
  EXPECT_NEAR(estimates.time_constant, 0.156, 0.156 * 1e-3);
}

TEST(RlsFirstOrder, BehaviourIdentifiesThePlantFromSteps) {
  Rig rig({});
  rig.UsePlant(2.0, 0.5, 0.0);
  const Estimates estimates =
      rig.Run(6.0, [](double t) { return std::fmod(t, 2.0) < 1.0 ? 1.0 : -0.5; });
  EXPECT_NEAR(estimates.gain, 2.0, 2.0 * 1e-3);
  EXPECT_NEAR(estimates.time_constant, 0.5, 0.5 * 1e-3);
}

TEST(RlsFirstOrder, BehaviourForgettingFollowsAPlantThatChanges) {
  // At 10 s the plant's gain and time constant change (a payload added); with the default
  // forgetting (memory ~2.5 s) the estimates follow within 10 s, without it they stay between.
  auto square = [](double t) { return std::fmod(t, 1.0) < 0.5 ? 1.0 : 0.0; };
  for (const char* forgetting : {"0.99", "1"}) {
    SCOPED_TRACE(forgetting);
    Rig rig({{"forgetting_factor", forgetting}});
    rig.UsePlant(0.65, 0.156, 0.0);
    rig.Run(10.0, square);
    rig.UsePlant(0.9, 0.3, rig.y());
    const Estimates estimates = rig.Run(10.0, square);
    if (forgetting == std::string("1")) {
      EXPECT_GT(std::abs(estimates.gain - 0.9), 0.05);
    } else {
      EXPECT_NEAR(estimates.gain, 0.9, 0.9 * 1e-2);
      EXPECT_NEAR(estimates.time_constant, 0.3, 0.3 * 1e-2);
    }
  }
}

TEST(RlsFirstOrder, BehaviourAPoleOutsideTheUnitIntervalIsNotANumber) {
  // y[n] = -0.5 y[n-1] + u[n-1] alternates in sign: a = -0.5 is no sampled lag, exp(-Ts/tau).
  ComponentHarness harness(std::make_unique<RlsFirstOrder>());
  ASSERT_TRUE(harness.Start().ok());
  double y = 0.0;
  for (int n = 0; n < 200; ++n) {
    const double u = std::sin(0.3 * n);
    harness.Feed("u", Sample(u));
    harness.Feed("y", Sample(y));
    ASSERT_EQ(harness.Step(n * kPeriodNs), StepResult::kOk);
    y = -0.5 * y + u;
  }
  EXPECT_TRUE(std::isnan(harness.Latest<msg::Scalar>("gain").value()));
  EXPECT_TRUE(std::isnan(harness.Latest<msg::Scalar>("time_constant").value()));
}

TEST(RlsFirstOrder, ErrorMessagesFaultOnANonFiniteInput) {
  ComponentHarness harness(std::make_unique<RlsFirstOrder>());
  ASSERT_TRUE(harness.Start().ok());
  harness.Feed("u", Sample(1.0));
  harness.Feed("y", Sample(std::nan("")));
  plexus::testing::CapturedLog log;
  EXPECT_EQ(harness.Step(0), StepResult::kError);
  EXPECT_THAT(log.Lines("under_test"),
              ElementsAre("ERROR under_test: input is not finite: u 1, y nan"));
}

TEST(RlsFirstOrder, RealTimeStepsDoNotAllocate) {
  ComponentHarness harness(std::make_unique<RlsFirstOrder>());
  ASSERT_TRUE(harness.Start().ok());
  const std::uint64_t allocations =
      test::AllocationsInSteps(harness, 10'000, 0, kPeriodNs, [&](int k) {
        harness.Feed("u", Sample(k / 40 % 2));
        harness.Feed("y", Sample(std::sin(0.01 * k)));
      });
  EXPECT_EQ(allocations, 0u);
}

}  // namespace
}  // namespace plexus::std_blocks
