#include "orientation/finger_mekf_filter/finger_mekf_filter.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "orientation/estimation/rotation.h"
#include "orientation/estimator_component/estimator_test_support.h"
#include "orientation/estimator_component/message_conversion.h"
#include "plexus/testing/component_harness.h"
#include "std/common/test_util.h"

namespace plexus::orientation {
namespace {

constexpr std::size_t kLower = static_cast<std::size_t>(Segment::kLower);

// Three segments of one finger: the shared turning motion, each segment's samples turned by a
// bend of its own about y, so that the three orientations differ; the lower phalanx's gyroscope
// uncalibrated from sample 100 to 149, for the gyroscope rule.
std::array<std::vector<msg::ImuSample>, kSegmentCount> FingerSamplesOf(int count) {
  const std::vector<msg::ImuSample> turning = test::TurningSamples(count);
  std::array<std::vector<msg::ImuSample>, kSegmentCount> samples;
  for (std::size_t s = 0; s < kSegmentCount; ++s) {
    const Eigen::Quaterniond bend(
        Eigen::AngleAxisd(0.5 * static_cast<double>(s), Eigen::Vector3d::UnitY()));
    for (int k = 0; k < count; ++k) {
      msg::ImuSample sample = turning[k];
      // A sensor turned by `bend` on the same body reads every vector turned back by it.
      sample.angular_velocity(ToMessage(bend.conjugate() * FromMessage(sample.angular_velocity())));
      sample.specific_force(ToMessage(bend.conjugate() * FromMessage(sample.specific_force())));
      sample.magnetic_field(ToMessage(bend.conjugate() * FromMessage(sample.magnetic_field())));
      if (s == kLower && k >= 100 && k < 150) sample.calibration().gyroscope(0);
      samples[s].push_back(sample);
    }
  }
  return samples;
}

class FingerMekfComponentTest : public ::testing::Test {
 protected:
  FingerMekfComponent& component() { return harness_.component<FingerMekfComponent>(); }

  void Feed(int k) {
    for (std::size_t s = 0; s < kSegmentCount; ++s) {
      harness_.Feed(component().imu(static_cast<Segment>(s)), samples_[s][k]);
    }
  }
  TimeNs StampOf(int k) const { return static_cast<TimeNs>(samples_[0][k].header().stamp_ns()); }

