#include "orientation/finger_mekf/finger_mekf.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "orientation/estimation/rotation.h"
#include "plexus/testing/allocation_counter.h"

namespace plexus::orientation {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;
constexpr double kDt = 0.01;
constexpr double kGravity = 9.81;
constexpr double kDip = 60 * kDeg;
const Eigen::Vector3d kFieldEnu = 50.0 * Eigen::Vector3d(0, std::cos(kDip), -std::sin(kDip));

constexpr auto kPalm = static_cast<std::size_t>(Segment::kPalm);
constexpr auto kLower = static_cast<std::size_t>(Segment::kLower);
constexpr auto kUpper = static_cast<std::size_t>(Segment::kUpper);

// A palm tilted, a lower phalanx bent 40 deg from it and an upper one 70 deg (about the palm's
// y), each sensor to East-North-Up.
const Eigen::Quaterniond kPalmPose(Eigen::AngleAxisd(0.5,
                                                     Eigen::Vector3d(1, -2, 0.5).normalized()));
const std::array<Eigen::Quaterniond, kSegmentCount> kPoses = {
    kPalmPose, kPalmPose* Eigen::AngleAxisd(40 * kDeg, Eigen::Vector3d::UnitY()),
    kPalmPose* Eigen::AngleAxisd(70 * kDeg, Eigen::Vector3d::UnitY())};

// What a noise-free sensor with orientation q turning at `rate` (sensor frame) reads, with a
// field that differs by a trifle per step so that it is always new (plausibility.h).
ImuSample SampleAt(const Eigen::Quaterniond& q, int step,
                   const Eigen::Vector3d& rate = Eigen::Vector3d::Zero()) {
  ImuSample sample;
  sample.gyr_rad_s = rate;
  sample.acc_m_s2 = q.conjugate() * Eigen::Vector3d(0, 0, kGravity);
  sample.mag = (1.0 + 1e-9 * (step + 1)) * (q.conjugate() * kFieldEnu);
  sample.has_mag = true;
  return sample;
}

FingerSamples AtRest(int step) {
  return {SampleAt(kPoses[0], step), SampleAt(kPoses[1], step), SampleAt(kPoses[2], step)};
}

TEST(FingerMekf, QuestStartsEverySegmentFromItsOwnSample) {
  FingerMekf finger;
  finger.Initialize(AtRest(0));
  for (std::size_t s = 0; s < kSegmentCount; ++s) {
    EXPECT_LT(AngleBetween(finger.Filter(static_cast<Segment>(s)).Orientation(), kPoses[s]), 1e-12)
        << s;
    EXPECT_NEAR(finger.Filter(static_cast<Segment>(s)).FieldDip(), kDip, 1e-12);
  }
  // At rest every measurement is used, and the estimates stay.
  for (int step = 1; step <= 50; ++step) finger.Update(AtRest(step), kDt);
  for (std::size_t s = 0; s < kSegmentCount; ++s) {
    const Mekf& filter = finger.Filter(static_cast<Segment>(s));
    EXPECT_LT(AngleBetween(filter.Orientation(), kPoses[s]), 1e-9) << s;
    EXPECT_EQ(filter.Diagnostics().Count(Sensor::kAccelerometer, Verdict::kUsed), 50u);
    EXPECT_EQ(filter.Diagnostics().Count(Sensor::kGyroscope, Verdict::kUsed), 50u);
  }
}

TEST(FingerMekf, CriterionFiveRejectsTheAcceleratingPhalanx) {
  FingerMekf finger;
  finger.Initialize(AtRest(0));
  FingerSamples samples = AtRest(1);
  // The upper phalanx accelerates along its x: its norm stays within criterion (4)'s 0.5 m/s^2
  // of g (9.81 -> 10.21), but moves 0.46 from the lower's 9.75; at 9.70 the two are 0.51 apart.
  samples[kLower].acc_m_s2 *= 9.75 / kGravity;
  samples[kUpper].acc_m_s2 *= 10.21 / kGravity;
  finger.Update(samples, kDt);
  EXPECT_EQ(finger.Filter(Segment::kUpper).Diagnostics().VerdictOf(Sensor::kAccelerometer),
            Verdict::kUsed);  // 0.46 apart: within the threshold
  samples = AtRest(2);
  samples[kLower].acc_m_s2 *= 9.70 / kGravity;
  samples[kUpper].acc_m_s2 *= 10.21 / kGravity;
  finger.Update(samples, kDt);
  EXPECT_EQ(finger.Filter(Segment::kUpper).Diagnostics().VerdictOf(Sensor::kAccelerometer),
            Verdict::kNeighbourNorm);
  EXPECT_EQ(finger.Filter(Segment::kLower).Diagnostics().VerdictOf(Sensor::kAccelerometer),
            Verdict::kUsed);
  EXPECT_EQ(finger.Filter(Segment::kPalm).Diagnostics().VerdictOf(Sensor::kAccelerometer),
            Verdict::kUsed);
  EXPECT_EQ(finger.Filter(Segment::kUpper)
                .Diagnostics()
                .Count(Sensor::kAccelerometer, Verdict::kNeighbourNorm),
            1u);
}

TEST(FingerMekf, CriterionFiveJudgesTheNormFurtherFromGravity) {
  Verdict lower = Verdict::kUsed, upper = Verdict::kUsed;
  // The lower phalanx is the one off g here.
  CheckNeighbourNorm(Eigen::Vector3d(0, 0, 9.0), Eigen::Vector3d(0, 9.8, 0), kGravity, 0.5, lower,
                     upper);
  EXPECT_EQ(lower, Verdict::kNeighbourNorm);
  EXPECT_EQ(upper, Verdict::kUsed);
  // A verdict already against the measurement stays; the other is kept.
  lower = Verdict::kAccelerationNorm;
  upper = Verdict::kUsed;
  CheckNeighbourNorm(Eigen::Vector3d(0, 0, 12.0), Eigen::Vector3d(0, 0, 9.8), kGravity, 0.5, lower,
                     upper);
  EXPECT_EQ(lower, Verdict::kAccelerationNorm);
  EXPECT_EQ(upper, Verdict::kUsed);
  // Nothing to compare without a norm.
  lower = Verdict::kNotFinite;
  upper = Verdict::kUsed;
  CheckNeighbourNorm(Eigen::Vector3d(NAN, 0, 0), Eigen::Vector3d(0, 0, 5.0), kGravity, 0.5, lower,
                     upper);
  EXPECT_EQ(upper, Verdict::kUsed);
}

TEST(FingerMekf, ARejectedGyroscopeTakesTheOtherPhalanxsRate) {
  // The whole finger turns rigidly about the palm's z at 0.5 rad/s; each sensor reads that rate
  // in its own frame. The lower phalanx's gyroscope is uncalibrated (criterion (1)). The field
  // sets the start (QUEST, exact) and then has no new value: the heading is the gyroscopes'.
  const Eigen::Vector3d rate_palm(0, 0, 0.5);
  FingerMekf finger;
  FingerMekf zero_rule;  // the same with the upper's gyroscope rejected too
  finger.Initialize(AtRest(0));
  zero_rule.Initialize(AtRest(0));
  std::array<Eigen::Quaterniond, kSegmentCount> truth = kPoses;
  for (int step = 1; step <= 100; ++step) {
    const Eigen::Quaterniond turn = QuaternionFromRotationVector(kDt * (kPalmPose * rate_palm));
    FingerSamples samples;
    for (std::size_t s = 0; s < kSegmentCount; ++s) {
      // The rate over the interval, in the sensor's frame (the same before and after the turn).
      samples[s] = SampleAt(turn * truth[s], step, truth[s].conjugate() * (kPalmPose * rate_palm));
      samples[s].has_mag = false;
      truth[s] = turn * truth[s];
    }
    samples[kLower].calibration.gyroscope = 0;
    finger.Update(samples, kDt);
    samples[kUpper].calibration.gyroscope = 0;
    zero_rule.Update(samples, kDt);
  }
  const MekfDiagnostics& lower = finger.Filter(Segment::kLower).Diagnostics();
  EXPECT_EQ(lower.Count(Sensor::kGyroscope, Verdict::kUncalibrated), 100u);
  EXPECT_EQ(lower.substituted_rates, 100u);
  EXPECT_TRUE(lower.rate_substituted);
  EXPECT_EQ(finger.Filter(Segment::kUpper).Diagnostics().substituted_rates, 0u);
  // The substituted rate is the right one in the lower's frame: the heading follows the 50 deg
  // turn.
  EXPECT_LT(AngleBetween(finger.Filter(Segment::kLower).Orientation(), truth[kLower]), 1e-6);
  // Both rejected: zero rate; the accelerometer brings the inclination back, not the heading,
  // which stays behind by most of the turn (measured 25 deg of the 50).
  EXPECT_EQ(zero_rule.Filter(Segment::kLower).Diagnostics().substituted_rates, 0u);
  EXPECT_EQ(zero_rule.Filter(Segment::kUpper).Diagnostics().substituted_rates, 0u);
  EXPECT_GT(AngleBetween(zero_rule.Filter(Segment::kLower).Orientation(), truth[kLower]),
            20 * kDeg);
  EXPECT_LT(AngleBetween(zero_rule.Filter(Segment::kPalm).Orientation(), truth[kPalm]), 1e-6);
}

TEST(FingerMekf, ASilentPhalanxTakesTheOtherPhalanxsRate) {
  // The finger turns rigidly as above; the upper phalanx's sensor gives nothing from the start.
  const Eigen::Vector3d rate_palm(0, 0, 0.5);
  FingerMekf finger;
  finger.Initialize(AtRest(0));
  std::array<Eigen::Quaterniond, kSegmentCount> truth = kPoses;
  for (int step = 1; step <= 100; ++step) {
    const Eigen::Quaterniond turn = QuaternionFromRotationVector(kDt * (kPalmPose * rate_palm));
    FingerSamples samples;
    for (std::size_t s = 0; s < kSegmentCount; ++s) {
      samples[s] = SampleAt(turn * truth[s], step, truth[s].conjugate() * (kPalmPose * rate_palm));
      truth[s] = turn * truth[s];
    }
    samples[kUpper].gyr_rad_s.setConstant(NAN);  // never read: the sample is absent
    finger.Update(samples, {true, true, false}, kDt);
  }
  const MekfDiagnostics& upper = finger.Filter(Segment::kUpper).Diagnostics();
  EXPECT_EQ(upper.Count(Sensor::kGyroscope, Verdict::kNoValue), 100u);
  EXPECT_EQ(upper.Count(Sensor::kAccelerometer, Verdict::kNoValue), 100u);
  EXPECT_EQ(upper.Count(Sensor::kMagnetometer, Verdict::kNoValue), 100u);
  EXPECT_EQ(upper.substituted_rates, 100u);
  EXPECT_LT(AngleBetween(finger.Filter(Segment::kUpper).Orientation(), truth[kUpper]), 1e-6);
  EXPECT_EQ(finger.Filter(Segment::kLower).Diagnostics().Count(Sensor::kGyroscope, Verdict::kUsed),
            100u);
}

// The palm is in neither rule: a finger that does not run it gives the phalanges' estimates of one
// that does, bit for bit, through criterion (5), the gyroscope rule and a silent phalanx.
TEST(FingerMekf, WithoutThePalmThePhalangesAreTheSameBitForBit) {
  FingerMekf with_palm;
  FingerMekf without_palm(FingerMekfOptions{.run_palm = false});
  with_palm.Initialize(AtRest(0));
  without_palm.Initialize(AtRest(0));
  const Eigen::Vector3d rate_palm(0.1, -0.2, 0.5);
  std::array<Eigen::Quaterniond, kSegmentCount> truth = kPoses;
  for (int step = 1; step <= 120; ++step) {
    const Eigen::Quaterniond turn = QuaternionFromRotationVector(kDt * (kPalmPose * rate_palm));
    FingerSamples samples;
    for (std::size_t s = 0; s < kSegmentCount; ++s) {
      samples[s] = SampleAt(turn * truth[s], step, truth[s].conjugate() * (kPalmPose * rate_palm));
      truth[s] = turn * truth[s];
    }
    if (step >= 20 && step < 40) samples[kLower].calibration.gyroscope = 0;
    if (step >= 50 && step < 60) {  // 0.51 m/s^2 apart: criterion (5) refuses the upper
      samples[kLower].acc_m_s2 *= 9.70 / kGravity;
      samples[kUpper].acc_m_s2 *= 10.21 / kGravity;
    }
    const std::array<bool, kSegmentCount> present = {true, true, step < 90 || step >= 100};
    with_palm.Update(samples, present, kDt);
    without_palm.Update(samples, present, kDt);
  }
  for (const Segment segment : {Segment::kLower, Segment::kUpper}) {
    const Mekf& a = with_palm.Filter(segment);
    const Mekf& b = without_palm.Filter(segment);
    EXPECT_EQ(a.Orientation().coeffs(), b.Orientation().coeffs());
    EXPECT_EQ(a.OrientationCovariance(), b.OrientationCovariance());
    EXPECT_EQ(a.Diagnostics().updates, b.Diagnostics().updates);
  }
  const MekfDiagnostics& lower = without_palm.Filter(Segment::kLower).Diagnostics();
  EXPECT_EQ(lower.substituted_rates, 20u);
  EXPECT_EQ(without_palm.Filter(Segment::kUpper)
                .Diagnostics()
                .Count(Sensor::kAccelerometer, Verdict::kNeighbourNorm),
            10u);
  EXPECT_EQ(with_palm.Filter(Segment::kPalm).Diagnostics().updates, 120u);
  EXPECT_EQ(without_palm.Filter(Segment::kPalm).Diagnostics().updates, 0u);
}

TEST(FingerMekf, UpdatesWithoutAllocating) {
  FingerMekf finger;
  finger.Initialize(AtRest(0));
  FingerSamples samples = AtRest(1);
  samples[kLower].calibration.gyroscope = 0;  // the substitution's path too
  samples[kUpper].acc_m_s2 *= 1.04;
  plexus::testing::AllocationScope scope;
  for (int step = 1; step <= 20; ++step) finger.Update(samples, kDt);
  EXPECT_EQ(scope.allocations(), 0u);
  EXPECT_EQ(finger.Filter(Segment::kLower).Diagnostics().substituted_rates, 20u);
}

}  // namespace
}  // namespace plexus::orientation