  testing::ComponentHarness harness_{std::make_unique<FingerMekfComponent>()};
  const std::array<std::vector<msg::ImuSample>, kSegmentCount> samples_ = FingerSamplesOf(300);
};

TEST_F(FingerMekfComponentTest, PublishesWhatTheFilterGivesAndTheChecksCounts) {
  ASSERT_TRUE(harness_.Set("substituted_gyr_std_rad_s", "0.5").ok());
  ASSERT_TRUE(harness_.Start().ok());
  FingerMekf finger(FingerMekfOptions{.substituted_gyr_std_rad_s = 0.5});
  for (int k = 0; k < 300; ++k) {
    Feed(k);
    ASSERT_EQ(harness_.Step(StampOf(k)), StepResult::kOk);
    FingerSamples samples;
    for (std::size_t s = 0; s < kSegmentCount; ++s) samples[s] = FromMessage(samples_[s][k]);
    if (k == 0) {
      finger.Initialize(samples);
    } else {
      finger.Update(samples, 0.01);
    }
    for (std::size_t s = 0; s < kSegmentCount; ++s) {
      const auto segment = static_cast<Segment>(s);
      ASSERT_EQ(harness_.Written(component().estimate(segment)), static_cast<std::size_t>(k + 1));
      ASSERT_LT(
          AngleBetween(FromMessage(harness_.Latest(component().estimate(segment)).orientation()),
                       finger.Filter(segment).Orientation()),
          1e-12)
          << "sample " << k << " segment " << s;
      EXPECT_EQ(harness_.Latest(component().diagnostics(segment)).header().stamp_ns(),
                samples_[s][k].header().stamp_ns());
    }
  }
  const msg::FingerChecks& checks = harness_.Latest(component().checks());
  EXPECT_EQ(checks.rate_substitutions()[kLower], 50u);
  EXPECT_EQ(checks.rate_substitutions()[0], 0u);
  EXPECT_EQ(harness_.Latest(component().diagnostics(Segment::kLower)).calibration().rejections(),
            50u);
}

TEST_F(FingerMekfComponentTest, PairsTheSamplesOfOneStampWheneverTheyCome) {
  ASSERT_TRUE(harness_.Start().ok());
  const FingerMekfComponent& finger = component();
  // The upper phalanx's first sample comes alone; the others' first ones with its second.
  harness_.Feed(finger.imu(Segment::kUpper), samples_[2][0]);
  ASSERT_EQ(harness_.Step(StampOf(0)), StepResult::kOk);
  EXPECT_EQ(harness_.Written(finger.estimate(Segment::kUpper)), 0u);
  harness_.Feed(finger.imu(Segment::kPalm), samples_[0][0]);
  harness_.Feed(finger.imu(Segment::kLower), samples_[1][0]);
  harness_.Feed(finger.imu(Segment::kUpper), samples_[2][1]);
  ASSERT_EQ(harness_.Step(StampOf(1)), StepResult::kOk);
  ASSERT_EQ(harness_.Written(finger.estimate(Segment::kUpper)), 1u);
  EXPECT_EQ(harness_.Latest(finger.estimate(Segment::kUpper)).header().stamp_ns(),
            samples_[0][0].header().stamp_ns());
  // The palm's and the lower's second ones complete the second stamp.
  harness_.Feed(finger.imu(Segment::kPalm), samples_[0][1]);
  harness_.Feed(finger.imu(Segment::kLower), samples_[1][1]);
  ASSERT_EQ(harness_.Step(StampOf(1)), StepResult::kOk);
  EXPECT_EQ(harness_.Written(finger.estimate(Segment::kUpper)), 2u);
  // The third stamp's palm sample alone waits for its phalanges until the palm's next: then
  // they are missing from it (the update runs without them), and the fourth stamp is complete.
  harness_.Feed(finger.imu(Segment::kPalm), samples_[0][2]);
  ASSERT_EQ(harness_.Step(StampOf(2)), StepResult::kOk);
  EXPECT_EQ(harness_.Written(finger.estimate(Segment::kUpper)), 2u);
  harness_.Feed(finger.imu(Segment::kPalm), samples_[0][3]);
  harness_.Feed(finger.imu(Segment::kLower), samples_[1][3]);
  harness_.Feed(finger.imu(Segment::kUpper), samples_[2][3]);
  ASSERT_EQ(harness_.Step(StampOf(3)), StepResult::kOk);
  EXPECT_EQ(harness_.Written(finger.estimate(Segment::kUpper)), 4u);
  EXPECT_EQ(finger.missing_samples(), 2u);
  EXPECT_EQ(finger.unmatched_samples(), 0u);
  EXPECT_EQ(harness_.Latest(finger.diagnostics(Segment::kLower)).header().stamp_ns(),
            samples_[1][3].header().stamp_ns());
}

TEST_F(FingerMekfComponentTest, SamplesReadAMillisecondApartAreOneUpdate) {
  // A hub stamps each sensor with its own read time: the lower 1 ms and the upper 2 ms after the
  // palm. Within max_stamp_skew_s (5 ms) they make one update; each estimate keeps its stamp.
  ASSERT_TRUE(harness_.Start().ok());
  const FingerMekfComponent& finger = component();
  for (int k = 0; k < 3; ++k) {
    for (std::size_t s = 0; s < kSegmentCount; ++s) {
      msg::ImuSample sample = samples_[s][k];
      sample.header().stamp_ns(sample.header().stamp_ns() + 1'000'000 * s);
      harness_.Feed(finger.imu(static_cast<Segment>(s)), sample);
    }
    ASSERT_EQ(harness_.Step(StampOf(k)), StepResult::kOk);
  }
  EXPECT_EQ(harness_.Written(finger.estimate(Segment::kPalm)), 3u);
  EXPECT_EQ(harness_.Latest(finger.estimate(Segment::kUpper)).header().stamp_ns(),
            samples_[2][2].header().stamp_ns() + 2'000'000);
  EXPECT_EQ(finger.unmatched_samples(), 0u);
  // With max_stamp_skew_s below the skew, nothing pairs.
  testing::ComponentHarness strict(std::make_unique<FingerMekfComponent>());
  ASSERT_TRUE(strict.Set("max_stamp_skew_s", "0.0015").ok());
  ASSERT_TRUE(strict.Start().ok());
  auto& strict_finger = strict.component<FingerMekfComponent>();
  for (std::size_t s = 0; s < kSegmentCount; ++s) {
    msg::ImuSample sample = samples_[s][0];
    sample.header().stamp_ns(sample.header().stamp_ns() + 1'000'000 * s);
    strict.Feed(strict_finger.imu(static_cast<Segment>(s)), sample);
  }
  ASSERT_EQ(strict.Step(StampOf(0)), StepResult::kOk);
  EXPECT_EQ(strict.Written(strict_finger.estimate(Segment::kPalm)), 0u);
}

// The upper phalanx's sensor stuck from sample 200 to 249: the bytes of sample 199 with their
// own stamps. From the stuck_samples-th identical reading in a row (4: sample 202) to the last,
// `checks` says stuck, its diagnostics that the gyroscope was not used, and the count follows;
// the parameter reaches the filter.
TEST_F(FingerMekfComponentTest, PublishesTheStuckChecksDecisions) {
  constexpr std::size_t kUpper = static_cast<std::size_t>(Segment::kUpper);
  std::array<std::vector<msg::ImuSample>, kSegmentCount> samples = samples_;
  for (int k = 200; k < 250; ++k) {
    const std::uint64_t stamp_ns = samples[kUpper][k].header().stamp_ns();
    samples[kUpper][k] = samples[kUpper][199];
    samples[kUpper][k].header().stamp_ns(stamp_ns);
  }
  for (const auto& [stuck_samples, first_refused] : {std::pair{4, 202}, std::pair{10, 208}}) {
    testing::ComponentHarness harness(std::make_unique<FingerMekfComponent>());
    auto& finger = harness.component<FingerMekfComponent>();
    ASSERT_TRUE(harness.Set("stuck_samples", std::to_string(stuck_samples)).ok());
    ASSERT_TRUE(harness.Start().ok());
    for (int k = 0; k < 300; ++k) {
      for (std::size_t s = 0; s < kSegmentCount; ++s) {
        harness.Feed(finger.imu(static_cast<Segment>(s)), samples[s][k]);
      }
      ASSERT_EQ(harness.Step(StampOf(k)), StepResult::kOk);
      const bool refused = k >= first_refused && k < 250;
      const msg::FingerChecks& checks = harness.Latest(finger.checks());
      ASSERT_EQ(checks.stuck()[kUpper], refused) << k;
      ASSERT_EQ(checks.stuck_updates()[kUpper], static_cast<std::uint64_t>(std::clamp(
                                                    k - first_refused + 1, 0, 250 - first_refused)))
          << k;
      ASSERT_EQ(checks.stuck()[kLower], false) << k;
      if (refused) {
        ASSERT_FALSE(harness.Latest(finger.diagnostics(Segment::kUpper)).gyroscope_used()) << k;
        ASSERT_TRUE(checks.rate_substituted()[kUpper]) << k;
      }
    }
  }
}

// run_palm false (the four fingers that leave the palm to the index's filter): the palm's outputs
// stay silent, the phalanges' are those of a finger that runs it, bit for bit.
TEST_F(FingerMekfComponentTest, WithoutThePalmItsOutputsStaySilent) {
  ASSERT_TRUE(harness_.Start().ok());
  testing::ComponentHarness without_palm(std::make_unique<FingerMekfComponent>());
  ASSERT_TRUE(without_palm.Set("run_palm", "false").ok());
  ASSERT_TRUE(without_palm.Start().ok());
  auto& finger = without_palm.component<FingerMekfComponent>();
  for (int k = 0; k < 300; ++k) {
    Feed(k);
    for (std::size_t s = 0; s < kSegmentCount; ++s) {
      without_palm.Feed(finger.imu(static_cast<Segment>(s)), samples_[s][k]);
    }
    ASSERT_EQ(harness_.Step(StampOf(k)), StepResult::kOk);
    ASSERT_EQ(without_palm.Step(StampOf(k)), StepResult::kOk);
    for (const Segment segment : {Segment::kLower, Segment::kUpper}) {
      const msg::UnitQuaternion a = harness_.Latest(component().estimate(segment)).orientation();
      const msg::UnitQuaternion b = without_palm.Latest(finger.estimate(segment)).orientation();
      ASSERT_TRUE(a.w() == b.w() && a.x() == b.x() && a.y() == b.y() && a.z() == b.z())
          << "sample " << k;
    }
  }
  EXPECT_EQ(without_palm.Written(finger.estimate(Segment::kPalm)), 0u);
  EXPECT_EQ(without_palm.Written(finger.diagnostics(Segment::kPalm)), 0u);
  EXPECT_EQ(without_palm.Written(finger.estimate(Segment::kUpper)), 300u);
  EXPECT_EQ(without_palm.Latest(finger.checks()).rate_substitutions()[kLower], 50u);
}

TEST_F(FingerMekfComponentTest, StepsWithoutAllocating) {
  ASSERT_TRUE(harness_.Start().ok());
  EXPECT_EQ(std_blocks::test::AllocationsInSteps(harness_, 300, 0, test::kPeriodNs,
                                                 [&](int k) { Feed(k); }),
            0u);
  EXPECT_EQ(harness_.Latest(component().checks()).rate_substitutions()[kLower], 50u);
}

}  // namespace
}  // namespace plexus::orientation
